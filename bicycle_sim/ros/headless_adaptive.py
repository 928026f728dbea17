"""``bicycle_sim simulate --integrator adaptive --output RUN.mcap``: a torque-free recording
from the adaptive integrator's dense output.

The same settings, messages and recording format as :func:`bicycle_sim.ros.headless.
simulate_to_mcap`, and the state topics at the same clocks (every ``rate_hz /
publish_rate_hz`` steps of the step clock), but the states come from
:meth:`Simulator.trajectory <bicycle_sim.dynamics.simulator.Simulator.trajectory>` (DOP853)
instead of fixed RK4 steps through the loop: there are no torque commands to honour at steps.
Falls (``|roll| > fall_angle`` or ``|steer| > steer_limit``) are detected at the recorded
samples and end the run there; runs that reset after a fall (``on_fall: reset``) and the
simulated sensors, which the loop's steps drive, need the fixed integrator.
"""

import json
import sys

from std_msgs.msg import Bool, String

from bicycle_sim.dynamics import adaptive
from bicycle_sim.dynamics.backend import stop_reason
from bicycle_sim.dynamics.names import ROLL, STEER
from bicycle_sim.errors import IntegrationError
from bicycle_sim.interface.topics import EVENTS_TOPIC
from bicycle_sim.loop.clock import ns_from_s, s_from_ns, StepClock
from bicycle_sim.ros.messages import Snapshot

#: Recorded samples per Simulator.trajectory call (a fall ends the run within it).
BATCH = 100


def check(integrator, settings, torques):
    """ValueError unless integrator is 'fixed', or 'adaptive' for a run it can record."""
    if integrator not in ('fixed', 'adaptive'):
        raise ValueError(f"integrator must be 'fixed' or 'adaptive', got {integrator!r}")
    why = integrator == 'adaptive' and (
        'torque commands are applied at fixed steps' if torques else
        'on_fall: reset restarts the run through the loop' if settings['on_fall'] != 'stop'
        else "the simulated sensors are driven by the loop's steps" if settings.get('sensors')
        else None)
    if why:
        raise ValueError(f'--integrator adaptive cannot record this run: {why} (use fixed)')


def run(output, sim, settings, messages, recorder, duration, rtol=1e-10, progress=False):
    """:func:`bicycle_sim.ros.headless.simulate_to_mcap` with the adaptive integrator: record,
    close the recording and return the same dict (steps: the adaptive steps)."""
    from bicycle_sim.ros.headless import _progress
    shown = [-1]

    def show(fraction):
        shown[0] = _progress(fraction, shown[0])
    try:
        end_ns, reason, steps = record(sim, settings, messages, recorder, duration, rtol,
                                       show if progress else None)
    finally:
        recorder.close()
        if progress:
            print(file=sys.stderr)
    return {'output': str(output), 'duration_s': s_from_ns(end_ns), 'steps': steps,
            'fell': reason is not None,
            'fall_time_s': s_from_ns(end_ns) if reason is not None else None,
            'fall_reason': reason, 'messages': recorder.message_count()}


def record(sim, settings, messages, recorder, duration, rtol=1e-10, progress=None):
    """Record the torque-free run of ``sim`` (at its initial state) for ``duration`` [s].

    ``messages``: the run's BicycleMessages; ``recorder``: its RunRecorder (the static
    messages and the initial state are written here too); ``progress(fraction)`` is called
    after each batch.  Returns (clock_ns at the end, fall reason or None, adaptive steps).
    """
    clock = StepClock(settings['rate_hz'])
    ratio = int(round(settings['rate_hz'] / settings['publish_rate_hz']))
    total = int(round(duration * settings['rate_hz']))
    clocks = [clock.at(k) for k in range(ratio, total + 1, ratio)]

    def write(clock_ns):
        for topic, data in messages.update(Snapshot(sim, clock_ns)).items():
            recorder.write(topic, data, clock_ns)

    for topic, msg in messages.static(0).items():
        recorder.write_message(topic, msg, 0)
    recorder.write_message('fallen', Bool(data=False), 0)
    write(0)
    end_ns, reason, steps, failed = 0, None, 0, None
    for k in range(0, len(clocks), BATCH):
        batch = clocks[k:k + BATCH]
        try:
            result = adaptive.advance(sim, times=[s_from_ns(c) for c in batch], rtol=rtol)
            samples, steps = zip(batch, result.q, result.u), steps + result.steps
        except IntegrationError as exc:   # the samples before the failure, then diverged
            failed = (ns_from_s(sim.time), sim.q, sim.u, stop_reason(exc))
            samples = zip(batch, *exc.partial)
        for clock_ns, q, u in samples:
            sim.set_state(q, u)
            write(clock_ns)
            end_ns = clock_ns
            if abs(q[ROLL]) > settings['fall_angle'] or abs(q[STEER]) > settings['steer_limit']:
                reason = 'roll' if abs(q[ROLL]) > settings['fall_angle'] else 'steer'
                break
        if failed and not reason:   # the last good state, at its clock
            reason, end_ns = failed[3], max(end_ns + 1, failed[0])
            sim.set_state(failed[1], failed[2])
            write(end_ns)
        if reason or recorder.failed:
            break
        if progress is not None:
            progress(min(1.0, (k + len(batch)) / max(1, len(clocks))))
    if reason:
        event = {'event': 'fall', 'clock_ns': end_ns, 'reason': reason}
        recorder.write_message(EVENTS_TOPIC, String(data=json.dumps(event)), end_ns)
        recorder.write_message('fallen', Bool(data=True), end_ns)
    return end_ns, reason, steps
