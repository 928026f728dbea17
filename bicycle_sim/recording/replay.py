"""Re-simulate a recorded run from its bicycle parameters, initial state, commands and events.

``bicycle_sim replay RUN.mcap`` uses this: the bicycle parameters, step, settings (torque
limits, command timeout) and initial state come from the run's metadata
(:mod:`bicycle_sim.recording.runs`); the torque commands are applied as the node applied
them (:class:`bicycle_sim.loop.commands.TorqueCommands`, stamped with the simulation clock
[ns] at which they were received, exactly as recorded); the recorded events (resets, pauses,
live setting changes: :attr:`Run.events`) are applied at their clocks, in their recorded order
among the commands and states, through the same :class:`SimulationLoop`.  A reset goes back
to the initial conditions of the settings then in effect and, should they give a different
state, to the state recorded with the reset.  Falls come from the recording too (the loop's
own fall detection is off), so a fall is where the node detected it.  The result is compared
with the recorded states at their stamps [ns].

A file recorded without the ``events`` topic (before it existed) is reproduced up to its
first reset, pause or setting change only: ``events_recorded`` is then False and the CLI says
so.
"""

import bisect

import numpy as np

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import settings as st
from bicycle_sim.interface.topics import EVENTS_TOPIC
from bicycle_sim.loop.clock import s_from_ns
from bicycle_sim.loop.simulation import SimulationLoop
from bicycle_sim.recording import runs


def timeline(run):
    """The run's state samples, commands and events in the order they happened.

    A list of (clock [ns], what, payload): ``('sample', index)``, ``('command', (topic,
    value))`` or ``('event', Event)``.  Between two events items are ordered by clock; an event
    comes after everything the file holds before it (:class:`runs.Event` ``samples`` and
    ``commands``).
    """
    events = list(run.events)
    marks = [e.samples for e in events]
    items = [((bisect.bisect_right(marks, i), 0, int(t), 0, i), 'sample', i)
             for i, t in enumerate(run.time_ns)]
    for name, series in run.commands.items():
        counts = [(e.commands or {}).get(name, 0) for e in events]
        for j, (t, value) in enumerate(zip(series.time_ns, series.values)):
            items.append(((bisect.bisect_right(counts, j), 0, int(t), 1, j), 'command',
                          (name, float(value))))
    items += [((k, 1, e.clock_ns, 0, 0), 'event', e) for k, e in enumerate(events)]
    items.sort(key=lambda item: item[0])
    return [(key[2], what, payload) for key, what, payload in items]


def replay(run):
    """Re-simulate run; return a dict with max_state_deviation and the compared samples.

    max_state_deviation is the largest absolute difference over all recorded samples and all
    sixteen coordinates and speeds (m, rad, m/s, rad/s).  Also: samples_compared,
    commands_applied, duration_s (simulation clock replayed), resets, pauses,
    settings_changes (events applied), resets_restored (resets whose recorded state the
    settings did not give) and events_recorded.
    """
    missing = [what for what, ok in (('bicycle parameters', run.bicycle),
                                     ('initial state', run.initial_q is not None),
                                     ('settings', run.settings)) if not ok]
    if missing:
        raise runs.RunError(f'{run.path}: cannot replay, the file has no '
                            f'{", ".join(missing)} (not recorded by bicycle_sim?)')
    settings = dict(st.defaults(), **run.settings)
    sim = Simulator(run.bicycle, dt=1.0 / int(settings['rate_hz']))
    sim.set_state(run.initial_q, run.initial_u)
    loop = SimulationLoop(sim, settings, clock_ns=run.initial_clock_ns, reset=False)
    recorded = any(t.endswith('/' + EVENTS_TOPIC) for t in run.topics)
    # With events the recorded resets (and states) say where the bicycle fell; the node
    # checks falls at its own step chunks, which replay does not repeat.
    loop.detect_falls = not recorded
    result = {'max_state_deviation': 0.0, 'samples_compared': 0, 'commands_applied': 0,
              'duration_s': 0.0, 'resets': 0, 'pauses': 0, 'settings_changes': 0,
              'resets_restored': 0, 'events_recorded': recorded}
    for t_ns, what, payload in timeline(run):
        target = loop.clock.steps_at(t_ns)
        reached = loop.advance_to(target) == target
        if what == 'sample':
            if reached:
                result['max_state_deviation'] = max(
                    result['max_state_deviation'],
                    float(np.max(np.abs(sim.q - run.q[payload]))),
                    float(np.max(np.abs(sim.u - run.u[payload]))))
                result['samples_compared'] += 1
        elif what == 'command':
            loop.receive(*payload)
            result['commands_applied'] += 1
        else:
            _apply(loop, payload, result)
    result['duration_s'] = s_from_ns(loop.clock_ns - run.initial_clock_ns)
    return result


def _apply(loop, event, result):
    """Apply one recorded event to the loop; count it in result."""
    if event.kind == 'reset':
        loop.reset()
        state = event.info.get('state') or {}
        if 'q' in state and 'u' in state:
            q, u = np.array(state['q'], dtype=float), np.array(state['u'], dtype=float)
            if not (np.array_equal(q, loop.sim.q) and np.array_equal(u, loop.sim.u)):
                loop.sim.set_state(q, u)
                result['resets_restored'] += 1
        result['resets'] += 1
    elif event.kind in ('pause', 'resume'):
        loop.pause(event.kind == 'pause')
        result['pauses'] += event.kind == 'pause'
    elif event.kind == 'settings':
        changes = {k: v for k, v in (event.info.get('settings') or {}).items()
                   if k in loop.settings}
        loop.configure(changes)
        result['settings_changes'] += 1
