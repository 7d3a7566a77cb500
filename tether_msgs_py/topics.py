"""Topic and service names, one place for every node (absolute names, so remapping stays explicit).

Per-step state and command streams live under ``/formation`` (N point masses joined by
tethers) or ``/rigid_body`` (chapter IV model); ``/monitor`` holds derived metrics;
``/simulator`` and ``/lockstep`` hold the run's control plane.
"""
FRAME_ECI = 'eci'              # Earth-centred inertial frame, m
FRAME_RIGID_BODY = 'rigid_body'  # body axes of the rigid-body model
FRAME_ORBIT = 'orbit'          # e frame of the reference orbit (eq 5.67), origin the CoM
FRAME_STROBO = 'strobo'        # stroboscopic s frame (eq 5.68), origin the CoM

CLOCK = '/clock'
TF = '/tf'                  # tf2_msgs/TFMessage: eci -> orbit and eci -> each body, per step (a view)
TF_STATIC = '/tf_static'    # tf2_msgs/TFMessage, latched: orbit -> strobo

# One-off, latched (transient-local) topics.
DESCRIPTION = '/simulator/description'   # std_msgs/String, JSON FormationDescription
STATUS = '/simulator/status'             # diagnostic_msgs/DiagnosticArray, run state changes
LOCKSTEP_READY = '/lockstep/ready'       # diagnostic_msgs/DiagnosticArray, controller manifests

# Formation state, published by the simulator every control step: the whole step in one
# message (what followers read), then per-body and per-tether views of it for tools.
STATE = '/formation/state'               # sensor_msgs/JointState (conversions.formation_wire)
MEASURED_STATE = '/formation/measured_state'   # the same layout: what the sensors report (docs/plant.md)
TETHERS = '/formation/tethers'           # sensor_msgs/JointState
MEASURED_TETHERS = '/formation/measured_tethers'   # the same layout: the sensors' tether lengths, rates, tensions
REELS_STATE = '/formation/reels/state'   # sensor_msgs/JointState
MARKERS = '/formation/markers'           # visualization_msgs/MarkerArray (decimated)
# With lumped-mass tethers only: every bead's position, every step (followers read it, not
# the controllers; conversions.formation_wire).
BEADS = '/formation/beads'               # sensor_msgs/JointState, joints <tether>/bead<k>/x|y|z

# A per-step topic's copy for screens: the same messages, only those of the steps whose views
# go out (topic_tools' throttle naming). The viewer reads these rather than 1,000+ steps/s (each
# reader of a per-step topic costs its writer a delivery per step); the recorder leaves them out,
# as the recording holds every step under the topic itself.
THROTTLE_SUFFIX = '_throttle'


def throttled(topic: str) -> str:
    return topic + THROTTLE_SUFFIX


def is_throttled(topic: str) -> bool:
    return topic.endswith(THROTTLE_SUFFIX)


# Formation commands (controllers) and what the simulator applied.
THRUST_COMMAND = '/formation/thrust_command'  # sensor_msgs/JointState, body joints' effort = force
REELS_COMMAND = '/formation/reels/command'    # sensor_msgs/JointState


def odom(body: str) -> str:
    """nav_msgs/Odometry of one satellite."""
    return f'/formation/{body}/odom'


def thrust_command(body: str) -> str:
    """geometry_msgs/WrenchStamped commanded by a controller (the per-body form of THRUST_COMMAND)."""
    return f'/formation/{body}/thrust_command'


def thrust_applied(body: str) -> str:
    """geometry_msgs/WrenchStamped the simulator held over the step (after limits)."""
    return f'/formation/{body}/thrust_applied'


# Rigid-body model state and command.
RIGID_ODOM = '/rigid_body/odom'                          # nav_msgs/Odometry
RIGID_EULER_313 = '/rigid_body/euler_313'                # geometry_msgs/Vector3Stamped, rad
RIGID_ANGULAR_MOMENTUM = '/rigid_body/angular_momentum'  # geometry_msgs/Vector3Stamped
RIGID_ROTORS = '/rigid_body/rotors'                      # sensor_msgs/JointState
RIGID_TORQUE_COMMAND = '/rigid_body/torque_command'      # geometry_msgs/WrenchStamped
RIGID_TORQUE_APPLIED = '/rigid_body/torque_applied'      # geometry_msgs/WrenchStamped, held over the step

# ROS 2's own: every parameter change of every node (rcl_interfaces/ParameterEvent).
PARAMETER_EVENTS = '/parameter_events'

# Monitor output.
METRICS = '/monitor/metrics'  # diagnostic_msgs/DiagnosticArray, the whole vocabulary


def metric(name: str) -> str:
    """std_msgs/Float64 of one metric, for plotting tools."""
    return f'/monitor/metric/{name}'


# Simulator services (std_srvs/Trigger each).
SRV_RESET = '/simulator/reset'
SRV_PAUSE = '/simulator/pause'
SRV_RESUME = '/simulator/resume'
SRV_STEP = '/simulator/step'
