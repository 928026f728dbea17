"""``bicycle_sim simulate --output RUN.mcap``: the node's run without a ROS graph.

Same model, settings (:mod:`bicycle_sim.interface.settings`), loop
(:class:`bicycle_sim.loop.simulation.SimulationLoop`: commands, clock, falls), messages
(:mod:`bicycle_sim.ros.messages`) and recording format as the node, stepped as fast as
possible.  Torques come from an optional schedule
(:mod:`bicycle_sim.recording.torque_schedule`: a CSV file with a header row
``time,roll_torque,rear_wheel_torque,steer_torque``, or the same rows in Python; torques
[N m] in the command topics' REP-103 signs); each value holds until the next one in its
column (the run's ``command_timeout`` is 0 unless the overrides set it) and is recorded as a
command received on its topic at its time, like the node records received commands.  The
loop statistics (``/diagnostics``) and ``/clock`` are the node's topics not written
(:data:`bicycle_sim.interface.topics.TOPICS`, ``headless``).
"""

import json
import sys

from std_msgs.msg import Bool, Float64, String

from bicycle_sim.dynamics.backend import stop_reason
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import settings as st, topics
from bicycle_sim.loop.clock import ns_from_s, s_from_ns
from bicycle_sim.loop.simulation import SimulationLoop
from bicycle_sim.recording.torque_schedule import (  # noqa: F401 (read_torques: API)
    MAX_TORQUE_TIME, read_torques, schedule_settings)
from bicycle_sim.ros import headless_adaptive
from bicycle_sim.ros.messages import BicycleMessages, Snapshot
from bicycle_sim.ros.record import RunRecorder
from bicycle_sim.ros.sensors import SensorOutput

#: Simulated time [s] after which the recording's chunk is finished and flushed: a kill or a
#: failed write (disk full) loses at most about this much of a run, however fast it runs.
FLUSH_PERIOD = 1.0


def _settings(overrides):
    """The run's settings: the defaults with ``overrides``, checked (ValueError)."""
    settings = st.defaults()
    unknown = sorted(set(overrides) - set(settings))
    if unknown:
        raise ValueError(f'unknown settings {", ".join(unknown)}; known: '
                         f'{", ".join(sorted(settings))}')
    settings.update(overrides)
    settings.pop('record')
    settings['real_time_factor'] = 0.0   # as fast as possible
    st.check(settings)
    return settings


def simulate_to_mcap(output, duration, overrides=None, torques=None, progress=True,
                     integrator='fixed', rtol=1e-10):
    """Run headless and record to output (.mcap); return a dict with what was done.

    overrides: settings (node parameter names) that differ from the defaults, e.g.
    {'initial_speed': 3.0}; torques: a schedule (a CSV path or rows, see the module
    docstring) or None.
    The run ends at ``duration`` [s], at a fall or when the integration fails.  The recording
    is flushed every :data:`FLUSH_PERIOD` of simulated time; if writing it fails (disk full)
    the run stops there and RecordingError says ``writing PATH failed after N messages: ...``
    (the file keeps those N messages, readable).  integrator 'adaptive' records a torque-free
    run from the dense output of DOP853 at ``rtol`` (:mod:`bicycle_sim.ros.headless_adaptive`).
    """
    settings = _settings(schedule_settings(overrides, torques))
    events = read_torques(torques, duration) if torques is not None else []
    headless_adaptive.check(integrator, settings, torques)
    sim = Simulator(st.resolve_bicycle(settings['bicycle']), dt=1.0 / settings['rate_hz'])
    messages = BicycleMessages.of_settings(sim, settings)
    loop = SimulationLoop(sim, settings, events=events)
    if settings['sensors']:   # the simulated sensors' readings, recorded when due
        SensorOutput(loop, settings, lambda *a: recorder.write(*a))   # (fixed step only)
    source = 'simulate' if integrator == 'fixed' else f'simulate (adaptive, rtol {rtol:g})'
    recorder = RunRecorder(output, sim, settings, source, 0,
                           topics.recorded(settings, headless=True), topics.absolute,
                           flush_every_ns=ns_from_s(FLUSH_PERIOD))
    if integrator == 'adaptive':
        return headless_adaptive.run(output, sim, settings, messages, recorder, duration, rtol,
                                     progress)

    recorded_at = [None]

    def record_state():   # once per clock: a fall may end a run at a publication tick
        if recorded_at[0] == loop.clock_ns:
            return
        recorded_at[0] = loop.clock_ns
        for topic, data in messages.update(Snapshot(sim, loop.clock_ns)).items():
            recorder.write(topic, data, loop.clock_ns)

    def record_end(error=None):   # a fall, or the integration failed (error)
        record_state()
        info = {'event': 'fall', 'clock_ns': loop.clock_ns,
                'reason': loop.fall_reason if error is None else stop_reason(error)}
        if error is not None:
            info['error'] = str(error)
        recorder.write_message(topics.EVENTS_TOPIC, String(data=json.dumps(info)), loop.clock_ns)
        recorder.write_message('fallen', Bool(data=True), loop.clock_ns)

    loop.on_publish = record_state
    loop.on_command = lambda name, value, clock_ns: recorder.write_message(
        name, Float64(data=value), clock_ns)
    loop.on_fall = lambda roll: record_end()
    loop.on_diverge = record_end
    loop.on_reset = lambda: recorder.write_message('fallen', Bool(data=False), loop.clock_ns)
    loop.on_event = lambda kind, info: recorder.write_message(   # resets after falls
        topics.EVENTS_TOPIC, String(data=json.dumps({'event': kind, **info})), info['clock_ns'])
    total = int(round(duration * loop.rate_hz))
    end_ns = loop.clock.at(total)   # the clock, not the steps: on_fall=reset resets those
    shown = -1
    try:
        for topic, msg in messages.static(0).items():
            recorder.write_message(topic, msg, 0)
        recorder.write_message('fallen', Bool(data=False), 0)
        record_state()
        while loop.clock_ns < end_ns and loop.running and not recorder.failed:
            loop.tick(min(loop.clock.steps_at(end_ns) - sim.steps, loop.ticks_to_publication()))
            if progress:
                shown = _progress(loop.clock_ns / end_ns, shown)
    finally:
        recorder.close()
        if progress:
            print(file=sys.stderr)
    fell = loop.fallen or loop.diverged
    return {'output': str(output), 'duration_s': s_from_ns(loop.clock_ns), 'steps': sim.steps,
            'fell': fell, 'fall_time_s': sim.time if fell else None,
            'fall_reason': (loop.fall_reason if loop.fallen else stop_reason(loop.error)
                            if loop.diverged else None),
            'messages': recorder.message_count()}


def _progress(fraction, shown):
    """Draw a progress bar on stderr when the percentage changes; return it."""
    percent = int(fraction * 100)
    if percent != shown:
        bar = '#' * (percent // 4)
        print(f'\rsimulating [{bar:<25}] {percent:3d}%', end='', file=sys.stderr, flush=True)
    return percent
