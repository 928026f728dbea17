"""``bicycle_sim play``: republish a recording with its timing, for machines without rosbag2.

Messages are published as the recorded CDR bytes (no decoding) on their recorded topics and
types, with the offered QoS of the recording (reliability, durability, depth; what a file of
another tool does not say comes from the topic table, :mod:`bicycle_sim.interface.topics`),
spaced by their recorded log times divided by ``rate``.  With ``--clock``, /clock carries the
recorded time (every message's log time, and at least every 10 ms of recorded time), so nodes
with use_sim_time follow the recording.  ``--loop`` starts over at the end, at the earliest
:data:`MIN_LOOP_PERIOD` after the pass began (no busy loop over a recording spanning no time).
"""

import threading
import time

from bicycle_sim import recording
from bicycle_sim.interface.topics import absolute, DEFAULT_QOS, TOPICS
from bicycle_sim.loop.clock import s_from_ns

CLOCK_PERIOD_NS = 10_000_000
#: Shortest wall time [s] of one pass with ``--loop`` (one /clock period).
MIN_LOOP_PERIOD = s_from_ns(CLOCK_PERIOD_NS)


def table_qos(topic):
    """The topic table's QoS of a recorded topic (any namespace), else the default."""
    for spec in TOPICS:
        name = absolute(spec.name)
        if topic == name or topic.endswith(name) and not spec.name.startswith('/'):
            return spec.qos
    return DEFAULT_QOS


def qos_from_yaml(text, default=DEFAULT_QOS):
    """An rclpy QoSProfile from rosbag2's offered_qos_profiles YAML (first profile).

    What the YAML does not say comes from ``default`` (a :class:`Qos`: the topic table's
    profile of the topic, or the table's default).
    """
    import yaml
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    profiles = yaml.safe_load(text) if text else None
    p = dict(default._asdict(), **(profiles[0] if profiles else {}))

    def policy(enum, value, default):
        if isinstance(value, int):
            return enum(value)
        return getattr(enum, str(value).upper(), default) if value else default
    return QoSProfile(
        depth=int(p.get('depth', 10)) or 10,
        history=policy(HistoryPolicy, p.get('history'), HistoryPolicy.KEEP_LAST),
        reliability=policy(ReliabilityPolicy, p.get('reliability'), ReliabilityPolicy.RELIABLE),
        durability=policy(DurabilityPolicy, p.get('durability'), DurabilityPolicy.VOLATILE))


def play(node, path, rate=1.0, clock=False, loop=False, topics=None, stop=None, delay=1.0):
    """Publish the recording at path from ``node``; return the number of messages published.

    topics: only these (absolute names); stop: a threading.Event that ends playback; delay:
    seconds to wait after creating the publishers (for discovery) before the first message.
    """
    from rosgraph_msgs.msg import Clock

    from bicycle_sim.ros.messages import message_class, stamp

    contents = recording.read_mcap(path, decode=False)
    wanted = set(topics) if topics else set(contents.topics)
    unknown = wanted - set(contents.topics)
    if unknown:
        raise recording.RecordingError(
            f'{path}: no topic {", ".join(sorted(unknown))} in the recording (it has '
            f'{", ".join(sorted(contents.topics))})')
    messages = [m for m in contents.messages if m.topic in wanted and m.topic != '/clock']
    if not messages:
        raise recording.RecordingError(f'{path}: no messages to play')
    publishers = {topic: node.create_publisher(
        message_class(contents.topics[topic]), topic,
        qos_from_yaml(contents.qos.get(topic), table_qos(topic)))
        for topic in {m.topic for m in messages}}
    clock_pub = node.create_publisher(Clock, '/clock', 10) if clock else None
    stop = stop or threading.Event()
    if stop.wait(delay):
        return 0
    published = 0
    while not stop.is_set():
        start_wall = time.monotonic()
        t0 = messages[0].log_time
        next_clock = t0
        for topic, _, log_time, _, data in messages:
            due = start_wall + s_from_ns(log_time - t0) / rate
            while clock_pub is not None and next_clock < log_time and not stop.is_set():
                _sleep_until(start_wall + s_from_ns(next_clock - t0) / rate, stop)
                clock_pub.publish(Clock(clock=stamp(next_clock)))
                next_clock += CLOCK_PERIOD_NS
            if _sleep_until(due, stop):
                return published
            if clock_pub is not None:
                clock_pub.publish(Clock(clock=stamp(log_time)))
                next_clock = log_time + CLOCK_PERIOD_NS
            publishers[topic].publish(data)
            published += 1
        if not loop:
            break
        # At least MIN_LOOP_PERIOD of wall time per pass: a recording spanning no time (all
        # messages at one stamp) would otherwise start over at once, again and again.
        span = s_from_ns(messages[-1].log_time - t0) / rate
        if _sleep_until(start_wall + max(span, MIN_LOOP_PERIOD), stop):
            break
    return published


def _sleep_until(deadline, stop):
    """Sleep until the monotonic deadline; True if stop was set meanwhile."""
    remaining = deadline - time.monotonic()
    if remaining > 0:
        return stop.wait(remaining)
    return stop.is_set()


def run(path, rate=1.0, clock=False, loop=False, topics=None, delay=1.0):
    """Play a recording from a node of its own until the end, Ctrl-C or SIGTERM.

    Returns (messages published, error text or None): any failure of the publishing thread
    is the error text (the caller exits non-zero, as when nothing was published).
    """
    import rclpy
    from rclpy.executors import ExternalShutdownException

    from bicycle_sim.ros.runner import StopSignals
    stop = threading.Event()
    # SIGINT / SIGTERM set stop: the publishing thread ends before the context is shut down.
    signals = StopSignals(stop).install()
    rclpy.init(signal_handler_options=signals.options)
    node = rclpy.create_node('bicycle_sim_play')
    result = {}

    def publish():
        try:
            result['n'] = play(node, path, rate, clock, loop, topics, stop, delay)
        except recording.RecordingError as exc:
            result['error'] = str(exc)
        except Exception as exc:   # noqa: B902 - one error line and a non-zero exit, no trace
            result['error'] = f'playing {path} failed: {type(exc).__name__}: {exc}'
        finally:
            stop.set()
    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    try:
        while not stop.is_set():
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        stop.set()
    finally:
        thread.join(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
        signals.restore()
    return result.get('n', 0), result.get('error')
