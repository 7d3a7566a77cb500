"""QoS profiles of the contract, as data.

STREAM (per-step state and commands): reliable, so lockstep never loses a step; keep-all on
both sides, so a slow monitor or recorder never loses one either: its reader holds what it has
not taken yet (Fast DDS: up to 5,000 samples), then stops acknowledging, and the writer, once
its own history is full of unacknowledged samples, blocks (PublishedCounter retries): the run
slows to the slowest reader's pace. (With keep-last 1,000, measured under load: a monitor 7,315
steps and a recorder 1,400 messages per topic short of a 100,000-step run.) Transient-local,
so a participant whose subscription matches a moment after the
simulator (or a controller) published still receives step 0 (the lockstep handshake has no
race). Volatile subscribers (``ros2 topic echo``) stay compatible.

LATCHED (description, status, manifests): one sample per writer, kept for late joiners.

CLOCK, METRICS, MARKERS: reliable and transient-local like the streams, so a recorder whose
subscription matches a few steps late still records every tick (measured: a volatile /clock
lost its first 141 ticks to the recorder in a 100,000-step run); still compatible with the
best-effort volatile depth-1 subscription rclpy's TimeSource makes for use_sim_time.
"""
from dataclasses import dataclass


@dataclass(frozen=True)
class QosSpec:
    """A QoS profile as data (rclpy's names in lower case); ``tether_sim.nodes.qos`` makes the
    rclpy profiles from these, so the contract itself needs no rclpy."""

    depth: int
    history: str = 'keep_last'
    reliability: str = 'reliable'
    durability: str = 'transient_local'


STREAM_DEPTH = 1000   # not a bound with keep-all; kept for what reads the profile's depth

STREAM = QosSpec(STREAM_DEPTH, history='keep_all')
LATCHED = QosSpec(1)
# A reader of a latched topic hears every writer's sample (one per controller manifest).
LATCHED_READER = QosSpec(64)
CLOCK = QosSpec(STREAM_DEPTH, history='keep_all')
# Derived outputs: reliable, transient-local for a recorder that joins late, and keep-all like
# the streams (measured: keep-last 100 lost 27 of 10,001 markers to a lagging recorder).
METRICS = QosSpec(100, history='keep_all')
MARKERS = QosSpec(100, history='keep_all')
# /tf is a per-step stream like the others (a recorder lagging behind loses nothing: measured,
# tf2's volatile depth 100 lost 77 of 12,001 transforms to the recorder), still matched by
# tf2 listeners (reliable volatile depth 100); /tf_static is latched, as tf2's static broadcaster.
TF = STREAM
TF_STATIC = LATCHED
# The recording tap (tether_msgs_py.tap): keep-all and reliable like the streams, but volatile:
# a transient-local writer would keep its batches (up to 5,000 of up to 192 KiB) for late
# joiners. The simulator's handshake (an empty batch its recorders acknowledge before step 0)
# is what guarantees that none of them joins late.
TAP = QosSpec(STREAM_DEPTH, history='keep_all', durability='volatile')
