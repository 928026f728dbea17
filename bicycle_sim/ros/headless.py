"""``bicycle_sim simulate --output RUN.mcap``: the node's run without a ROS graph.

Same model, settings (:mod:`bicycle_sim.settings`), command logic
(:class:`bicycle_sim.commands.TorqueCommands`), messages (:mod:`bicycle_sim.ros_messages`) and
recording format as the node, stepped as fast as possible.  Torques come from an optional CSV
file with a header row ``time,roll_torque,rear_wheel_torque,steer_torque`` (time [s] from the
start, torques [N m] in the command topics' REP-103 signs; an empty cell means no new command
on that topic); each row is a command received at that time, recorded on its topic like the
node records received commands.  The loop statistics (``diagnostics``) are the node's only
topic not written: there is no real-time loop here.
"""

import csv
import math
import sys

import numpy as np

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.errors import IntegrationError
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface import settings as st
from bicycle_sim.loop.commands import NAMES, StepClock, step_with_commands, TorqueCommands
from bicycle_sim.recording import McapRecorder, qos_profile
from bicycle_sim.recording.runs import run_metadata


def read_torques(path):
    """Commands from a CSV file: sorted list of (time_ns, topic name, value)."""
    events = []
    try:
        with open(path, newline='') as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            unknown = [c for c in header if c not in ('time',) + NAMES]
            if 'time' not in header or unknown:
                raise ValueError(f'{path}: the header must be time and some of '
                                 f'{", ".join(NAMES)}; got {", ".join(header) or "nothing"}')
            for line, row in enumerate(reader, start=2):
                try:
                    t = float(row['time'])
                    if not (math.isfinite(t) and t >= 0):
                        raise ValueError
                except (TypeError, ValueError):
                    raise ValueError(f'{path}:{line}: time must be a finite number >= 0, '
                                     f'got {row["time"]!r}') from None
                for name in NAMES:
                    cell = (row.get(name) or '').strip()
                    if cell:
                        try:
                            value = float(cell)
                        except ValueError:
                            raise ValueError(f'{path}:{line}: {name} must be a number, '
                                             f'got {cell!r}') from None
                        events.append((int(round(t * 1e9)), name, value))
    except OSError as exc:
        raise ValueError(f'cannot read torques file {path}: {exc.strerror}') from None
    events.sort(key=lambda e: e[0])
    return events


def simulate_to_mcap(output, duration, overrides=None, torques=None, progress=True):
    """Run headless and record to output (.mcap); return a dict with what was done.

    overrides: settings (node parameter names) that differ from the defaults, e.g.
    {'initial_speed': 3.0}; torques: a CSV path (see the module docstring) or None.
    """
    from rclpy.serialization import serialize_message

    from bicycle_sim.ros.messages import (BicycleMessages, COMMAND_MESSAGE, COMMAND_TYPE,
                                          FALLEN_MESSAGE, FALLEN_TOPIC, Snapshot, STATE_TOPICS)
    settings = st.defaults()
    unknown = sorted(set(overrides or {}) - set(settings))
    if unknown:
        raise ValueError(f'unknown settings {", ".join(unknown)}; known: '
                         f'{", ".join(sorted(settings))}')
    settings.update(overrides or {})
    settings.pop('record')
    settings['real_time_factor'] = 0.0   # as fast as possible
    rate_hz = int(settings['rate_hz'])
    ratio = st.publish_ratio(rate_hz, settings['publish_rate_hz'])
    events = read_torques(torques) if torques else []

    sim = Simulator(st.resolve_bicycle(settings['bicycle']), dt=1.0 / rate_hz)
    messages = BicycleMessages(sim, settings['frame_id'], settings['base_frame_id'])
    sim.reset(**rc.initial_conditions_to_moore(
        **{name: settings['initial_' + name] for name in st.INITIAL}))
    commands = TorqueCommands({n: settings['max_' + n] for n in NAMES},
                              int(round(settings['command_timeout'] * 1e9)))
    recorder = McapRecorder(output, run_metadata(sim, settings, 'simulate', 0))
    qos = qos_profile(depth=10)
    for topic, msgtype in STATE_TOPICS.items():
        recorder.add_topic('/' + topic, msgtype, qos)
    recorder.add_topic('/' + FALLEN_TOPIC[0], FALLEN_TOPIC[1],
                       qos_profile(depth=1, durability='transient_local'))
    for name in NAMES:
        recorder.add_topic('/' + name, COMMAND_TYPE, qos)

    clock = StepClock(rate_hz)

    def record_state():
        snap = Snapshot(sim, clock.at(sim.steps))
        for topic, msg in messages.update(snap).items():
            recorder.write('/' + topic, serialize_message(msg), snap.clock_ns)

    def record_command(name, value, clock_ns):
        recorder.write('/' + name, serialize_message(COMMAND_MESSAGE(data=value)), clock_ns)

    def fallen():
        return abs(sim.q[3]) > fall_angle

    total = int(round(duration * rate_hz))
    fall_angle = settings['fall_angle']
    fell_at = None
    next_event = 0
    shown = -1
    try:
        recorder.write('/fallen', serialize_message(FALLEN_MESSAGE(data=False)), 0)
        record_state()
        while sim.steps < total:
            # Step to the next publication (commands may split it), or to a fall.
            publication = min(total, (sim.steps // ratio + 1) * ratio)
            try:
                next_event = step_with_commands(sim, clock, commands, events, next_event,
                                                publication, record_command, fallen)
            except IntegrationError:
                fell_at = sim.time
                break
            if sim.steps % ratio == 0:
                record_state()
            if fallen():
                fell_at = sim.time
                break
            if progress:
                shown = _progress(sim.steps / total, shown)
        if fell_at is not None:
            record_state()
            recorder.write('/fallen', serialize_message(FALLEN_MESSAGE(data=True)),
                           clock.at(sim.steps))
    finally:
        recorder.close()
        if progress:
            print(file=sys.stderr)
    return {'output': str(output), 'duration_s': sim.time, 'steps': sim.steps,
            'fell': fell_at is not None, 'fall_time_s': fell_at,
            'messages': int(np.sum(list(recorder.message_counts.values())))}


def _progress(fraction, shown):
    """Draw a progress bar on stderr when the percentage changes; return it."""
    percent = int(fraction * 100)
    if percent != shown:
        bar = '#' * (percent // 4)
        print(f'\rsimulating [{bar:<25}] {percent:3d}%', end='', file=sys.stderr, flush=True)
    return percent
