"""Reading recordings that are cut short, damaged or not recordings at all."""
import pytest
from mcap.reader import make_reader
from mcap.records import Chunk, Message
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.writer import Writer

from test_recording_format import write_sample
from tether_sim.recording.reader import (CorruptRecordingError, NotMcapError,
                                         NotRos2RecordingError, RecordingError,
                                         RecordingReader, summarize)

pytestmark = pytest.mark.timeout(60)


def messages_in_complete_chunks(path):
    """Counted with mcap's stream reader, independently of our reader."""
    count = 0
    try:
        for record in StreamReader(str(path), emit_chunks=True).records:
            if isinstance(record, Chunk):
                count += sum(isinstance(r, Message) for r in breakup_chunk(record, True))
    except Exception:  # ends inside a record
        pass
    return count


@pytest.fixture
def sample(tmp_path):
    path = tmp_path / 'sample.mcap'
    write_sample(path)
    return path


def test_complete_file_reads_fully(sample):
    recording = summarize(sample)
    assert recording.status.complete and recording.status.cut_short is None
    assert recording.counts == {'/sat1/odom': 300, '/markers': 300}
    assert recording.types['/sat1/odom'] == 'nav_msgs/msg/Odometry'


def summary_start(data: bytes) -> int:
    """Where the data section ends: the footer record (opcode 0x02, before the closing magic)
    names the summary's offset. Serialized messages carry unwritten padding, so the sizes of
    the compressed chunks, and with them this offset, vary from one sample to the next."""
    footer = data[-8 - 29:-8]
    assert footer[0] == 0x02
    return int.from_bytes(footer[9:17], 'little')


@pytest.mark.parametrize('fraction', [0.2, 0.5, 0.77, 0.9])
def test_cut_short_file_yields_every_completed_chunk_and_says_so(sample, tmp_path, fraction):
    data = sample.read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:int(summary_start(data) * fraction)])   # inside the messages
    with RecordingReader(cut) as reader:
        xs = [decoded.pose.pose.position.x for _, decoded in reader.decoded(['/sat1/odom'])]
        status = reader.status
        assert reader.metadata['tether_testbed']['package_version']
    assert not status.complete and 'cut short' in status.cut_short
    assert status.messages == messages_in_complete_chunks(cut) > 0
    assert xs == [float(i) for i in range(len(xs))]


def test_file_cut_in_its_summary_has_every_message(sample, tmp_path):
    data = sample.read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:-40])  # inside the footer / summary offsets
    recording = summarize(cut)
    assert recording.counts == {'/sat1/odom': 300, '/markers': 300}
    assert not recording.status.complete and 'only the summary is missing' in (
        recording.status.cut_short)


@pytest.mark.parametrize('content', [b'', b'timestamp,x\n0,1\n' * 20, b'\x89PNG\r\n\x1a\n' * 4])
def test_foreign_file_is_a_clear_error(tmp_path, content):
    path = tmp_path / 'other.mcap'
    path.write_bytes(content)
    with pytest.raises(NotMcapError, match='not an MCAP recording'):
        RecordingReader(path)


def test_mcap_of_another_profile_is_a_clear_error(tmp_path):
    path = tmp_path / 'other.mcap'
    writer = Writer(str(path))
    writer.start(profile='ros1')
    writer.finish()
    with pytest.raises(NotRos2RecordingError, match="profile is 'ros1'"):
        RecordingReader(path)


def test_magic_only_is_a_clear_error(tmp_path):
    path = tmp_path / 'empty.mcap'
    path.write_bytes(b'\x89MCAP0\r\n')
    with pytest.raises(RecordingError, match='nothing recorded'):
        RecordingReader(path)


def test_damaged_chunk_is_a_clear_error_after_the_intact_messages(sample, tmp_path):
    with open(sample, 'rb') as stream:
        chunk = make_reader(stream).get_summary().chunk_indexes[2]
    data = bytearray(sample.read_bytes())
    inside = chunk.chunk_start_offset + chunk.chunk_length - 40  # in the compressed data
    data[inside:inside + 16] = bytes(16)
    damaged = tmp_path / 'damaged.mcap'
    damaged.write_bytes(bytes(data))
    read = []
    with pytest.raises(CorruptRecordingError, match='damaged.mcap: .*byte'):
        with RecordingReader(damaged) as reader:
            read.extend(reader.messages())
    assert read  # what came before the damage was delivered
