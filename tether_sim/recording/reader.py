"""Read a recording, also one whose writer was killed: every complete chunk is recovered.

mcap's seeking reader needs the summary at the end of the file, which a killed recorder never
wrote, and its stream reader cannot tell a record cut short from a complete one. So we frame
records ourselves (opcode, length, body), parse each body with mcap's record classes, and stop
at the first record that runs past the end of the file, saying where the file was cut.

Errors are specific and name the file: :class:`NotMcapError` (foreign file),
:class:`NotRos2RecordingError` (MCAP of another profile), :class:`CorruptRecordingError`
(damage inside the file). Messages before a corrupt record have been yielded by then.
"""
from __future__ import annotations

import os
import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from io import BytesIO
from typing import Any

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema
from mcap.stream_reader import breakup_chunk
from mcap_ros2.decoder import DecoderFactory

MAGIC = b'\x89MCAP0\r\n'
PROFILE = 'ros2'
_RECORD_HEAD = struct.Struct('<BQ')


class RecordingError(Exception):
    """A recording that cannot be read (as far as it goes); the message names the file."""


class NotMcapError(RecordingError):
    """The file is not MCAP at all."""


class NotRos2RecordingError(RecordingError):
    """An MCAP file, but not of the ros2 profile."""


class CorruptRecordingError(RecordingError):
    """A record inside the file is damaged."""


@dataclass(frozen=True)
class RecordedMessage:
    topic: str
    type_name: str
    log_time_ns: int       # sim time at which the recorder received it
    publish_time_ns: int   # the message's own stamp where it has one, else log_time
    data: bytes            # serialized CDR, as published


@dataclass
class ReadStatus:
    """What reading found; final once the iteration has ended."""

    complete: bool = False       # the footer was reached: the writer finished the file
    cut_short: str | None = None  # where and how the file ends early, if it does
    chunks: int = 0
    messages: int = 0


@dataclass
class RecordingSummary:
    metadata: dict[str, dict[str, str]]
    types: dict[str, str]                      # topic -> type name
    counts: dict[str, int]                     # topic -> messages read
    status: ReadStatus
    start_ns: int | None = None                # first and last log_time
    end_ns: int | None = None
    qos: dict[str, str] = field(default_factory=dict)  # topic -> offered_qos_profiles


