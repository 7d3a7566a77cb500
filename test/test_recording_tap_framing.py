"""The recording tap's framing (tether_msgs_py.tap): what the simulator packs, the recorder
unpacks entry for entry, as the UInt8MultiArray it travels as."""
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import UInt8MultiArray

from tether_msgs_py import tap

ENTRIES = [('/formation/state', 1_000_000_000, bytes(range(256)) * 6),
           ('/clock', 0, b'\x00\x01\x00\x00' + bytes(8)),
           ('/formation/sat1/thrust_command', 2**62, b''),
           ('/ünïcode/topic', -5, b'\xff' * 3)]


def framed(entries=ENTRIES) -> bytes:
    return tap.batch_message([tap.entry(*e) for e in entries])


def test_entries_come_back_in_order_with_their_log_times():
    assert list(tap.entries(framed())) == ENTRIES


def test_a_batch_is_the_uint8_multi_array_ros_serializes():
    body = b''.join(tap.entry(*e) for e in ENTRIES)
    assert framed() == serialize_message(UInt8MultiArray(data=body))
    assert bytes(deserialize_message(framed(), UInt8MultiArray).data) == body


@pytest.mark.parametrize('padding', [1, 2, 3])
def test_the_padding_dds_adds_to_a_sample_is_no_entry(padding):
    assert list(tap.entries(framed() + bytes(padding))) == ENTRIES


def test_an_empty_batch_has_no_entries():
    assert list(tap.entries(tap.batch_message([]))) == []


@pytest.mark.parametrize('damage, says', [
    (lambda b: b[:10], 'not a tap batch'),
    (lambda b: b'\x00\x00\x00\x00' + b[4:], 'not a tap batch'),
    (lambda b: b + bytes(4), 'data bytes'),
    (lambda b: b[:-1], 'data bytes'),
])
def test_a_damaged_batch_is_refused_by_name(damage, says):
    with pytest.raises(tap.MalformedBatch, match=says):
        list(tap.entries(damage(framed())))


def test_an_entry_that_runs_past_its_batch_is_refused():
    whole = tap.entry('/t', 1, bytes(100))
    cut = tap.batch_message([whole[:-10]])
    with pytest.raises(tap.MalformedBatch, match='runs past the batch'):
        list(tap.entries(cut))
