"""3-D view of a formation: bodies as spheres, tethers as lines coloured taut or slack (a
lumped-mass tether as a line strip through its beads), as visualization_msgs/MarkerArray CDR
bytes (``cdr.marker_array``): 118 us a step against 228 us for the message objects and their
serialization (timeit, 3-body ring), which the simulator pays every views step of a recording."""
from __future__ import annotations

import numpy as np
from visualization_msgs.msg import Marker

from tether_sim.core.frames import orbit_frame, to_frame
from tether_sim.core.metrics import relative_motion
from tether_msgs_py import cdr
from tether_msgs_py.stamps import seconds_to_ns
from tether_msgs_py.topics import FRAME_ORBIT

TAUT = (0.1, 0.8, 0.2, 1.0)    # green (r, g, b, a)
SLACK = (1.0, 0.55, 0.0, 1.0)  # orange
BODY = (0.3, 0.6, 1.0, 1.0)


def formation_markers(snap) -> bytes:
    """Markers in the orbit frame (origin the CoM, eq 5.67), m: a 3-D panel showing ``orbit``
    or ``strobo`` (via /tf_static) has the formation at its origin. Sizes scale with the
    formation so a 10 km ring and a 100 m pair both show; colours are per line vertex so one
    LINE_LIST carries every massless tether. A lumped-mass tether (``snap.bead_position``) is
    its own LINE_STRIP (ids 1, 2, ...) from its first body through its beads to its second."""
    r_com, v_com, r, _ = relative_motion(snap)
    c_ei = orbit_frame(r_com, v_com)
    points = to_frame(c_ei, r)
    span = float(np.max(snap.tether_length)) if len(snap.tether_length) else 1.0
    size, width = 0.03 * span, (0.005 * span, 0.0, 0.0)   # a line's width is its scale.x
    markers = [cdr.Marker('bodies', 0, Marker.SPHERE_LIST, (size,) * 3, BODY, points)]
    pairs = np.asarray(snap.tether_pairs, dtype=int).reshape(-1, 2)
    colors = [SLACK if slack else TAUT for slack in snap.tether_slack]
    if snap.bead_position is None:
        markers.append(cdr.Marker('tethers', 1, Marker.LINE_LIST, width, (0.0, 0.0, 0.0, 0.0),
                                  points[pairs.ravel()], [c for c in colors for _ in range(2)]))
    else:
        beads = snap.bead_position
        beads = to_frame(c_ei, beads.reshape(-1, 3) - r_com).reshape(beads.shape)
        markers += [cdr.Marker('tethers', 1 + k, Marker.LINE_STRIP, width, color,
                               np.vstack([points[i], beads[k], points[j]]))
                    for k, ((i, j), color) in enumerate(zip(pairs, colors))]
    return cdr.marker_array(seconds_to_ns(snap.t), FRAME_ORBIT, markers)
