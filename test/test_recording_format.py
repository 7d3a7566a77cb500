"""What the writer puts in the file: the ros2 profile as rosbag2_storage_mcap writes it."""
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2._dynamic import generate_dynamic
from mcap_ros2.decoder import DecoderFactory
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from visualization_msgs.msg import Marker, MarkerArray

from tether_sim import __version__
from tether_sim.recording import msg_definitions, qos_yaml
from tether_sim.recording.metadata import METADATA_NAME, recording_metadata
from tether_sim.recording.writer import RecordingWriter

pytestmark = pytest.mark.timeout(60)
DELIMITER = '=' * 80


def test_schema_text_is_the_msg_file_then_each_dependency_after_a_delimiter():
    text = msg_definitions.full_text('geometry_msgs/msg/Pose')
    msg = msg_definitions.msg_text
    assert text == (msg('geometry_msgs/msg/Pose')
                    + f'\n{DELIMITER}\nMSG: geometry_msgs/Point\n' + msg('geometry_msgs/msg/Point')
                    + f'\n{DELIMITER}\nMSG: geometry_msgs/Quaternion\n'
                    + msg('geometry_msgs/msg/Quaternion'))
    assert msg('geometry_msgs/msg/Point').startswith('# This contains the position')


def test_every_dependency_appears_once():
    text = msg_definitions.full_text('nav_msgs/msg/Odometry')
    names = [line[5:] for line in text.splitlines() if line.startswith('MSG: ')]
    assert len(names) == len(set(names))
    assert set(names) == {
        'std_msgs/Header', 'builtin_interfaces/Time', 'geometry_msgs/PoseWithCovariance',
        'geometry_msgs/Pose', 'geometry_msgs/Point', 'geometry_msgs/Quaternion',
        'geometry_msgs/TwistWithCovariance', 'geometry_msgs/Twist', 'geometry_msgs/Vector3'}
    assert text.count(DELIMITER) == len(names)


@pytest.mark.parametrize('type_name', [
    'nav_msgs/msg/Odometry', 'sensor_msgs/msg/JointState', 'geometry_msgs/msg/WrenchStamped',
    'diagnostic_msgs/msg/DiagnosticArray', 'visualization_msgs/msg/MarkerArray',
    'rosgraph_msgs/msg/Clock', 'rcl_interfaces/msg/Log', 'std_msgs/msg/Float64'])
def test_schema_text_parses_with_mcap_ros2(type_name):
    assert type_name in generate_dynamic(type_name, msg_definitions.full_text(type_name))


def test_unknown_type_is_a_clear_error():
    with pytest.raises(msg_definitions.MessageDefinitionNotFound, match='no_such_msgs/msg/X'):
        msg_definitions.full_text('no_such_msgs/msg/X')


def test_qos_yaml_has_rosbag2_layout_and_round_trips():
    profile = QoSProfile(depth=7, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    text = qos_yaml.dump([profile])
    [parsed] = yaml.safe_load(text)
    assert list(parsed) == ['history', 'depth', 'reliability', 'durability', 'deadline',
                            'lifespan', 'liveliness', 'liveliness_lease_duration',
                            'avoid_ros_namespace_conventions']
    assert parsed['reliability'] == 'best_effort' and parsed['durability'] == 'transient_local'
    assert parsed['history'] == 'keep_last' and parsed['depth'] == 7
    assert qos_yaml.load(text)[0]['deadline'] == profile.deadline.nanoseconds


def write_sample(path, steps=300):
    qos = qos_yaml.dump([QoSProfile(depth=10)])
    with RecordingWriter(str(path), chunk_size=4096, metadata={
            METADATA_NAME: recording_metadata({'preset': 'half_spring_lp40', 'F_t': 2.0})}) as w:
        odom = w.add_channel('/sat1/odom', 'nav_msgs/msg/Odometry', qos, 'RIHS01_00')
        markers = w.add_channel('/markers', 'visualization_msgs/msg/MarkerArray', qos)
        for step in range(steps):
            message = Odometry()
            message.header.stamp.sec, message.header.stamp.nanosec = divmod(step * 10**8, 10**9)
            message.pose.pose.position.x = float(step)
            w.write(odom, serialize_message(message), step * 10**8 + 5)
            w.write(markers, serialize_message(MarkerArray(markers=[Marker(id=step)])),
                    step * 10**8 + 5)


def test_writer_output_opens_in_mcap_reader_and_decodes_message_by_message(tmp_path):
    write_sample(tmp_path / 'a.mcap')
    with open(tmp_path / 'a.mcap', 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        assert {s.name: s.encoding for s in summary.schemas.values()} == {
            'nav_msgs/msg/Odometry': 'ros2msg', 'visualization_msgs/msg/MarkerArray': 'ros2msg'}
        for channel in summary.channels.values():
            assert channel.message_encoding == 'cdr'
            assert yaml.safe_load(channel.metadata['offered_qos_profiles'])[0]['depth'] == 10
            assert 'topic_type_hash' in channel.metadata
        assert summary.statistics.message_count == 600
        assert summary.statistics.chunk_count > 1
        assert {i.compression for i in summary.chunk_indexes} == {'zstd'}
        assert all(i.message_index_offsets for i in summary.chunk_indexes)
        odometry, markers = [], []
        for _, channel, message, decoded in reader.iter_decoded_messages():
            if channel.topic == '/sat1/odom':
                odometry.append(decoded.pose.pose.position.x)
                # publish_time is the header stamp, log_time the time of receipt
                assert message.publish_time == message.log_time - 5
            else:
                markers.append(decoded.markers[0].id)
                assert message.publish_time == message.log_time  # no top-level stamp
        assert odometry == [float(i) for i in range(300)] and markers == list(range(300))
        [metadata] = reader.iter_metadata()
    assert metadata.name == 'tether_testbed'
    assert yaml.safe_load(metadata.metadata['scenario']) == {
        'preset': 'half_spring_lp40', 'F_t': 2.0}
    assert metadata.metadata['package_version'] == __version__
    assert metadata.metadata['ros_distro']


@pytest.mark.parametrize('chunk_size', [512, 256 * 1024])
def test_messages_are_written_byte_for_byte_as_the_mcap_library_writes_them(tmp_path, chunk_size):
    """The writer's one-pack Message records (writer._Writer), against mcap's own add_message:
    times out of order, empty and large payloads, three channels, chunks closed mid-stream."""
    import random

    from mcap.writer import CompressionType, Writer

    from tether_sim.recording.writer import _Writer

    rng = random.Random(7)
    messages = [(rng.randrange(3), rng.randrange(2**40), rng.randrange(2**40), rng.randbytes(rng.choice((0, 3, 200, 5000))))
                for _ in range(2000)]

    def write(cls, path):
        with open(path, 'wb') as f:
            mcap = cls(f, chunk_size=chunk_size, compression=CompressionType.ZSTD)
            mcap.start('ros2', 'test')
            schema = mcap.register_schema('std_msgs/msg/String', 'ros2msg', b'string data')
            channels = [mcap.register_channel(f'/t{i}', 'cdr', schema, {}) for i in range(3)]
            for i, (ch, log_time, publish_time, data) in enumerate(messages):
                mcap.add_message(channels[ch], log_time, data, publish_time, sequence=i % 5)
            mcap.finish()
        return path.read_bytes()
    assert write(_Writer, tmp_path / 'ours.mcap') == write(Writer, tmp_path / 'library.mcap')
