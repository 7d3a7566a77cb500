"""Snapshots with awkward float64 values, shared by the pure wire-contract tests, and the
contract's messages as rclpy message objects."""
import numpy as np
from rclpy.serialization import deserialize_message

from tether_msgs_py import conversions as cv
from tether_msgs_py.description import FORMATION, RIGID_BODY, Description
from tether_msgs_py.stamps import step_time
from tether_sim.core.snapshot import FormationSnapshot, RigidBodySnapshot

BODIES = ('sat1', 'sat2', 'sat3')
TETHERS = ('tether12', 'tether23', 'tether31')
CONTROL_DT = 0.1


def formation_snapshot(step=7, seed=0) -> FormationSnapshot:
    rng = np.random.default_rng(seed)
    length = 1e4 + rng.normal(0.0, 1.0, 3) * np.pi
    unstretched = length + np.array([1e-9, -0.5, 0.0])   # slack, taut, exactly unstretched
    return FormationSnapshot(
        step=step, t=step_time(step, CONTROL_DT), body_names=BODIES, tether_names=TETHERS,
        tether_pairs=np.array([[0, 1], [1, 2], [2, 0]]), masses=np.array([1000.0, 1e3 / 3, 7.0]),
        position=6.778137e6 * rng.random((3, 3)) + np.nextafter(1.0, 2.0),
        velocity=7.66e3 * rng.standard_normal((3, 3)),
        tether_length=length, tether_rate=rng.standard_normal(3) * 1e-17,
        tether_tension=np.array([0.0, 123.456789012345678, 5e-324]),
        tether_slack=length < unstretched, unstretched_length=unstretched)


def rigid_snapshot(step=3, rotors=3) -> RigidBodySnapshot:
    rng = np.random.default_rng(1)
    q = rng.standard_normal(4)
    return RigidBodySnapshot(
        step=step, t=step_time(step, CONTROL_DT), position=rng.standard_normal(3) * 7e6,
        velocity=rng.standard_normal(3) * 7e3, euler_313=rng.random(3) * np.pi,
        omega_body=rng.standard_normal(3) * 1e-3, quaternion_ib=q / np.linalg.norm(q),
        angular_momentum=rng.standard_normal(3) * 1e10, rotor_rates=rng.standard_normal(rotors))


# ---- the contract's bytes as rclpy message objects, for tests that inspect or alter them ----

def as_messages(wire: dict, types: dict) -> dict:
    """``{topic: bytes}`` as rclpy message objects (``types``: topic -> message type)."""
    return {topic: deserialize_message(data, types[topic]) for topic, data in wire.items()}


def wire_of(snap) -> cv.ModelWire:
    return cv.WIRES[FORMATION if isinstance(snap, FormationSnapshot) else RIGID_BODY]


def describe(snap, control_dt=CONTROL_DT, controllers=(), scenario=None) -> Description:
    return wire_of(snap).describe(snap, control_dt, controllers, scenario)


def state_messages(snap, previous=None, held=None, control_dt=CONTROL_DT) -> dict:
    """One step's state as message objects (``ModelWire.state_wire`` with every view)."""
    wire = wire_of(snap)
    return as_messages(wire.state_wire(snap, previous, held, control_dt), wire.state_types(describe(snap)))


def command_messages(command, t: float, description: Description, outputs) -> dict:
    """A controller's reply as message objects (``conversions.command_wire``)."""
    return as_messages(cv.command_wire(command, t, description, outputs), cv.command_types(description, outputs))


def decoded_markers(snap) -> list:
    """The Marker objects of a snapshot's MarkerArray bytes (tether_msgs_py.markers)."""
    from visualization_msgs.msg import MarkerArray
    from tether_msgs_py.markers import formation_markers
    return deserialize_message(formation_markers(snap), MarkerArray).markers
