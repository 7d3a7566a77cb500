"""Pure physics core: numpy/scipy only, deterministic, SI units (m, s, kg, rad)."""
