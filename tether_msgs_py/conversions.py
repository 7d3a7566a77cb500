"""Core snapshots and commands <-> standard ROS 2 messages, exact in float64 both ways.

State messages of one step are keyed by topic (``dict[topic, msg]``) and all carry the same
``header.stamp`` = t_k (see ``stamps``); the ``Description`` supplies what messages do not
carry (names, pairs, masses, control interval). Receivers rebuild from ``parts`` (the fields
read from a message object or directly from CDR bytes), keyed by topic the same way. ``tether_slack`` is not sent: the seam defines
it as ``length < unstretched_length`` and both travel exactly, so the receiver derives it and
the two can never disagree.

Encoders write the serialized form, ``{topic: bytes}`` (``*_wire``; ``Publisher.publish``
takes bytes as they are, see ``cdr``). Each model's half of the contract is one ``ModelWire``
(``WIRES``, by ``Description.kind``): the model adapters and the nodes look it up instead of
asking which model they serve. Nothing here needs rclpy.
"""
from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from tether_sim.core.snapshot import Command, FormationSnapshot, RigidBodySnapshot
from tether_msgs_py import cdr, topics
from tether_msgs_py.description import FORMATION, RIGID_BODY, Description
from tether_msgs_py.markers import formation_markers
from tether_msgs_py.stamps import ns_to_seconds, seconds_to_ns, step_of, step_time

# Command kinds a controller may output: thrust for every body in one JointState (what our
# controllers send), or as one WrenchStamped per body; reels; a rigid body's torque.
THRUST, BODY_THRUST, REELS, TORQUE = 'thrust', 'body_thrust', 'reels', 'torque'


def _frozen(values, shape=None) -> np.ndarray:
    a = np.array(values, dtype=float)
    if shape is not None:
        a = a.reshape(shape)
    a.flags.writeable = False
    return a


def _ordered(part, names: Sequence[str], field: str) -> np.ndarray:
    """A JointPart field in ``names`` order (senders may list joints in any order)."""
    values = getattr(part, field)
    if len(values) != len(part.name):
        raise ValueError(f'JointState has {len(part.name)} names but {len(values)} {field} values')
    if part.name == tuple(names):
        return values
    index = {n: i for i, n in enumerate(part.name)}
    missing = [n for n in names if n not in index]
    if missing:
        raise ValueError(f'JointState lacks {missing}')
    return values[[index[n] for n in names]]


# ---- formation state -------------------------------------------------------------------------

def body_joint_names(body_names: Sequence[str]) -> tuple[str, ...]:
    """Each body as three prismatic joints along the eci axes: ``<body>/x``, ``/y``, ``/z``."""
    return _body_joint_names(tuple(body_names))


def state_joint_names(body_names: Sequence[str], tether_names: Sequence[str]) -> tuple[str, ...]:
    """Joints of ``/formation/state``: the body joints, each tether, each tether's reel."""
    return _state_joint_names(tuple(body_names), tuple(tether_names))


