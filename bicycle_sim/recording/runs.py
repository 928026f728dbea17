"""What a recorded run holds besides its messages, and loading a run back (ROS-free).

A run file (written by the node with ``record:=...`` or by ``bicycle_sim simulate --output``)
carries these MCAP metadata records, enough to reproduce the run from the file alone:

``bicycle_sim``
    ``format_version``, ``package_version``, ``model_version``, ``model_key`` (the generated
    code's cache key), ``backend``, ``source`` (``node`` or ``simulate``), ``dt`` [s].
``bicycle_sim.bicycle``
    The Moore parameters of the bicycle, name -> value (``repr`` of the float, exact).
``bicycle_sim.settings``
    The run's settings (the node's ROS parameters), name -> JSON value.  Files recorded before
    this name was introduced hold them as ``bicycle_sim.parameters``; :func:`load_run` reads
    ``bicycle_sim.settings`` and falls back to ``bicycle_sim.parameters``.
``bicycle_sim.initial_state``
    ``q`` and ``u`` (JSON lists, Moore's q1..q8, u1..u8 after the reset) and ``clock_ns``
    (the simulation clock at the reset).

Besides its messages a run records its events on the ``events`` topic (std_msgs/msg/String,
one JSON object each, see :class:`bicycle_sim.loop.simulation.SimulationLoop`'s ``on_event``):
resets, pauses and live setting changes, in :attr:`Run.events` (``()`` for files recorded
before; analysis splits the run into episodes at the resets, replay goes through them).

:func:`load_run` gives the recorded series as NumPy arrays (in the model's conventions, the
mapping of :mod:`bicycle_sim.interface.conventions` undone) and as a pandas DataFrame
(:meth:`Run.dataframe`: REP-103 signs by default, as the topics; model signs on request).  Times
are kept as the integer nanoseconds of the file (``time_ns``: state stamps, command and fall
receive times) beside float seconds (``time``) derived from them with
:mod:`bicycle_sim.loop.clock`, so nothing that needs a clock converts back from seconds.
"""

import json
import pathlib
from typing import Dict, List, NamedTuple, Optional

import numpy as np

from bicycle_sim.errors import RecordingError, RunError
from bicycle_sim.interface import conventions as rc, topics
from bicycle_sim.interface.topics import COMMAND_TOPICS, EVENTS_TOPIC
from bicycle_sim.loop.clock import ns_from_stamp, s_from_ns
from bicycle_sim.recording.reader import read_mcap

FORMAT_VERSION = '1'
SETTINGS_RECORD = 'bicycle_sim.settings'
LEGACY_SETTINGS_RECORD = 'bicycle_sim.parameters'   # its name in files recorded before


def run_metadata(sim, settings, source, clock_ns=0):
    """The metadata records (see the module docstring) for a run starting now from ``sim``."""
    from bicycle_sim.dynamics import codegen
    return {
        'bicycle_sim': {'format_version': FORMAT_VERSION, 'package_version': _version(),
                        'model_version': str(codegen.MODEL_VERSION),
                        'model_key': codegen.model_key(),
                        'backend': sim.backend, 'source': source, 'dt': repr(sim.dt)},
        'bicycle_sim.bicycle': {k: repr(float(v)) for k, v in sim.parameters.items()},
        SETTINGS_RECORD: {k: json.dumps(v) for k, v in settings.items()},
        'bicycle_sim.initial_state': {'q': json.dumps(sim.q.tolist()),
                                      'u': json.dumps(sim.u.tolist()),
                                      'clock_ns': str(int(clock_ns))},
    }


def _version():
    try:
        import importlib.metadata
        return importlib.metadata.version('bicycle_sim')
    except Exception:   # noqa: B902 - not installed (running from the source tree)
        return 'unknown'


class Series(NamedTuple):
    """A scalar time series: times (float [s] and the exact integer [ns]) and values."""

    time: np.ndarray          # [s], s_from_ns(time_ns)
    values: np.ndarray
    time_ns: np.ndarray       # np.int64 [ns]


class Event(NamedTuple):
    """A recorded event of the run (the ``events`` topic): reset, pause, resume, settings.

    ``samples`` and ``commands`` say where it happened among the recorded states and commands
    (how many state samples, and commands of each topic, the file holds before it): several of
    them may share one clock (a paused bicycle is reset at its frozen clock).
    """

    clock_ns: int             # the simulation clock at which it happened [ns]
    kind: str                 # 'reset', 'pause', 'resume' or 'settings'
    info: dict                # the recorded JSON object (reset: cause, state; settings: ...)
    samples: int = 0
    commands: Optional[Dict[str, int]] = None


