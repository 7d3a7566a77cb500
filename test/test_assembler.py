"""SnapshotAssembler: one snapshot per stamp, whatever order the parts arrive in."""
import random

from tether_msgs_py import conversions as cv, topics
from tether_msgs_py.assembler import SnapshotAssembler
from tether_msgs_py.description import Description
from tether_msgs_py.parts import of_message
from test_wire_contract import assert_same_snapshot
from wire_fixtures import CONTROL_DT, formation_snapshot


def parts(step):
    msgs = cv.formation_messages(formation_snapshot(step, seed=step))
    return [(t, of_message(m)) for t, m in msgs.items()]


def test_interleaved_steps_each_complete_once_on_their_last_part():
    desc = Description.of_formation(formation_snapshot(), CONTROL_DT)
    asm = SnapshotAssembler(desc)
    a, b = parts(1), parts(2)
    stream = [a[0], b[0], a[1], b[1], b[2], a[2], a[3], b[3], b[4]]   # b completes first
    done = [s for s in (asm.add(t, m) for t, m in stream) if s is not None]
    assert [s.step for s in done] == [2]
    assert asm.add(*a[4]) is None and asm.dropped == 1      # step 1 cannot complete after 2
    assert_same_snapshot(done[0], formation_snapshot(2, seed=2))


def test_shuffled_parts_per_step_yield_every_step_in_order():
    desc = Description.of_formation(formation_snapshot(), CONTROL_DT)
    asm = SnapshotAssembler(desc)
    rng = random.Random(0)
    steps = []
    for k in range(20):
        p = parts(k)
        rng.shuffle(p)
        steps += [s.step for s in (asm.add(t, m) for t, m in p) if s is not None]
    assert steps == list(range(20)) and asm.dropped == 0


def test_foreign_topics_are_ignored_and_duplicates_do_not_complete_early():
    desc = Description.of_formation(formation_snapshot(), CONTROL_DT)
    asm = SnapshotAssembler(desc)
    p = parts(3)
    assert asm.add(topics.MARKERS, p[0][1]) is None and asm.ignored == 1
    for t, m in p[:-1] + p[:-1]:
        assert asm.add(t, m) is None
    assert asm.add(*p[-1]).step == 3
