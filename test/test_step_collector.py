"""StepCollector: which controller still owes which reply for the current step."""
import pytest
from geometry_msgs.msg import WrenchStamped

from tether_msgs_py.lockstep import LockstepError, Manifest, StepCollector
from tether_msgs_py.parts import of_message
from tether_msgs_py.stamps import seconds_to_ns, to_stamp

A = Manifest('thrusters', ('/formation/sat1/thrust_command', '/formation/sat2/thrust_command'))
B = Manifest('reels', ('/formation/reels/command',))


def reply(t):
    msg = WrenchStamped()
    msg.header.stamp = to_stamp(t)
    return of_message(msg)


def test_complete_only_when_every_topic_of_every_controller_replied_for_this_step():
    c = StepCollector({'thrusters': A, 'reels': B})
    c.expect(seconds_to_ns(0.2))
    c.add(A.command_topics[0], reply(0.2))
    c.add(A.command_topics[1], reply(0.1))          # stale: last step's
    c.add(B.command_topics[0], reply(0.3))          # early: out of order
    assert not c.complete
    assert c.missing() == [('thrusters', A.command_topics[1]), ('reels', B.command_topics[0])]
    assert (c.stale, c.early) == (1, 1)
    c.add(A.command_topics[1], reply(0.2))
    c.add(B.command_topics[0], reply(0.2))
    assert c.complete
    assert {k: sorted(v) for k, v in c.replies().items()} == {
        'thrusters': sorted(A.command_topics), 'reels': list(B.command_topics)}


def test_next_step_forgets_previous_replies():
    c = StepCollector({'reels': B})
    c.expect(0)
    c.add(B.command_topics[0], reply(0.0))
    c.expect(seconds_to_ns(0.1))
    assert not c.complete and c.missing() == [('reels', B.command_topics[0])]


def test_two_controllers_on_one_topic_are_refused_by_name():
    with pytest.raises(LockstepError, match="'reels' and 'other'"):
        StepCollector({'reels': B, 'other': Manifest('other', B.command_topics)})