class Run(NamedTuple):
    """A run loaded from an MCAP file; every array is in SI units and the model's signs."""

    path: pathlib.Path
    complete: bool            # False: the file was not closed (crash); see note
    note: str
    namespace: str            # the topics' common prefix, '' or '/name'
    info: Dict[str, str]      # the 'bicycle_sim' record ({} for files of other tools)
    bicycle: Dict[str, float]  # Moore parameters ({} if not recorded)
    settings: Dict[str, object]
    initial_q: Optional[np.ndarray]
    initial_u: Optional[np.ndarray]
    initial_clock_ns: int
    time: np.ndarray          # state stamps [s], s_from_ns(time_ns)
    time_ns: np.ndarray       # state stamps [ns], np.int64
    q: np.ndarray             # (n, 8) Moore q1..q8
    u: np.ndarray             # (n, 8) Moore u1..u8
    efforts: np.ndarray       # (n, 2) applied (T6, T7) from joint_states, Moore signs
    commands: Dict[str, Series]   # received commands by topic name, ROS signs, receive time
    fallen: List[float]       # receive times [s] at which `fallen` became true
    fallen_ns: List[int]      # the same [ns]
    topics: Dict[str, str]
    message_counts: Dict[str, int]
    #: (n, 3) torques (T4, T6, T7) applied during the step before each state sample, Moore
    #: signs (from the state topic's efforts; None when it has none)
    applied: Optional[np.ndarray] = None
    events: tuple = ()        # Event, in file order; () for files recorded without them
    damaged: int = 0          # messages of the file skipped as damaged (failed CRC, ...)
    #: The ``imu`` readings (recorded with the sensors setting), else None: time_ns (their
    #: stamps: when taken), angular_velocity (n, 3) [rad/s], linear_acceleration (n, 3)
    #: [m/s^2], in the sensor frame (REP-103, bicycle_sim.dynamics.imu).
    imu: Optional[Dict[str, np.ndarray]] = None

    def dataframe(self, signs='rep103'):
        """The state series as a pandas DataFrame indexed by time [s].

        ``signs`` 'rep103' (the default, the package's convention and the ``state``
        topic's): columns x, y, yaw, roll, pitch, rear_wheel, steer, front_wheel, their
        ``_rate`` columns, roll_torque, rear_wheel_torque, steer_torque (the torques applied
        during the step before each sample, in the command topics' signs) and speed (the
        forward speed of the rear contact point [m/s]); 'model' (Moore 2012): columns q1..q8,
        u1..u8, T4, T6, T7 and speed.  ``attrs['signs']`` names the convention.
        """
        import pandas as pd
        data = rc.signed_state(self.q, self.u, signs)
        torques = self.applied
        if torques is None and len(self.efforts) == len(self.time):   # no roll torque known
            torques = np.column_stack([np.full(len(self.time), np.nan), self.efforts])
        if torques is not None:
            data |= rc.signed_torques(torques, signs)
        data['speed'] = forward_speed(self)
        frame = pd.DataFrame(data, index=pd.Index(self.time, name='time'))
        frame.attrs['signs'] = rc.SIGN_NAMES[signs]
        return frame


def _namespace(topics):
    for name in topics:
        if name.endswith('/state'):
            return name[:-len('/state')]
    return None


def _series(times_ns, values):
    time_ns = np.array(times_ns, dtype=np.int64)
    return Series(s_from_ns(time_ns), np.array(values), time_ns)


def _read_run_file(path):
    """The contents of a run file and its namespace; RunError if it is not a run."""
    try:
        contents = read_mcap(path)
    except RecordingError as exc:
        raise RunError(str(exc)) from None
    ns = _namespace(contents.topics)
    if ns is None:
        raise RunError(f'{contents.path}: not a bicycle_sim run: no state topic among '
                       f'{sorted(contents.topics) or "no topics"}')
    expected = {f'{ns}/state': topics.topic('state').type}
    for topic, msgtype in expected.items():
        if contents.topics.get(topic) != msgtype:
            raise RunError(f'{contents.path}: topic {topic} has type '
                           f'{contents.topics.get(topic)!r}, expected {msgtype}')
    _check_decoded(contents, ns)
    return contents, ns


def _check_decoded(contents, ns):
    """RunError unless the topics a run is read from are CDR messages that were decoded."""
    used = {f'{ns}/{rel}' for rel in (
        'state', 'joint_states', 'fallen', EVENTS_TOPIC, topics.IMU_TOPIC,
        topics.LEGACY_IMU_TOPIC) + COMMAND_TOPICS}
    for topic in sorted(used & set(contents.topics)):
        encoding = contents.encodings.get(topic, 'cdr')
        if encoding != 'cdr':
            raise RunError(f'{contents.path}: topic {topic} has message encoding '
                           f'{encoding!r}; a run needs cdr (ROS 2 serialized messages)')
    for m in contents.messages:
        if m.topic in used and isinstance(m.message, (bytes, bytearray)):
            raise RunError(f'{contents.path}: topic {m.topic}: its {m.msgtype} messages cannot '
                           'be decoded (the schema is not a ros2msg definition)')


