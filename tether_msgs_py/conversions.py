"""Core snapshots and commands <-> standard ROS 2 messages, exact in float64 both ways.

State messages of one step are keyed by topic (``dict[topic, msg]``) and all carry the same
``header.stamp`` = t_k (see ``stamps``); the ``Description`` supplies what messages do not
carry (names, pairs, masses, control interval). Receivers rebuild from ``parts`` (the fields
read from a message object or directly from CDR bytes), keyed by topic the same way. ``tether_slack`` is not sent: the seam defines
it as ``length < unstretched_length`` and both travel exactly, so the receiver derives it and
the two can never disagree.

Encoders accept ``out=`` (the dict a previous call returned) to refill the same message
objects: publishing serializes synchronously, so reuse is safe and saves allocations per step.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from tether_sim.core.snapshot import Command, FormationSnapshot, RigidBodySnapshot
from tether_msgs_py import topics
from tether_msgs_py.description import FORMATION, Description
from tether_msgs_py.stamps import ns_to_seconds, stamp_headers, step_of

THRUST, REELS, TORQUE = 'thrust', 'reels', 'torque'   # command kinds a controller may output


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


def _set_odometry(msg: Odometry, child: str, position, velocity,
                  quaternion=(0.0, 0.0, 0.0, 1.0), omega=(0.0, 0.0, 0.0)) -> None:
    msg.child_frame_id = child
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, p.z = (float(v) for v in position)
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion)
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    lin.x, lin.y, lin.z = (float(v) for v in velocity)
    ang.x, ang.y, ang.z = (float(v) for v in omega)


def _slot(out: dict, topic: str, msg_type):
    """The message to refill for ``topic``, allocated on first use."""
    msg = out.get(topic)
    if msg is None:
        msg = out[topic] = msg_type()
    return msg


def _vector3(msg, values) -> None:
    msg.x, msg.y, msg.z = (float(v) for v in values)


# ---- formation state -------------------------------------------------------------------------

def formation_messages(snap: FormationSnapshot, out: dict | None = None) -> dict:
    """One step as ``{topic: msg}``: Odometry per body (eci; the body frame is aligned with eci,
    so twist.linear is V in eci), JointState of tethers and of reels."""
    if out is None:
        out = {topics.odom(b): Odometry() for b in snap.body_names}
        out[topics.TETHERS] = JointState(name=list(snap.tether_names))
        out[topics.REELS_STATE] = JointState(name=list(snap.tether_names))
    for i, body in enumerate(snap.body_names):
        _set_odometry(out[topics.odom(body)], body, snap.position[i], snap.velocity[i])
    tethers, reels = out[topics.TETHERS], out[topics.REELS_STATE]
    tethers.position = np.asarray(snap.tether_length, dtype=float)
    tethers.velocity = np.asarray(snap.tether_rate, dtype=float)
    tethers.effort = np.asarray(snap.tether_tension, dtype=float)
    reels.position = np.asarray(snap.unstretched_length, dtype=float)
    stamp_headers(out.values(), snap.t, topics.FRAME_ECI)
    return out


def formation_snapshot(description: Description, parts: Mapping) -> FormationSnapshot:
    """Rebuild the snapshot from one step's ``{topic: part}`` (all parts, same stamp)."""
    names = description.tether_names
    odoms = [parts[topics.odom(b)] for b in description.body_names]
    tethers, reels = parts[topics.TETHERS], parts[topics.REELS_STATE]
    length = _frozen(_ordered(tethers, names, 'position'))
    unstretched = _frozen(_ordered(reels, names, 'position'))
    n = len(description.body_names)
    slack = length < unstretched
    slack.flags.writeable = False
    return FormationSnapshot(
        step=step_of(tethers.ns, description.control_dt), t=ns_to_seconds(tethers.ns),
        body_names=tuple(description.body_names), tether_names=tuple(names),
        tether_pairs=np.array(description.tether_pairs, dtype=int).reshape(len(names), 2),
        masses=_frozen(description.masses),
        position=_frozen([o.position for o in odoms], (n, 3)),
        velocity=_frozen([o.linear for o in odoms], (n, 3)),
        tether_length=length,
        tether_rate=_frozen(_ordered(tethers, names, 'velocity')),
        tether_tension=_frozen(_ordered(tethers, names, 'effort')),
        tether_slack=slack, unstretched_length=unstretched)


# ---- rigid-body state ------------------------------------------------------------------------

def rotor_names(n: int) -> list[str]:
    return [f'rotor{i + 1}' for i in range(n)]