# Built once per formation: every step's encode and decode asks for the same names.
@functools.lru_cache(maxsize=32)
def _body_joint_names(body_names: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(f'{b}/{axis}' for b in body_names for axis in 'xyz')


@functools.lru_cache(maxsize=32)
def _state_joint_names(body_names: tuple[str, ...], tether_names: tuple[str, ...]) -> tuple[str, ...]:
    return (*_body_joint_names(body_names), *tether_names, *(f'{t}/reel' for t in tether_names))


def bead_joint_names(tether_names: Sequence[str], beads: int) -> tuple[str, ...]:
    """Joints of ``/formation/beads``: each tether's beads from its first body to its second,
    as three prismatic joints along the eci axes, ``<tether>/bead<k>/x|y|z`` (k from 1, as
    core/lumped.py names them)."""
    return _bead_joint_names(tuple(tether_names), beads)


@functools.lru_cache(maxsize=32)
def _bead_joint_names(tether_names: tuple[str, ...], beads: int) -> tuple[str, ...]:
    return tuple(f'{t}/bead{k + 1}/{axis}' for t in tether_names for k in range(beads) for axis in 'xyz')


def formation_wire(snap: FormationSnapshot, previous: FormationSnapshot | None = None, held=None,
                   control_dt: float = 1.0, views: bool = True) -> dict:
    """One step as ``{topic: bytes}``, the snapshot first:

    ``/formation/state`` (JointState, the whole step in one message, what controllers and the
    monitor read): body joints ``<body>/x|y|z`` with position r (m, eci), velocity V (m/s) and
    effort the thrust held over the interval that ended at this step (N; ``held``, zero if
    None); tether joints with length (m), rate (m/s), tension (N); reel joints
    ``<tether>/reel`` with the unstretched length (m), its rate over that interval (m/s, from
    the ``previous`` step's, ``control_dt`` s before; zero at step 0 or without one) and the
    tension it holds (N).

    With lumped-mass tethers (``snap.bead_position``), ``/formation/beads`` (JointState): the
    bead joints with position the bead's (m, eci); what followers read beside the state, every
    step, for the tethers' shape (the controllers see the end bodies only).

    With ``views``, the same step for tools: Odometry per body (eci; the body frame is
    aligned with eci, so twist.linear is V in eci), JointState of tethers and of reels.
    """
    ns = seconds_to_ns(snap.t)
    n, m = len(snap.body_names), len(snap.tether_names)
    held = np.zeros((n, 3)) if held is None else np.asarray(held, dtype=float)
    rate = np.zeros(m) if previous is None or snap.step == 0 else \
        (snap.unstretched_length - previous.unstretched_length) / control_dt
    out = {topics.STATE: cdr.joint_state(
        ns, topics.FRAME_ECI, state_joint_names(snap.body_names, snap.tether_names),
        np.concatenate((snap.position.ravel(), snap.tether_length, snap.unstretched_length)),
        np.concatenate((snap.velocity.ravel(), snap.tether_rate, rate)),
        np.concatenate((held.ravel(), snap.tether_tension, snap.tether_tension)))}
    if snap.bead_position is not None:
        out[topics.BEADS] = cdr.joint_state(ns, topics.FRAME_ECI, bead_joint_names(snap.tether_names,
                                                                                    snap.bead_position.shape[1]),
                                            snap.bead_position.ravel())
    return out | formation_views(snap) if views else out


def formation_views(snap: FormationSnapshot) -> dict:
    """The views of ``formation_wire`` alone (its docstring), e.g. to publish off the step's path."""
    ns = seconds_to_ns(snap.t)
    out = {topics.odom(b): cdr.odometry(ns, topics.FRAME_ECI, b, snap.position[i], snap.velocity[i])
           for i, b in enumerate(snap.body_names)}
    out[topics.TETHERS] = cdr.joint_state(ns, topics.FRAME_ECI, snap.tether_names, snap.tether_length,
                                          snap.tether_rate, snap.tether_tension)
    out[topics.REELS_STATE] = cdr.joint_state(ns, topics.FRAME_ECI, snap.tether_names, snap.unstretched_length)
    return out


def formation_measured_views(snap: FormationSnapshot) -> dict:
    """What the sensors report of the tethers, as ``/formation/tethers`` has the true values."""
    return {topics.MEASURED_TETHERS: cdr.joint_state(seconds_to_ns(snap.t), topics.FRAME_ECI, snap.tether_names,
                                                     snap.tether_length, snap.tether_rate, snap.tether_tension)}


def formation_snapshot(description: Description, parts: Mapping) -> FormationSnapshot:
    """Rebuild the snapshot from one step's ``/formation/state`` part, with the bead positions
    where its ``/formation/beads`` part is there too (a follower's, ``formation_shape_types``)."""
    state = parts[topics.STATE]
    names = description.tether_names
    n, m = len(description.body_names), len(names)
    joints = state_joint_names(description.body_names, names)
    position, velocity, effort = (_ordered(state, joints, f) for f in ('position', 'velocity', 'effort'))
    length = _frozen(position[3 * n:3 * n + m])
    unstretched = _frozen(position[3 * n + m:])
    slack = length < unstretched
    slack.flags.writeable = False
    return FormationSnapshot(
        step=step_of(state.ns, description.control_dt), t=ns_to_seconds(state.ns),
        body_names=description.body_names, tether_names=names,
        tether_pairs=description.pair_array, masses=description.mass_array,
        position=_frozen(position[:3 * n], (n, 3)), velocity=_frozen(velocity[:3 * n], (n, 3)),
        tether_length=length, tether_rate=_frozen(velocity[3 * n:3 * n + m]),
        tether_tension=_frozen(effort[3 * n:3 * n + m]),
        tether_slack=slack, unstretched_length=unstretched,
        bead_position=None if (beads := parts.get(topics.BEADS)) is None else _frozen(
            _ordered(beads, bead_joint_names(names, description.beads), 'position'), (m, description.beads, 3)))


def formation_snapshot_types(description: Description) -> dict:
    return {topics.STATE: JointState}


def formation_shape_types(description: Description) -> dict:
    """The bead positions of lumped-mass tethers, where the run has beads."""
    return {topics.BEADS: JointState} if description.beads else {}


def formation_state_types(description: Description) -> dict:
    """The snapshot topic, the beads if any, and the per-body and per-tether views for tools."""
    return {topics.STATE: JointState, **formation_shape_types(description),
            **{topics.odom(b): Odometry for b in description.body_names},
            topics.TETHERS: JointState, topics.REELS_STATE: JointState}


def formation_applied_types(description: Description) -> dict:
    """Views of the thrust applied: the same thrust rides on the next ``/formation/state``."""
    return {topics.thrust_applied(b): WrenchStamped for b in description.body_names}


def formation_applied_wire(description: Description, thrust: np.ndarray, t: float) -> dict:
    return wrench_wire(thrust, t, description, topics.thrust_applied)


def formation_applied_from(description: Description, topic: str, part) -> tuple[int, np.ndarray] | None:
    """(stamp ns of the step before, (N, 3) thrust held from it to this step) from a
    ``/formation/state`` part; None for other topics and at step 0, which has no interval before it."""
    if topic != topics.STATE:
        return None
    step = step_of(part.ns, description.control_dt)
    if step == 0:
        return None
    n = len(description.body_names)
    joints = state_joint_names(description.body_names, description.tether_names)
    thrust = np.array(_ordered(part, joints, 'effort')[:3 * n]).reshape(n, 3)
    return seconds_to_ns(step_time(step - 1, description.control_dt)), thrust


# ---- rigid-body state ------------------------------------------------------------------------

def rotor_names(n: int) -> list[str]:
    return [f'rotor{i + 1}' for i in range(n)]


def rigid_body_wire(snap: RigidBodySnapshot, previous=None, held=None, control_dt: float = 1.0,
                    views: bool = True) -> dict:
    """Odometry (position and twist.linear in eci, orientation = body -> eci, twist.angular =
    omega in body axes), 3-1-3 angles of the body wrt eci (eq 4.28), H in eci, rotor rates.
    Every topic is part of the snapshot, so ``previous``, ``held`` and ``views`` change nothing."""
    ns = seconds_to_ns(snap.t)
    return {topics.RIGID_ODOM: cdr.odometry(ns, topics.FRAME_ECI, topics.FRAME_RIGID_BODY, snap.position,
                                            snap.velocity, snap.quaternion_ib, snap.omega_body),
            topics.RIGID_EULER_313: cdr.vector3_stamped(ns, topics.FRAME_ECI, snap.euler_313),
            topics.RIGID_ANGULAR_MOMENTUM: cdr.vector3_stamped(ns, topics.FRAME_ECI, snap.angular_momentum),
            topics.RIGID_ROTORS: cdr.joint_state(ns, topics.FRAME_RIGID_BODY, rotor_names(len(snap.rotor_rates)),
                                                 velocity=snap.rotor_rates)}


def rigid_body_snapshot(description: Description, parts: Mapping) -> RigidBodySnapshot:
    odom = parts[topics.RIGID_ODOM]
    return RigidBodySnapshot(
        step=step_of(odom.ns, description.control_dt), t=ns_to_seconds(odom.ns),
        position=_frozen(odom.position), velocity=_frozen(odom.linear),
        euler_313=_frozen(parts[topics.RIGID_EULER_313].vector), omega_body=_frozen(odom.angular),
        quaternion_ib=_frozen(odom.orientation),
        angular_momentum=_frozen(parts[topics.RIGID_ANGULAR_MOMENTUM].vector),
        rotor_rates=_frozen(_ordered(parts[topics.RIGID_ROTORS], rotor_names(description.n_rotors),
                                     'velocity')))


def rigid_body_snapshot_types(description: Description) -> dict:
    return {topics.RIGID_ODOM: Odometry, topics.RIGID_EULER_313: Vector3Stamped,
            topics.RIGID_ANGULAR_MOMENTUM: Vector3Stamped, topics.RIGID_ROTORS: JointState}


def rigid_body_applied_types(description: Description) -> dict:
    return {topics.RIGID_TORQUE_APPLIED: WrenchStamped}


def rigid_body_applied_wire(description: Description, torque, t: float) -> dict:
    return {topics.RIGID_TORQUE_APPLIED: torque_wire(torque, t)}


def rigid_body_applied_from(description: Description, topic: str, part) -> tuple[int, np.ndarray] | None:
    """(stamp ns, body torque) of an applied-torque part, stamped with the step it was applied from."""
    return (part.ns, np.array(part.torque)) if topic == topics.RIGID_TORQUE_APPLIED else None


# ---- commands --------------------------------------------------------------------------------

def command_types(description: Description, outputs) -> dict:
    """{topic: message type} a controller with these output kinds publishes, one each per step."""
    unknown = set(outputs) - {THRUST, BODY_THRUST, REELS, TORQUE}
    if unknown:
        raise ValueError(f'unknown command kinds {sorted(unknown)}')
    result = {}
    if THRUST in outputs:
        result[topics.THRUST_COMMAND] = JointState
    if BODY_THRUST in outputs:
        result.update({topics.thrust_command(b): WrenchStamped for b in description.body_names})
    if REELS in outputs:
        result[topics.REELS_COMMAND] = JointState
    if TORQUE in outputs:
        result[topics.RIGID_TORQUE_COMMAND] = WrenchStamped
    return result


def command_topics(description: Description, outputs) -> tuple[str, ...]:
    return tuple(command_types(description, outputs))


def wrench_wire(force: np.ndarray | None, t: float, description: Description, topic_of) -> dict:
    """Per-body WrenchStamped (force in N, eci; None = zero), e.g. thrust command or applied."""
    ns = seconds_to_ns(t)
    return {topic_of(b): cdr.wrench_stamped(ns, topics.FRAME_ECI, force=cdr.ZERO3 if force is None else force[i])
            for i, b in enumerate(description.body_names)}


def torque_wire(torque, t: float) -> bytes:
    """Body-frame torque (N m; None = zero) stamped t, e.g. commanded or applied."""
    return cdr.wrench_stamped(seconds_to_ns(t), topics.FRAME_RIGID_BODY,
                              torque=cdr.ZERO3 if torque is None else torque)


def command_wire(command: Command, t: float, description: Description, outputs) -> dict:
    """A controller's reply for step t: one message per ``command_topics`` entry, stamped t.

    Absent parts still produce a message, so the simulator can tell "nothing to do" from "not
    yet arrived": zero force, zero torque, or an empty reel JointState (keep current lengths).
    Thrust in one JointState: the body joints, effort = force (N, eci) along each axis.
    """
    out = {}
    if THRUST in outputs:
        n = len(description.body_names)
        force = np.zeros((n, 3)) if command.thrust is None else np.asarray(command.thrust, dtype=float)
        out[topics.THRUST_COMMAND] = cdr.joint_state(seconds_to_ns(t), topics.FRAME_ECI,
                                                     body_joint_names(description.body_names), effort=force.ravel())
    if BODY_THRUST in outputs:
        out.update(wrench_wire(command.thrust, t, description, topics.thrust_command))
    if REELS in outputs:
        lengths = command.unstretched_length
        out[topics.REELS_COMMAND] = cdr.joint_state(
            seconds_to_ns(t), topics.FRAME_ECI, () if lengths is None else description.tether_names,
            () if lengths is None else lengths)
    if TORQUE in outputs:
        out[topics.RIGID_TORQUE_COMMAND] = torque_wire(command.torque, t)
    return out


def command_from_parts(description: Description, parts: Mapping) -> Command:
    """One controller's Command from its parts of one step (topics it did not send: None).

    Raises ValueError on a reel command naming unknown tethers or leaving some out, and on a
    thrust JointState naming unknown joints or leaving some out. Per-body WrenchStamped parts
    override the JointState's rows (a controller normally sends one form).
    """
    thrust = None
    bodies = description.body_names
    if (joints := parts.get(topics.THRUST_COMMAND)) is not None:
        names = body_joint_names(bodies)
        unknown = set(joints.name) - set(names)
        if unknown:
            raise ValueError(f'thrust command for unknown joints {sorted(unknown)}')
        thrust = np.array(_ordered(joints, names, 'effort')).reshape(len(bodies), 3)
    if any(topics.thrust_command(b) in parts for b in bodies):
        thrust = np.zeros((len(bodies), 3)) if thrust is None else thrust
        for i, b in enumerate(bodies):
            if (part := parts.get(topics.thrust_command(b))) is not None:
                thrust[i] = part.force
    unstretched = None
    reels = parts.get(topics.REELS_COMMAND)
    if reels is not None and len(reels.name):
        unknown = set(reels.name) - set(description.tether_names)
        if unknown:
            raise ValueError(f'reel command for unknown tethers {sorted(unknown)}')
        unstretched = np.array(_ordered(reels, description.tether_names, 'position'))
    torque = None
    if (part := parts.get(topics.RIGID_TORQUE_COMMAND)) is not None:
        torque = np.array(part.torque)
    return Command(thrust=thrust, unstretched_length=unstretched, torque=torque)


# ---- each model's half of the contract -----------------------------------------------------

@dataclass(frozen=True)
class ModelWire:
    """How one model kind crosses the wire. ``state_wire(snap, previous, held, control_dt,
    views)`` encodes a step; ``snapshot_types`` are what a follower reads to rebuild it
    (``snapshot_from_parts``); ``state_types`` everything published about it; ``applied_types``
    the topics of what the simulator applied over each interval (``applied_wire``), which are
    views for tools when ``applied_in_state`` (the same values ride on the next state) and what
    followers must read otherwise; ``applied_from`` recovers (stamp ns, value) from a part;
    ``markers`` draws a step for 3-D tools, where the model has such a view; ``views(snap)`` are
    the views of ``state_wire`` alone (to publish them off the step's path); ``shape_types``
    the topics of ``state_wire`` that followers read every step beside the snapshot and the
    controllers need not (a lumped tether's beads): ``snapshot_from_parts`` adds them to the
    snapshot where they are among the parts; ``measured`` pairs the snapshot topic with the
    topic of its measured twin, where the model has sensors (the sensors' snapshot encoded as
    the true one is, published under the twin's name), and ``measured_views`` what a
    recording keeps of it besides (the measured tethers)."""

    kind: str
    command_kinds: tuple[str, ...]
    describe: Callable[..., Description]
    state_wire: Callable[..., dict]
    snapshot_types: Callable[[Description], dict]
    state_types: Callable[[Description], dict]
    snapshot_from_parts: Callable[[Description, Mapping], object]
    applied_types: Callable[[Description], dict]
    applied_wire: Callable[[Description, object, float], dict]
    applied_from: Callable[[Description, str, object], tuple | None]
    applied_in_state: bool
    markers: Callable[[object], object] | None = None   # snapshot -> MarkerArray, a view for 3-D tools
    views: Callable[[object], dict] = lambda snap: {}   # snapshot -> the views of state_wire alone
    shape_types: Callable[[Description], dict] = lambda description: {}
    measured: tuple[str, str] | None = None   # (snapshot topic, its measured twin)
    measured_views: Callable[[object], dict] = lambda snap: {}   # measured snapshot -> its views for tools
    measured_view_types: Callable[[Description], dict] = lambda description: {}

    def scene_types(self, description: Description) -> dict:
        """What a picture of each step is drawn from: the snapshot's topics and its shape's."""
        return self.snapshot_types(description) | self.shape_types(description)

    def followed_types(self, description: Description) -> dict:
        """Topics a follower reads for each step: the snapshot's, its shape's, and what was
        applied unless it rides on the state."""
        extra = {} if self.applied_in_state else self.applied_types(description)
        return self.scene_types(description) | extra


WIRES = {
    FORMATION: ModelWire(FORMATION, (THRUST, BODY_THRUST, REELS), Description.of_formation, formation_wire,
                         formation_snapshot_types, formation_state_types, formation_snapshot,
                         formation_applied_types, formation_applied_wire, formation_applied_from, True,
                         formation_markers, formation_views, formation_shape_types,
                         (topics.STATE, topics.MEASURED_STATE), formation_measured_views,
                         lambda description: {topics.MEASURED_TETHERS: JointState}),
    RIGID_BODY: ModelWire(RIGID_BODY, (TORQUE,), Description.of_rigid_body, rigid_body_wire,
                          rigid_body_snapshot_types, rigid_body_snapshot_types, rigid_body_snapshot,
                          rigid_body_applied_types, rigid_body_applied_wire, rigid_body_applied_from, False),
}


def wire_for(kind: str) -> ModelWire:
    """The contract of a ``Description.kind``."""
    try:
        return WIRES[kind]
    except KeyError:
        raise ValueError(f'no wire contract for model kind {kind!r}; kinds: {", ".join(WIRES)}') from None