def _state_order(msg, topic, n):
    """Indices of STATE_NAMES in a state message; RunError naming what it lacks."""
    names = list(msg.name)
    missing = [name for name in rc.STATE_NAMES if name not in names]
    if missing:
        raise RunError(f'topic {topic}: message {n} has no joint {", ".join(missing)} '
                       f'(it has {", ".join(names) or "no names"})')
    for field in ('position', 'velocity'):
        if len(getattr(msg, field)) != len(names):
            raise RunError(f'topic {topic}: message {n} has {len(getattr(msg, field))} '
                           f'{field} values for {len(names)} joints')
    return [names.index(name) for name in rc.STATE_NAMES]


def _joint_efforts(msg, topic, n):
    """(T6, T7) of a joint_states message, Moore signs; RunError naming what it lacks."""
    names, effort = list(msg.name), list(msg.effort)
    wanted = rc.JOINT_NAMES[:2]   # rear_wheel_joint, steer_joint
    missing = [name for name in wanted if name not in names]
    if missing:
        raise RunError(f'topic {topic}: message {n} has no joint {", ".join(missing)} '
                       f'(it has {", ".join(names) or "no names"})')
    if len(effort) != len(names):
        raise RunError(f'topic {topic}: message {n} has {len(effort)} effort values for '
                       f'{len(names)} joints ({", ".join(wanted)} needed)')
    return tuple(-effort[names.index(name)] for name in wanted)   # ROS: (-T6, -T7, 0)


def _collect(messages, ns):
    """The series of a run's messages (see :class:`Run`) and the message counts by topic."""
    signs = np.array([rc.STATE_SIGNS[n] for n in rc.STATE_NAMES])
    times_ns, qs, us, efforts, fallen_ns, applied, events = [], [], [], [], [], [], []
    torque_index = [rc.STATE_NAMES.index(n) for n in ('roll', 'rear_wheel', 'steer')]
    commands = {name: ([], []) for name in COMMAND_TOPICS}
    imu = ([], [], [])
    counts: Dict[str, int] = {}
    # After a reset of the clock to 0 (reset_simulation) the stamps start again; the file's
    # log times go on, and so do the run's times: the stamps plus the clock before the reset.
    offset_ns = 0
    for m in messages:
        counts[m.topic] = counts.get(m.topic, 0) + 1
        rel = m.topic[len(ns) + 1:] if m.topic.startswith(ns + '/') else m.topic
        msg = m.message
        if rel == 'state':
            order = _state_order(msg, m.topic, counts[m.topic])
            times_ns.append(ns_from_stamp(msg.header.stamp) + offset_ns)
            qs.append(np.asarray(msg.position)[order] * signs)
            us.append(np.asarray(msg.velocity)[order] * signs)
            if len(msg.effort) == len(msg.name):
                applied.append((np.asarray(msg.effort)[order] * signs)[torque_index])
        elif rel == 'joint_states':
            efforts.append(_joint_efforts(msg, m.topic, counts[m.topic]))
        elif rel in commands:
            commands[rel][0].append(m.log_time)
            commands[rel][1].append(msg.data)
        elif rel in (topics.IMU_TOPIC, topics.LEGACY_IMU_TOPIC):   # (older recordings: imu)
            imu[0].append(ns_from_stamp(msg.header.stamp) + offset_ns)
            for values, v in ((imu[1], msg.angular_velocity), (imu[2], msg.linear_acceleration)):
                values.append((v.x, v.y, v.z))
        elif rel == 'fallen' and msg.data:
            fallen_ns.append(int(m.log_time))
        elif rel == EVENTS_TOPIC:
            new = _event(msg.data, m.log_time, len(times_ns), commands)
            offset_ns += sum(int(e.info.get('time_reset_from_ns', 0)) for e in new)
            events.extend(new)
    time_ns = np.array(times_ns, dtype=np.int64)
    return dict(
        time=s_from_ns(time_ns), time_ns=time_ns,
        q=np.array(qs).reshape(-1, 8), u=np.array(us).reshape(-1, 8),
        efforts=np.array(efforts).reshape(-1, 2),
        commands={k: _series(t, v) for k, (t, v) in commands.items()},
        fallen=[s_from_ns(t) for t in fallen_ns], fallen_ns=fallen_ns, message_counts=counts,
        applied=np.array(applied).reshape(-1, 3) if len(applied) == len(qs) else None,
        events=tuple(events),
        imu=None if not imu[0] else {
            'time_ns': np.array(imu[0], dtype=np.int64), 'angular_velocity': np.array(imu[1]),
            'linear_acceleration': np.array(imu[2])})


