"""Shared helper for the rigid-body tests: a preset, validated as `tether run` would see it."""
from tether_sim.scenario import load_scenario


def preset(name: str, **sections) -> dict:
    """The validated preset, with whole sections replaced, e.g. integrator={'method': 'LSODA'}."""
    return load_scenario({'extends': name, **sections}).data
