"""The recording tap: how a simulator hands its recorders the messages of its per-step topics.

Every DDS reader of a per-step topic costs its writer a delivery each step, and on the lockstep
path (the state the controllers wait for, their commands) that delivery is latency the run pays
every step: a recorder reading them cost 28% of the lockstep rate (docs/performance.md). So a
simulator started for recorders (its ``recorders`` parameter) does not let them read those
topics: it hands them every message it publishes on a per-step topic (the state, the views,
/tf, /clock, markers, the applied thrust) and every message it takes on a command topic, the
bytes as they went out or came in, batched on ``TOPIC``. A recorder started with ``tap:=true``
writes each entry under its own topic and reads every other topic over DDS as usual.

The topics a simulator taps are named, with their types, in its description (``tapped``), which
the recorder waits for before it subscribes to anything else, so that no message reaches it
twice.

``TOPIC`` carries std_msgs/msg/UInt8MultiArray (layout empty, data_offset 0); ``data`` holds
the entries one after the other, little-endian:

    uint16 topic length | topic (UTF-8) | int64 log time (ns of sim time) | uint32 length | CDR bytes

The log time is the sim time of the step the message belongs to: the step it went out with, or
for a command the step it answered (what /clock read when the simulator took it).
"""
from __future__ import annotations

import struct
from collections.abc import Iterator

TOPIC = '/recorder/tap'

_ENCAPSULATION = b'\x00\x01\x00\x00'   # plain little-endian CDR
_HEADER = struct.Struct('<III')   # layout.dim count, layout.data_offset, data count
_TOPIC_LEN = struct.Struct('<H')
_ENTRY = struct.Struct('<qI')       # log time, CDR length


class MalformedBatch(ValueError):
    pass


def entry(topic: str, log_ns: int, data: bytes) -> bytes:
    """One framed entry (batches are their concatenation, ``batch_message``)."""
    name = topic.encode()
    return b''.join((_TOPIC_LEN.pack(len(name)), name, _ENTRY.pack(log_ns, len(data)), data))


def batch_message(entries: list[bytes]) -> bytes:
    """The serialized UInt8MultiArray that carries these framed entries."""
    body = b''.join(entries)
    return b''.join((_ENCAPSULATION, _HEADER.pack(0, 0, len(body)), body))


def entries(message: bytes) -> Iterator[tuple[str, int, bytes]]:
    """(topic, log time ns, CDR bytes) of each entry of a serialized batch, in order."""
    view = memoryview(message)
    start = len(_ENCAPSULATION) + _HEADER.size
    if len(message) < start or bytes(view[:4]) != _ENCAPSULATION:
        raise MalformedBatch(f'not a tap batch: {len(message)} bytes starting {bytes(view[:4])!r}')
    dims, _, size = _HEADER.unpack_from(message, 4)
    end = start + size
    if dims or not 0 <= len(message) - end < 4:   # DDS pads a serialized sample to 4 bytes
        raise MalformedBatch(f'tap batch of {len(message)} bytes declares {dims} dims and {size} data bytes')
    at = start
    while at < end:
        try:
            (n,) = _TOPIC_LEN.unpack_from(message, at)
            topic = bytes(view[at + 2:at + 2 + n]).decode()
            log_ns, length = _ENTRY.unpack_from(message, at + 2 + n)
        except (struct.error, UnicodeDecodeError) as err:
            raise MalformedBatch(f'tap entry at byte {at}: {err}') from None
        at += 2 + n + _ENTRY.size
        if at + length > end:
            raise MalformedBatch(f'tap entry for {topic} at byte {at} runs past the batch ({length} bytes)')
        yield topic, log_ns, bytes(view[at:at + length])
        at += length
