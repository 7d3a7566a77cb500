"""The contract's QoS profiles (``tether_msgs_py.qos``) as rclpy QoSProfile objects, for the nodes."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from tether_msgs_py import qos as contract


def profile(spec: contract.QosSpec) -> QoSProfile:
    return QoSProfile(depth=spec.depth, history=HistoryPolicy[spec.history.upper()],
                      reliability=ReliabilityPolicy[spec.reliability.upper()],
                      durability=DurabilityPolicy[spec.durability.upper()])


STREAM = profile(contract.STREAM)
LATCHED = profile(contract.LATCHED)
LATCHED_READER = profile(contract.LATCHED_READER)
CLOCK = profile(contract.CLOCK)
METRICS = profile(contract.METRICS)
MARKERS = profile(contract.MARKERS)
TF = profile(contract.TF)
TF_STATIC = profile(contract.TF_STATIC)
TAP = profile(contract.TAP)
