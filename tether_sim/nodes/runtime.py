"""Runtime plumbing every node uses: node creation, a fast spin, and the process main.

``Waiter.spin_once`` replaces the executor's: it keeps one rcl wait set over the node's
subscriptions, services and timers, takes ready messages itself and calls the subscription's
callback, and hands only services and timers to the executor. The executor rebuilds its wait
set and task machinery on every call; skipping that is what makes >= 1,000 lockstep steps/s
possible (measured here: 1,640 vs 690 steps/s for the same 5-in/3-out exchange).
"""
from __future__ import annotations

import sys
import time
import traceback
from collections.abc import Callable
from typing import NoReturn

import rclpy
from rclpy.clock import ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerGuardCondition
from rclpy.subscription import Subscription
from rclpy.time import Time

from tether_msgs_py import parts
from tether_sim.console import EXIT_FAILED, EXIT_INTERRUPTED
from tether_msgs_py.lockstep import LockstepError
from tether_sim.nodes.dds_profile import use_in_this_process
from tether_sim.nodes.exit_watchdog import ExitWatchdog
from tether_sim.nodes.launcher_death import follow_launcher

CLOCK_TOPIC = '/clock'
# Wall seconds a follower off the lockstep path (monitor, recorder) sleeps between wakes, then
# takes every message queued meanwhile (qos.STREAM_DEPTH steps of headroom): it does not wake
# per step on the cores the lockstep loop needs.
FOLLOWER_BATCH_S = 0.01


def make_node(name: str, *, use_sim_time: bool) -> Node:
    """A node with use_sim_time fixed by its role: the simulator owns /clock (False), every
    other node follows it (True), so stamps and node clocks agree in lockstep and replay."""
    return rclpy.create_node(name, parameter_overrides=[Parameter('use_sim_time', value=use_sim_time)])


class OwnClock:
    """The node clock of the node that publishes /clock, set directly instead of heard back.

    The simulator runs on sim time like every node (use_sim_time true, so its logs and clock
    read sim time), but hearing its own /clock over DDS costs a delivery and a callback per
    step on the lockstep path (measured here: 788 vs 937 steps/s for simulator and
    controller). So the TimeSource's /clock subscription is removed and ``set(ns)`` moves the
    clock as each tick is published; with use_sim_time false the clock stays wall time.
    """

    def __init__(self, node: Node):
        self._clock = node.get_clock() if node.get_parameter('use_sim_time').value else None
        if self._clock is not None:
            for sub in [s for s in node.subscriptions if s.topic_name == CLOCK_TOPIC]:
                node.destroy_subscription(sub)

    def set(self, ns: int) -> None:
        if self._clock is not None:
            self._clock.set_ros_time_override(Time(nanoseconds=ns, clock_type=ClockType.ROS_TIME))


def subscribe_parts(node: Node, msg_type, topic: str, callback: Callable, qos,
                    on_malformed: Callable | None = None, with_bytes: bool = False,
                    taken: Callable | None = None) -> None:
    """Raw subscription whose callback gets ``(topic, part)`` (``(topic, part, data)`` with
    ``with_bytes``, for a receiver that passes the message on as it came): the CDR bytes are
    read directly (tether_msgs_py.parts), skipping rclpy's deserialization into message
    objects. Bytes that do not decode go to ``on_malformed(topic, error)`` when given (a
    receiver facing outside senders must survive them), else the MalformedMessage propagates.
    ``taken(topic, data)``, when given, first gets every message as it came, malformed or not."""
    def take(data: bytes) -> None:
        if taken is not None:
            taken(topic, data)
        try:
            part = parts.decode(msg_type, data)
        except parts.MalformedMessage as err:
            if on_malformed is None:
                raise
            on_malformed(topic, err)
            return
        if with_bytes:
            callback(topic, part, data)
        else:
            callback(topic, part)
    node.create_subscription(msg_type, topic, take, qos, raw=True)