def _event(text, log_time, samples, commands):
    """[Event] of one events message ([] if it is not a JSON object naming an event)."""
    try:
        info = json.loads(text)
    except ValueError:
        return []
    if not isinstance(info, dict) or not isinstance(info.get('event'), str):
        return []
    return [Event(int(log_time), info['event'], info, samples,
                  {name: len(times) for name, (times, _) in commands.items()})]


def load_run(path) -> Run:
    """Load a recorded run; raises RunError if the file lacks what a run needs."""
    contents, ns = _read_run_file(path)
    meta = contents.metadata
    init = meta.get('bicycle_sim.initial_state', {})
    settings = meta.get(SETTINGS_RECORD, meta.get(LEGACY_SETTINGS_RECORD, {}))
    return Run(
        path=contents.path, complete=contents.complete, note=contents.note, namespace=ns,
        info=meta.get('bicycle_sim', {}),
        bicycle={k: float(v) for k, v in meta.get('bicycle_sim.bicycle', {}).items()},
        settings={k: json.loads(v) for k, v in settings.items()},
        initial_q=np.array(json.loads(init['q'])) if 'q' in init else None,
        initial_u=np.array(json.loads(init['u'])) if 'u' in init else None,
        initial_clock_ns=int(init.get('clock_ns', 0)),
        topics=contents.topics, damaged=contents.damaged, **_collect_run(contents, ns))


def _collect_run(contents, ns):
    """:func:`_collect` with the file's name in its RunError."""
    try:
        return _collect(contents.messages, ns)
    except RunError as exc:
        raise RunError(f'{contents.path}: {exc}') from None


def speed(run):
    """Ground speed [m/s] of the rear contact point at each state sample."""
    return np.hypot(run.u[:, 0], run.u[:, 1])


def forward_speed(run):
    """Forward speed [m/s] of the rear contact point (negative riding backwards): its
    velocity along the heading, u1 cos q3 + u2 sin q3 (the same in either sign convention)."""
    return run.u[:, 0] * np.cos(run.q[:, 2]) + run.u[:, 1] * np.sin(run.q[:, 2])


def episodes(run):
    """The run's episodes, split at the recorded resets: ``(start, stop, state)`` with the
    sample range [start, stop) and the (q, u) arrays the reset recorded (None for the first
    episode, or when the file has none): the episode begins there, maybe before its first
    sample."""
    n = len(run.q)
    states = {0: None}
    for e in run.events:
        if e.kind == 'reset' and 0 < e.samples < n:
            state = e.info.get('state') or {}
            states[e.samples] = ((np.array(state['q'], dtype=float),
                                  np.array(state['u'], dtype=float))
                                 if 'q' in state and 'u' in state else None)
    bounds = sorted(states) + [n]
    return [(a, b, states[a]) for a, b in zip(bounds[:-1], bounds[1:])]


def distance(run):
    """Distance [m] travelled by the rear contact point (sum of straight segments within each
    episode, from the state it was reset to: the jump back at a reset is not travelled)."""
    total = 0.0
    for start, stop, state in episodes(run):
        xy = run.q[start:stop, :2]
        if state is not None:
            xy = np.vstack([state[0][:2], xy])
        total += float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
    return total


def fall_time(run):
    """Stamp [s] of the first fall, from the `fallen` topic or |roll| > fall_angle."""
    candidates = list(run.fallen)
    angle = run.settings.get('fall_angle')
    if angle is not None and len(run.q):
        beyond = np.nonzero(np.abs(run.q[:, 3]) > float(angle))[0]
        if len(beyond):
            candidates.append(float(run.time[beyond[0]]))
    return min(candidates) if candidates else None


def setting_at(run, name, clock_ns):
    """The value of a setting at a clock [ns]: the run's, then its recorded live changes."""
    value = run.settings.get(name)
    for event in run.events:
        if event.clock_ns > clock_ns:
            break
        if event.kind == 'settings' and name in (event.info.get('settings') or {}):
            value = event.info['settings'][name]
    return value


def torque_free(run):
    """True if no torque acted during the run.

    No applied torque (the recorded efforts) was non-zero, and no command was taken as a
    non-zero torque: non-finite commands are dropped by the simulator and a limit of 0 clamps
    to 0, so neither acts (a command between two samples still counts).
    """
    applied = run.applied if run.applied is not None else run.efforts
    if len(applied) and np.any(applied):
        return False
    for name, series in run.commands.items():
        for t_ns, value in zip(series.time_ns, series.values):
            if np.isfinite(value) and value != 0.0 \
                    and setting_at(run, f'max_{name}', int(t_ns)) != 0.0:
                return False
    return True
