"""The simulator's side of the recording tap (tether_msgs_py.tap): the messages of its per-step
topics, as they went out or came in, collected from both of its threads and handed to the
recorders in batches on one topic, so that no recorder reads a per-step topic over DDS."""
from __future__ import annotations

import threading
import time

from std_msgs.msg import UInt8MultiArray

from tether_msgs_py import tap
from tether_sim.nodes import qos

# Wall seconds between batches: how far a recording may lag the run (a simulator killed
# outright loses at most this much of it).
PERIOD_S = 0.02
# Bytes after which a batch goes out sooner: a sample must fit Fast DDS's shared-memory
# segment (512 KiB by default) with room to spare.
MAX_BATCH_BYTES = 192 * 1024


class RecordingTap:
    def __init__(self, node, counter):
        """``counter`` (PublishedCounter) publishes the batches, so the simulator's exit waits
        until each recorder has them."""
        self.publisher = node.create_publisher(UInt8MultiArray, tap.TOPIC, qos.TAP)
        self._counter = counter
        self._lock = threading.Lock()
        self._entries: list[bytes] = []
        self._size = 0
        self._due = time.monotonic() + PERIOD_S

    def handshake(self) -> None:
        """An empty batch: once the recorders have acknowledged it, their side of the match is
        complete too, so nothing later is lost to a reader that had not yet seen this writer."""
        self._counter.publish(self.publisher, tap.batch_message([]))

    def add(self, topic: str, log_ns: int, data: bytes) -> None:
        """``data`` as a DDS reader in another process receives it: Fast DDS pads a sample with
        zeros to a multiple of 4 bytes (measured here), so the recording holds the same bytes
        as when the recorder read the topic itself."""
        framed = tap.entry(topic, log_ns, data + bytes(-len(data) % 4))
        with self._lock:
            self._entries.append(framed)
            self._size += len(framed)
            full = self._size >= MAX_BATCH_BYTES
        if full:
            self.flush()

    def flush_if_due(self) -> None:
        if time.monotonic() >= self._due:
            self.flush()

    def flush(self) -> None:
        """Hand over everything collected (in order: the lock is held through the write)."""
        with self._lock:
            self._due = time.monotonic() + PERIOD_S
            if self._entries:
                entries, self._entries, self._size = self._entries, [], 0
                self._counter.publish(self.publisher, tap.batch_message(entries))
