"""Pure analysis (numpy/scipy only): L-P stability, ring inertia, precession and gravity torques."""
