"""`tether report`: one self-contained HTML page of a recorded run (figures.py, html.py)."""
