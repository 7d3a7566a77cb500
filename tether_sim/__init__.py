"""Simulation side of the tethered-formation testbed.

``tether_sim.core`` is the pure physics core (numpy/scipy only, SI units); everything that
touches ROS lives in ``tether_sim.nodes``.
"""
__version__ = '0.1.0'
