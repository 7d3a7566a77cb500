"""MCAP writer for serialized ROS 2 messages, laid out as rosbag2_storage_mcap lays it out.

Profile ``ros2``; one schema per message type (encoding ``ros2msg``, the full definition text);
one channel per topic (message encoding ``cdr``, metadata ``offered_qos_profiles`` and
``topic_type_hash``); messages in zstd-compressed chunks; metadata records right after the
header; summary, statistics and indexes at the end.

Crash safety: the mcap library emits a chunk only once it is complete, and our file object
hands every write straight to the OS (no user-space buffer). So each finished chunk is in the
kernel's page cache as soon as it exists and survives the process being killed; only the chunk
being filled is lost. :func:`tether_sim.recording.reader` recovers such a file.
"""
from __future__ import annotations

import os
import struct
from collections.abc import Mapping

from mcap.opcode import Opcode
from mcap.records import MessageIndex
from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer

from tether_sim import __version__
from tether_sim.recording import msg_definitions

DEFAULT_CHUNK_SIZE = 256 * 1024  # bytes before compression; bounds what a hard kill loses


class _UnbufferedFile:
    """Write-only file whose writes reach the OS immediately (see the module docstring)."""

    def __init__(self, path: str):
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self._position = 0

    def write(self, data: bytes) -> int:
        view = memoryview(data)
        while view:
            view = view[os.write(self._fd, view):]
        self._position += len(data)
        return len(data)

    def tell(self) -> int:
        return self._position

    def flush(self) -> None:
        """Nothing is buffered here."""

    def close(self) -> None:
        try:
            os.fsync(self._fd)
        finally:
            os.close(self._fd)


_MESSAGE_HEAD = struct.Struct('<BQHIQQ')   # opcode, record length, channel, sequence, log and publish time
_MESSAGE_FIELDS = 2 + 4 + 8 + 8


class _Writer(Writer):
    """mcap's Writer, chunked, whose ``add_message`` writes the Message record with one pack.

    The library builds a Message object and writes it field by field (seven calls, then a seek
    back to patch the length): 8 us of a recorder's 11 us a message, at five messages a step on
    the cores the lockstep run needs. This does the same bookkeeping (statistics, the chunk's
    time range and message index) on the pinned mcap release's own state, and the records come
    out byte for byte as the library's (test_recording_format).
    """

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int = 0):
        stats, chunk = self._Writer__statistics, self._Writer__chunk_builder
        _widen(stats, stats.message_count, log_time)
        stats.channel_message_counts[channel_id] += 1
        stats.message_count += 1
        _widen(chunk, chunk.num_messages, log_time)
        index = chunk.message_indices.get(channel_id)
        if index is None:
            index = chunk.message_indices[channel_id] = MessageIndex(channel_id=channel_id, records=[])
        buffer = chunk.record_writer._buffer
        index.records.append((log_time, buffer.tell()))
        chunk.num_messages += 1
        buffer.write(_MESSAGE_HEAD.pack(Opcode.MESSAGE, _MESSAGE_FIELDS + len(data), channel_id, sequence,
                                        log_time, publish_time))
        buffer.write(data)
        self._Writer__maybe_finalize_chunk()


def _widen(record, count: int, log_time: int) -> None:
    """A record's message_start_time and message_end_time (the file's statistics, a chunk's)
    over ``log_time`` too; ``count`` messages before it."""
    if count == 0:
        record.message_start_time = record.message_end_time = log_time
    elif log_time < record.message_start_time:
        record.message_start_time = log_time
    elif log_time > record.message_end_time:
        record.message_end_time = log_time


def leading_stamp_ns(data: bytes) -> int | None:
    """The builtin_interfaces/Time a CDR payload starts with, in ns (None if negative or short)."""
    if len(data) < 12:
        return None
    little_endian = data[1] & 1  # encapsulation id: CDR_LE = 0x0001, CDR_BE = 0x0000, ...
    sec, nanosec = struct.unpack_from('<iI' if little_endian else '>iI', data, 4)
    return sec * 1_000_000_000 + nanosec if sec >= 0 else None


class RecordingWriter:
    """One ros2-profile MCAP file. Use as a context manager, or call :meth:`close`."""

    def __init__(self, path: str, *, chunk_size: int = DEFAULT_CHUNK_SIZE,
                 metadata: Mapping[str, Mapping[str, str]] | None = None):
        self._file = _UnbufferedFile(path)
        self._mcap = _Writer(self._file, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._schema_ids: dict[str, int] = {}
        self._stamped: dict[int, bool] = {}
        self._broken = False
        self._closed = False
        self._guard(self._mcap.start, 'ros2', f'tether_testbed/{__version__}; {LIBRARY_IDENTIFIER}')
        for name, data in (metadata or {}).items():
            self._guard(self._mcap.add_metadata, name, dict(data))

    def _guard(self, call, *args):
        # After a failed write (e.g. disk full) the file ends mid-record; we stop writing, so
        # the reader sees a truncated file whose earlier chunks are intact.
        if self._broken:
            raise OSError('recording is no longer writable after an earlier write error')
        try:
            return call(*args)
        except OSError:
            self._broken = True
            raise

    def add_channel(self, topic: str, type_name: str, offered_qos_profiles: str = '',
                    type_hash: str = '') -> int:
        """Register a topic; the type's schema is written once, with its first channel."""
        if type_name not in self._schema_ids:
            text = msg_definitions.full_text(type_name).encode()
            self._schema_ids[type_name] = self._guard(
                self._mcap.register_schema, type_name, 'ros2msg', text)
        channel_id = self._guard(
            self._mcap.register_channel, topic, 'cdr', self._schema_ids[type_name],
            {'offered_qos_profiles': offered_qos_profiles, 'topic_type_hash': type_hash})
        self._stamped[channel_id] = msg_definitions.leads_with_stamp(type_name)
        return channel_id

    def write(self, channel_id: int, data: bytes, log_time_ns: int) -> None:
        """Add one serialized message; publish_time is its stamp where the type has one."""
        stamp = leading_stamp_ns(data) if self._stamped[channel_id] else None
        self._guard(self._mcap.add_message, channel_id, log_time_ns, bytes(data),
                    log_time_ns if stamp is None else stamp)

    def flush(self) -> None:
        """Close the chunk being filled now (it becomes crash safe at once)."""
        self._guard(self._mcap.flush)

    def close(self) -> None:
        """Write the last chunk, the summary and the footer, and close the file."""
        if self._closed:
            return
        self._closed = True
        try:
            if not self._broken:
                self._guard(self._mcap.finish)
        finally:
            self._file.close()

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()
