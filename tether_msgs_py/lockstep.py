"""Lockstep protocol, the pure part: controller manifests, per-step command collection, status.

Protocol (docs/interfaces.md#lockstep):
1. The simulator latches the Description (which names the controllers it waits for).
2. Each controller latches a manifest on ``topics.LOCKSTEP_READY``: its node name and the
   command topics it will publish, one message each per step. Command topics are owned by
   one controller each, so a message's topic tells whose it is.
3. Step k: the simulator publishes the state stamped t_k and /clock = t_k; every controller
   replies on each of its topics with a message stamped t_k; once all have arrived the
   simulator advances. Replies stamped before t_k are stale and discarded (counted); a reply
   missing past the step timeout stops the run with an error naming controller and topic.
"""
from __future__ import annotations

from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from std_msgs.msg import Header

from tether_msgs_py.stamps import to_stamp

MANIFEST_KEY = 'command_topics'

# Run states on topics.STATUS.
RUNNING, PAUSED, FINISHED, FAILED = 'running', 'paused', 'finished', 'failed'


@dataclass(frozen=True)
class Manifest:
    controller: str                 # node name, as the scenario names it
    command_topics: tuple[str, ...]

    def to_msg(self) -> DiagnosticArray:
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name=self.controller, message='ready',
                                  values=[KeyValue(key=MANIFEST_KEY, value=' '.join(self.command_topics))])
        return DiagnosticArray(status=[status])

    @classmethod
    def from_msg(cls, msg: DiagnosticArray) -> list[Manifest]:
        return [cls(s.name, tuple(next((kv.value for kv in s.values if kv.key == MANIFEST_KEY), '').split()))
                for s in msg.status]


class LockstepError(RuntimeError):
    """The run cannot continue deterministically (message names what failed)."""


class StepCollector:
    """Gathers every named controller's reply for the current step."""

    def __init__(self, manifests: dict[str, Manifest]):
        self.owner: dict[str, str] = {}
        for name, manifest in manifests.items():
            for topic in manifest.command_topics:
                if topic in self.owner:
                    raise LockstepError(f'controllers {self.owner[topic]!r} and {name!r} both command '
                                        f'{topic}; one controller per command topic in lockstep')
                self.owner[topic] = name
        self.controllers = tuple(manifests)
        self.stale = 0     # replies for a step already advanced past
        self.early = 0     # replies stamped after the current step (out of order)
        self._ns = None
        self._got: dict[str, object] = {}   # topic -> part of the current step

    def expect(self, ns: int) -> None:
        """Start collecting for the step stamped ``ns`` (forgets earlier replies)."""
        self._ns = ns
        self._got = {}

    def add(self, topic: str, part) -> None:
        """Feed one reply part (``tether_msgs_py.parts``)."""
        if topic not in self.owner:
            return
        ns = part.ns
        if ns == self._ns:
            self._got[topic] = part
        elif self._ns is None or ns < self._ns:
            self.stale += 1
        else:
            self.early += 1

    @property
    def complete(self) -> bool:
        return len(self._got) == len(self.owner)

    def missing(self) -> list[tuple[str, str]]:
        """(controller, topic) of every reply still awaited."""
        return [(c, t) for t, c in self.owner.items() if t not in self._got]

    def replies(self) -> dict[str, dict]:
        """{controller: {topic: part}} of the current step, in the order controllers were named."""
        out = {name: {} for name in self.controllers}
        for topic, part in self._got.items():
            out[self.owner[topic]][topic] = part
        return out


def status_message(state: str, t: float, step: int, detail: str = '', **values) -> DiagnosticArray:
    level = DiagnosticStatus.ERROR if state == FAILED else DiagnosticStatus.OK
    kvs = [KeyValue(key='state', value=state), KeyValue(key='step', value=str(step)),
           KeyValue(key='t', value=repr(t))] + [KeyValue(key=k, value=str(v)) for k, v in values.items()]
    return DiagnosticArray(header=Header(stamp=to_stamp(t)), status=[
        DiagnosticStatus(level=level, name='simulator', message=detail or state, values=kvs)])


def status_of(msg: DiagnosticArray) -> dict:
    """The key/values of a status message, plus its detail under 'message'."""
    status = msg.status[0]
    return {'message': status.message, **{kv.key: kv.value for kv in status.values}}