class RecordingReader:
    """Single-pass reader. Header and leading metadata are read on opening."""

    def __init__(self, path: str | os.PathLike):
        self.path = os.fspath(path)
        self._file = open(self.path, 'rb')
        self._size = os.fstat(self._file.fileno()).st_size
        self.status = ReadStatus()
        self._ended = False
        self.metadata: dict[str, dict[str, str]] = {}
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self._decoders = DecoderFactory()
        self._by_topic: dict[str, Any] = {}   # topic -> decode function
        try:
            self.header = self._open()
        except BaseException:
            self._file.close()
            raise
        self._pending = self._read_leading_metadata()

    # -- framing -------------------------------------------------------------------------

    def _error(self, cls, what: str) -> RecordingError:
        return cls(f'{self.path}: {what}')

    def _open(self) -> Header:
        magic = self._file.read(len(MAGIC))
        if magic != MAGIC:
            found = 'an empty file' if not magic else f'a file starting {magic[:8]!r}'
            raise self._error(NotMcapError, f'not an MCAP recording ({found})')
        self._file.seek(self._size - len(MAGIC))
        self._finished_file = self._size >= 2 * len(MAGIC) and self._file.read() == MAGIC
        self._file.seek(len(MAGIC))
        record = self._next_record()
        if record is None:
            raise self._error(RecordingError, 'cut short before its MCAP header: nothing recorded')
        if record[0] != Opcode.HEADER:
            raise self._error(CorruptRecordingError, 'no MCAP header record after the magic')
        header = self._parse(Header, *record)
        if header.profile != PROFILE:
            raise self._error(NotRos2RecordingError,
                              f'MCAP profile is {header.profile!r}, not {PROFILE!r}')
        return header

    def _cut(self, where: str) -> None:
        self.status.cut_short = where
        self._ended = True

    def _next_record(self) -> tuple[int, int, bytes] | None:
        """(opcode, offset, body) of the next record, or None where the file ends early."""
        if self._ended:
            return None
        offset = self._file.tell()
        head = self._file.read(_RECORD_HEAD.size)
        if len(head) < _RECORD_HEAD.size:
            self._cut(f'file ends at byte {self._size} after a complete record, unfinished'
                      if not head else f'record at byte {offset} is cut short')
            return None
        opcode, length = _RECORD_HEAD.unpack(head)
        if opcode == 0:
            raise self._error(CorruptRecordingError, f'invalid record opcode 0 at byte {offset}')
        if length > self._size - offset - _RECORD_HEAD.size:
            if self._finished_file:  # a finished file has no short record: it is damaged
                raise self._error(CorruptRecordingError,
                                  f'record at byte {offset} claims {length} bytes past the end')
            self._cut(f'record at byte {offset} is cut short (file ends at byte {self._size})')
            return None
        return opcode, offset, self._file.read(length)

    def _parse(self, record_type, opcode: int, offset: int, body: bytes):
        stream = ReadDataStream(BytesIO(body))
        try:
            if record_type is Message:
                return Message.read(stream, len(body))
            return record_type.read(stream)
        except Exception as exc:  # any parse failure of a complete record means damage
            raise self._error(CorruptRecordingError,
                              f'damaged {record_type.__name__} record at byte {offset}: '
                              f'{type(exc).__name__}: {exc}') from exc

    def _records(self) -> Iterator[tuple[int, int, bytes]]:
        if self._pending is not None:
            yield self._pending
            self._pending = None
        while (record := self._next_record()) is not None:
            yield record

    def _read_leading_metadata(self) -> tuple[int, int, bytes] | None:
        while (record := self._next_record()) is not None and record[0] == Opcode.METADATA:
            self._add_metadata(self._parse(Metadata, *record))
        return record

    def _add_metadata(self, record: Metadata) -> None:
        self.metadata[record.name] = dict(record.metadata)

    # -- content -------------------------------------------------------------------------

    def _inner_records(self, opcode: int, offset: int, body: bytes) -> Iterable[Any]:
        if opcode == Opcode.CHUNK:
            chunk = self._parse(Chunk, opcode, offset, body)
            try:
                inner = breakup_chunk(chunk, validate_crc=True)
            except Exception as exc:
                raise self._error(CorruptRecordingError,
                                  f'damaged chunk at byte {offset}: {exc}') from exc
            self.status.chunks += 1
            return inner
        for record_type in (Schema, Channel, Message, Metadata):
            if opcode == getattr(Opcode, record_type.__name__.upper()):
                return [self._parse(record_type, opcode, offset, body)]
        return []  # indexes, statistics, attachments: nothing to recover from them

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[RecordedMessage]:
        """Messages in file order, optionally only those on ``topics``."""
        wanted = None if topics is None else set(topics)
        in_data = True
        for opcode, offset, body in self._records():
            if opcode == Opcode.FOOTER:
                self.status.complete = True
                return
            if opcode == Opcode.DATA_END:
                in_data = False  # the summary repeats what we already have
            if not in_data:
                continue
            for record in self._inner_records(opcode, offset, body):
                if isinstance(record, Schema):
                    self.schemas[record.id] = record
                elif isinstance(record, Channel):
                    self.channels[record.id] = record
                elif isinstance(record, Metadata):
                    self._add_metadata(record)
                elif isinstance(record, Message):
                    message = self._message(record, offset)
                    self.status.messages += 1
                    if wanted is None or message.topic in wanted:
                        yield message
        if not in_data:
            self.status.cut_short = (f'{self.status.cut_short}; all messages are present, '
                                     'only the summary is missing')

    def _message(self, record: Message, offset: int) -> RecordedMessage:
        channel = self.channels.get(record.channel_id)
        if channel is None:
            raise self._error(CorruptRecordingError,
                              f'message of unknown channel {record.channel_id} near byte {offset}')
        schema = self.schemas.get(channel.schema_id)
        return RecordedMessage(channel.topic, schema.name if schema else '', record.log_time,
                               record.publish_time, record.data)

    def decoded(self, topics: Iterable[str] | None = None) -> Iterator[tuple[RecordedMessage, Any]]:
        """Messages with their content decoded by mcap-ros2-support (no ROS installation)."""
        for message in self.messages(topics):
            yield message, self.decode(message)

    def decode(self, message: RecordedMessage) -> Any:
        """One message's content, decoded by mcap-ros2-support (for a reader that decodes only
        a few topics and reads the rest raw)."""
        decode = self._by_topic.get(message.topic)
        if decode is None:
            decode = self._by_topic[message.topic] = self._decoder(message.topic)
        try:
            return decode(message.data)
        except Exception as exc:
            raise self._error(RecordingError, f'cannot decode a {message.type_name} message '
                              f'on {message.topic} at log time {message.log_time_ns}: '
                              f'{type(exc).__name__}: {exc}') from exc

    def _decoder(self, topic: str):
        channel = next(c for c in self.channels.values() if c.topic == topic)
        schema = self.schemas.get(channel.schema_id)
        decoder = self._decoders.decoder_for(channel.message_encoding, schema)
        if decoder is None:
            raise self._error(RecordingError, f'{topic} has no ros2msg schema with cdr encoding')
        return decoder

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> RecordingReader:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()


def summarize(path: str | os.PathLike) -> RecordingSummary:
    """One pass over a recording: metadata, per-topic counts and types, and the read status."""
    counts: dict[str, int] = {}
    start = end = None
    with RecordingReader(path) as reader:
        for message in reader.messages():
            counts[message.topic] = counts.get(message.topic, 0) + 1
            start = message.log_time_ns if start is None else min(start, message.log_time_ns)
            end = message.log_time_ns if end is None else max(end, message.log_time_ns)
        types = {c.topic: reader.schemas[c.schema_id].name if c.schema_id in reader.schemas
                 else '' for c in reader.channels.values()}
        qos = {c.topic: c.metadata.get('offered_qos_profiles', '')
               for c in reader.channels.values()}
        return RecordingSummary(reader.metadata, types, {t: counts.get(t, 0) for t in types},
                                reader.status, start, end, qos)