def rigid_body_messages(snap: RigidBodySnapshot, out: dict | None = None) -> dict:
    """Odometry (position and twist.linear in eci, orientation = body -> eci, twist.angular =
    omega in body axes), 3-1-3 angles of the body wrt eci (eq 4.28), H in eci, rotor rates."""
    if out is None:
        out = {topics.RIGID_ODOM: Odometry(), topics.RIGID_EULER_313: Vector3Stamped(),
               topics.RIGID_ANGULAR_MOMENTUM: Vector3Stamped(),
               topics.RIGID_ROTORS: JointState(name=rotor_names(len(snap.rotor_rates)))}
    _set_odometry(out[topics.RIGID_ODOM], topics.FRAME_RIGID_BODY, snap.position, snap.velocity,
                  snap.quaternion_ib, snap.omega_body)
    _vector3(out[topics.RIGID_EULER_313].vector, snap.euler_313)
    _vector3(out[topics.RIGID_ANGULAR_MOMENTUM].vector, snap.angular_momentum)
    out[topics.RIGID_ROTORS].velocity = np.asarray(snap.rotor_rates, dtype=float)
    stamp_headers(out.values(), snap.t, topics.FRAME_ECI)
    out[topics.RIGID_EULER_313].header.frame_id = topics.FRAME_ECI
    out[topics.RIGID_ROTORS].header.frame_id = topics.FRAME_RIGID_BODY
    return out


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


def state_types(description: Description) -> dict:
    """{topic: message type} of one step's state messages (the parts a receiver collects)."""
    if description.kind == FORMATION:
        return {**{topics.odom(b): Odometry for b in description.body_names},
                topics.TETHERS: JointState, topics.REELS_STATE: JointState}
    return {topics.RIGID_ODOM: Odometry, topics.RIGID_EULER_313: Vector3Stamped,
            topics.RIGID_ANGULAR_MOMENTUM: Vector3Stamped, topics.RIGID_ROTORS: JointState}


def state_topics(description: Description) -> tuple[str, ...]:
    return tuple(state_types(description))


def state_messages(snap, out: dict | None = None) -> dict:
    if isinstance(snap, FormationSnapshot):
        return formation_messages(snap, out)
    return rigid_body_messages(snap, out)


def snapshot_from_parts(description: Description, parts: Mapping):
    if description.kind == FORMATION:
        return formation_snapshot(description, parts)
    return rigid_body_snapshot(description, parts)


# ---- commands --------------------------------------------------------------------------------

def command_kinds(description: Description) -> tuple[str, ...]:
    """Command kinds the simulated model accepts."""
    return (THRUST, REELS) if description.kind == FORMATION else (TORQUE,)


def command_types(description: Description, outputs) -> dict:
    """{topic: message type} a controller with these output kinds publishes, one each per step."""
    unknown = set(outputs) - {THRUST, REELS, TORQUE}
    if unknown:
        raise ValueError(f'unknown command kinds {sorted(unknown)}')
    result = {}
    if THRUST in outputs:
        result.update({topics.thrust_command(b): WrenchStamped for b in description.body_names})
    if REELS in outputs:
        result[topics.REELS_COMMAND] = JointState
    if TORQUE in outputs:
        result[topics.RIGID_TORQUE_COMMAND] = WrenchStamped
    return result


def command_topics(description: Description, outputs) -> tuple[str, ...]:
    return tuple(command_types(description, outputs))


def wrench_messages(force: np.ndarray | None, t: float, description: Description,
                    topic_of, out: dict | None = None) -> dict:
    """Per-body WrenchStamped (force in N, eci; None = zero), e.g. thrust command or applied."""
    if out is None:
        out = {}
    msgs = [_slot(out, topic_of(b), WrenchStamped) for b in description.body_names]
    for i, msg in enumerate(msgs):
        _vector3(msg.wrench.force, (0.0, 0.0, 0.0) if force is None else force[i])
    stamp_headers(msgs, t, topics.FRAME_ECI)
    return out


def command_messages(command: Command, t: float, description: Description, outputs,
                     out: dict | None = None) -> dict:
    """A controller's reply for step t: one message per ``command_topics`` entry, stamped t.

    Absent parts still produce a message, so the simulator can tell "nothing to do" from "not
    yet arrived": zero force, zero torque, or an empty reel JointState (keep current lengths).
    """
    if out is None:
        out = {}
    if THRUST in outputs:
        wrench_messages(command.thrust, t, description, topics.thrust_command, out)
    if REELS in outputs:
        reels = _slot(out, topics.REELS_COMMAND, JointState)
        if command.unstretched_length is None:
            reels.name, reels.position = [], []
        else:
            reels.name = list(description.tether_names)
            reels.position = np.asarray(command.unstretched_length, dtype=float)
        stamp_headers([reels], t, topics.FRAME_ECI)
    if TORQUE in outputs:
        torque_message(command.torque, t, _slot(out, topics.RIGID_TORQUE_COMMAND, WrenchStamped))
    return out


def torque_message(torque, t: float, msg: WrenchStamped | None = None) -> WrenchStamped:
    """Body-frame torque (N m; None = zero) stamped t, e.g. commanded or applied."""
    msg = msg or WrenchStamped()
    _vector3(msg.wrench.torque, (0.0, 0.0, 0.0) if torque is None else torque)
    stamp_headers([msg], t, topics.FRAME_RIGID_BODY)
    return msg


def command_from_parts(description: Description, parts: Mapping) -> Command:
    """One controller's Command from its parts of one step (topics it did not send: None).

    Raises ValueError on a reel command naming unknown tethers or leaving some out.
    """
    thrust = None
    bodies = description.body_names
    if any(topics.thrust_command(b) in parts for b in bodies):
        thrust = np.zeros((len(bodies), 3))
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
