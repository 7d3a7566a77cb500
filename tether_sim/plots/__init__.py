"""Matplotlib figures (Agg backend, PNG files) in the dissertation's standard layouts."""
import matplotlib

matplotlib.use('Agg')
