"""Rebuild a run's time series from its MCAP recording alone (no ROS graph, no rclpy).

The file holds what the simulator published: the latched description (names, pairs, masses,
control interval, resolved scenario), each step's state messages, all stamped t_k, and per
body the thrust applied over [t_k, t_k+1), also stamped t_k. State parts go through the same
``SnapshotAssembler`` the monitor uses, and rows are appended to a ``FormationSeries`` the
way the runner appends them, so ``metrics.compute`` sees the same arrays as in-process and live.

Messages are read raw and decoded with ``tether_msgs_py.parts`` (a few us each); only the
description is decoded with mcap-ros2-support. File order is per-topic publication order, but
the recorder may take state messages before the latched description, so those wait for it.
"""
from __future__ import annotations

import os
import struct
from dataclasses import asdict, dataclass
from pathlib import Path

from geometry_msgs.msg import WrenchStamped

from tether_msgs_py import parts, topics
from tether_msgs_py.conversions import snapshot_types
from tether_msgs_py.description import Description
from tether_msgs_py.lockstep import status_of
from tether_msgs_py.run_series import RunSeries, applied_topics
from tether_sim.core.series import FormationSeries
from tether_sim.recording.metadata import METADATA_NAME, scenario_from_metadata
from tether_sim.recording.reader import RecordedMessage, RecordingError, RecordingReader
from tether_sim.scenario import Scenario, load_scenario


class NotARunRecordingError(RecordingError):
    """A ros2 MCAP file, but without a run of the testbed in it (no description, no steps)."""


@dataclass(frozen=True)
class RecordingStatus:
    """How much of the run the file held; ``complete`` is False for a cut-short file."""

    complete: bool
    cut_short: str | None    # where and how the file ends early
    messages: int            # messages read, all topics
    chunks: int
    states: int              # complete states rebuilt (rows of the series; steps + 1)
    states_dropped: int      # stamps with some state message missing (never in a whole file)
    thrust_missing: int      # formation rows before the last without applied thrust: taken as 0
    run_state: str | None = None     # the simulator's last recorded status (finished, failed, running, ...)
    run_message: str | None = None   # its text, e.g. why the run failed

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class RecordedRun:
    path: str
    description: Description
    scenario: Scenario
    status: RecordingStatus
    run: RunSeries                          # the run as the monitor would have rebuilt it

    @property
    def series(self) -> FormationSeries | None:
        """The formation series (None for a rigid-body run)."""
        return self.run.series


class _Collector:
    """Feeds raw messages, in file order, to a RunSeries once the description is known."""

    def __init__(self, reader: RecordingReader):
        self.reader = reader
        self.description: Description | None = None
        self.run: RunSeries | None = None
        self.waiting: list[RecordedMessage] = []   # read before the description
        self.final_status: dict | None = None       # the simulator's last status message

    def add(self, message: RecordedMessage) -> None:
        try:
            if message.topic == topics.STATUS:
                self.final_status = status_of(self.reader.decode(message))
            elif message.topic == topics.DESCRIPTION:
                if self.description is None:   # one run per file; a later one is not ours
                    self._start(Description.from_msg(self.reader.decode(message)))
            elif self.description is None:
                self.waiting.append(message)
            else:
                self._take(message)
        except (ValueError, TypeError, KeyError, struct.error) as exc:
            # CRCs passed, so the bytes are as written: what was written is not the contract.
            raise RecordingError(f'{self.reader.path}: {message.topic} at log time '
                                 f'{message.log_time_ns} ns does not fit the wire contract: '
                                 f'{type(exc).__name__}: {exc}') from exc

    def _start(self, description: Description) -> None:
        self.description = description
        self.run = RunSeries(description)
        self.types = snapshot_types(description) | {t: WrenchStamped for t in applied_topics(description)}
        for message in self.waiting:
            self._take(message)
        self.waiting = []

    def _take(self, message: RecordedMessage) -> None:
        msg_type = self.types.get(message.topic)
        if msg_type is not None:
            self.run.add(message.topic, parts.decode(msg_type, message.data))


def _scenario(path: str, description: Description, metadata: dict) -> Scenario:
    """The resolved scenario the simulator announced (else the recorder's metadata record)."""
    data = dict(description.scenario or scenario_from_metadata(metadata.get(METADATA_NAME, {})))
    if not data:
        raise NotARunRecordingError(f'{path}: no scenario in the description or metadata')
    data.setdefault('name', Path(path).stem)
    return load_scenario(data)


def read_recording(path: str | os.PathLike) -> RecordedRun:
    """The run in ``path``, as far as the file goes (``status.complete`` says whether whole).

    Raises ``RecordingError`` subclasses (foreign, other profile, damaged, no run in it) and
    ``ScenarioError`` if the recorded scenario no longer validates.
    """
    path = os.fspath(path)
    with RecordingReader(path) as reader:
        collector = _Collector(reader)
        for message in reader.messages():
            collector.add(message)
        read, metadata = reader.status, reader.metadata
    description = collector.description
    if description is None:
        raise NotARunRecordingError(
            f'{path}: no {topics.DESCRIPTION} message: not a recording of a testbed run'
            + (f' (the file was cut short: {read.cut_short})' if read.cut_short else ''))
    run = collector.run
    if run.last is None:
        raise NotARunRecordingError(f'{path}: holds no complete step of the run'
                                    + (f' (cut short: {read.cut_short})' if read.cut_short else ''))
    final = collector.final_status or {}
    status = RecordingStatus(read.complete, read.cut_short, read.messages, read.chunks,
                             run.steps_received, run.assembler.dropped, run.thrust_missing,
                             final.get('state'), final.get('message'))
    return RecordedRun(path, description, _scenario(path, description, metadata), status, run)


def series_from_mcap(path: str | os.PathLike) -> FormationSeries:
    """The formation series of a recording (``.t``, ``.tether_length``, ...), e.g. for a
    programmed-reel profile; a rigid-body recording has none."""
    run = read_recording(path)
    if run.series is None:
        raise NotARunRecordingError(f'{run.path}: a {run.description.kind} run has no tethers')
    return run.series
