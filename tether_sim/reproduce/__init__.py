"""`tether reproduce`: the dissertation's published numbers beside the testbed's (docs/validation.md).

Every published case is run twice, with the seed fidelity (as the MATLAB code of appendix F did
it) and with the default physical fidelity; the rows say where and why the three differ.
"""
