description: baseline tethers at geosynchronous radius 6.6 DU, 100,000 s (section 5.5.3, figs 5.39-5.40)
extends: tethers_lp40
orbit: {radius_du: 6.6}
integrator: {dt_s: 2.0}
duration: 100000.0