class Waiter:
    def __init__(self, node: Node):
        self.node = node
        self.executor = SingleThreadedExecutor(context=node.context)
        self.executor.add_node(node)
        self._sigint = SignalHandlerGuardCondition(context=node.context)
        self._entities = None   # the node's subscriptions, services and timers last seen
        self._wait_set = None

    def _refresh(self) -> None:
        """Resize the wait set and cache the entities' handles when entities come or go."""
        node = self.node
        entities = (tuple(node.subscriptions), tuple(node.services), tuple(node.timers))
        if entities == self._entities:
            return
        subs, services, timers = entities
        self._wait_set = _rclpy.WaitSet(len(subs), 1, len(timers), 0, len(services), 0, node.context.handle)
        self._entities = entities
        self._subs = [(s, s.handle, s.handle.pointer) for s in subs]
        self._others = [(self._wait_set.add_service, s.handle) for s in services] + \
                       [(self._wait_set.add_timer, t.handle) for t in timers]
        self._guard = self._sigint.handle

    def spin_once(self, timeout_s: float) -> None:
        """Wait up to timeout_s for anything, dispatch what is ready. Raises
        ExternalShutdownException once the context is shut down (SIGINT/SIGTERM)."""
        context = self.node.context
        if not context.ok():
            raise ExternalShutdownException()
        self._refresh()
        ws = self._wait_set
        ws.clear_entities()
        for _, handle, _ in self._subs:
            ws.add_subscription(handle)
        for add, handle in self._others:
            add(handle)
        ws.add_guard_condition(self._guard)
        ws.wait(int(timeout_s * 1e9))
        if not context.ok():
            raise ExternalShutdownException()
        ready = ws.get_ready_entities('subscription')
        for sub, _, pointer in self._subs:
            if pointer in ready:
                _drain(sub)
        if ws.get_ready_entities('service') or ws.get_ready_entities('timer'):
            self.executor.spin_once(timeout_sec=0.0)

    def spin_until(self, predicate: Callable[[], bool], timeout_s: float, poll_s: float = 0.05) -> bool:
        """Spin until predicate() is true; False if timeout_s passed first (wall clock)."""
        deadline = time.monotonic() + timeout_s
        while not predicate():
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self.spin_once(min(poll_s, left))
        return True


def _drain(sub: Subscription) -> None:
    """Take every queued message (fewer waits than one per message) and run the callback."""
    with_info = sub._callback_type is Subscription.CallbackType.WithMessageInfo
    while (taken := sub.handle.take_message(sub.msg_type, sub.raw)) is not None:
        if with_info:
            sub.callback(*taken)
        else:
            sub.callback(taken[0])


def node_main(build: Callable[[], object], args: list[str] | None = None) -> NoReturn:
    """Process entry point: ``build()`` (called after rclpy.init) returns an object with
    ``.node`` and ``.run() -> int``. Ctrl-C and SIGTERM end it cleanly (exit 130, also when
    the signal lands inside an rcl call, which then fails on the shut-down context), and so
    does the death of the launcher that started it (``launcher_death``); a LockstepError is
    logged as the node's error and exits 1. Once ``run()`` has returned, the node is destroyed
    and rclpy shut down under an ExitWatchdog, and the process ends with the earned code."""
    follow_launcher()
    use_in_this_process()
    watchdog = ExitWatchdog()
    runner = None
    try:
        rclpy.init(args=args)
        runner = build()
        code = _run(runner)
    except (KeyboardInterrupt, ExternalShutdownException):
        code = EXIT_INTERRUPTED
    except SystemExit as stop:   # a node that cannot start (bad parameter, port taken): its one line
        if isinstance(stop.code, str):
            print(stop.code, file=sys.stderr, flush=True)
        code = stop.code if isinstance(stop.code, int) else EXIT_FAILED
    except Exception:   # a bug or bad input: the traceback is the message, and shutdown still runs
        traceback.print_exc()
        code = EXIT_FAILED
    watchdog.arm(code)
    shutdown(watchdog, runner.node if runner is not None else None)
    watchdog.exit()


def _run(runner) -> int:
    try:
        return runner.run()
    except LockstepError as err:
        runner.node.get_logger().error(str(err))
        print(f'error: {err}', file=sys.stderr, flush=True)
        return EXIT_FAILED
    except _rclpy.RCLError:
        if runner.node.context.ok():
            raise
        return EXIT_INTERRUPTED   # a signal shut the context down mid-call (e.g. publish)


def shutdown(watchdog: ExitWatchdog, node: Node | None) -> None:
    """Destroy the node, shut rclpy down and destroy its context, naming each step; an
    interrupt on the way out only ends that step early."""
    steps = [('destroying the node', node.destroy_node if node is not None else None),
             ('shutting rclpy down', rclpy.try_shutdown),
             ('destroying the context', rclpy.get_default_context().destroy)]
    for name, call in steps:
        if call is None:
            continue
        watchdog.step(name)
        try:
            call()
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except Exception as err:   # the work is done: a failing step only gets a line
            print(f'warning: {name} failed: {err!r}', file=sys.stderr, flush=True)
