"""The real ``ros2`` command line against the node, on a colcon-built workspace.

Clients nobody here wrote: ``ros2 launch``, ``ros2 run``, ``ros2 topic``, ``ros2 param``,
``ros2 service``, ``ros2 action`` and ``ros2 interface`` (a sourced ROS 2 installation's, or
the Jazzy sources that ``make test`` installs from ../shared/ros2-tools; the module skips with
one line where there is neither).  The node is started the way a ROS user starts it,
``ros2 launch bicycle_sim bicycle_sim.launch.py`` with launch-argument overrides and a
namespace, and every check reads what the command line prints.  The graph verbs use the
ros2 daemon as users' do (stopped after the module: none outlives the tests); the first calls
are retried until discovery has caught up (a deadline, not a check).
"""

import math
import re
import signal
import subprocess
import time

from conftest import PACKAGE, ros2_command, wait_until, workspace_environment
import pytest
import yaml

pytestmark = pytest.mark.slow

NS = '/bike1'
NODE = f'{NS}/bicycle_sim'
#: The launch-argument overrides (none is the default) and what the node must hold.
OVERRIDES = {'initial_speed': 5.0, 'initial_roll_rate': 0.0, 'sensors': True,
             'real_time_factor': 1.0}


class Ros2:
    """``ros2 VERB ...`` in the workspace's environment."""

    def __init__(self, install):
        self.exe = ros2_command()
        self.env = workspace_environment(install)
        self.cwd = install

    def __call__(self, *args, timeout=60.0, check=True):
        res = subprocess.run([self.exe, *args], env=self.env, cwd=self.cwd, timeout=timeout,
                             capture_output=True, text=True)
        if check:
            assert res.returncode == 0, f'ros2 {" ".join(args)}: {res.stdout}{res.stderr}'
        return res

    def until(self, predicate, *args, timeout=30.0, what=None):
        """Run ``ros2 *args`` until ``predicate(result)`` is true; that result."""
        last = []

        def attempt():
            last[:] = [self(*args, check=False)]
            return predicate(last[0])
        try:
            wait_until(attempt, timeout, what or 'ros2 ' + ' '.join(args), interval=0.5)
        except AssertionError as exc:
            raise AssertionError(f'{exc}: {last[0].stdout}{last[0].stderr}') from None
        return last[0]

    def popen(self, *args, log):
        return subprocess.Popen([self.exe, *args], env=self.env, cwd=self.cwd, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)


def launch_argument(value):
    return ('true' if value else 'false') if isinstance(value, bool) else repr(value)


@pytest.fixture(scope='module')
def ros2(colcon_install):
    """The command line; the ros2 daemon its param verbs start (they have no --spin-time, so
    without the daemon's graph cache a fresh process may not see the node yet) is stopped
    after the module."""
    ros2 = Ros2(colcon_install)
    yield ros2
    ros2('daemon', 'stop', check=False)


@pytest.fixture(scope='module')
def launched(ros2, tmp_path_factory):
    """``ros2 launch bicycle_sim bicycle_sim.launch.py`` in namespace bike1, recording."""
    base = tmp_path_factory.mktemp('launched')
    record = base / 'run.mcap'
    log_path = base / 'launch.log'
    with open(log_path, 'wb') as log:
        proc = ros2.popen('launch', PACKAGE, 'bicycle_sim.launch.py', 'namespace:=bike1',
                          f'record:={record}',
                          *(f'{k}:={launch_argument(v)}' for k, v in OVERRIDES.items()),
                          log=log)
        launch = type('Launch', (), {})()
        launch.proc, launch.record, launch.log = proc, record, log_path
        try:
            wait_until(lambda: 'real_time_factor' in log_path.read_text()
                       or proc.poll() is not None, 60.0, 'the node to start')
            assert proc.poll() is None, log_path.read_text()
            yield launch
        finally:
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
                try:
                    proc.wait(15)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()


def value_line(res):
    """What ``ros2 param get`` prints, e.g. ('Double', '5.0')."""
    match = re.match(r'(\w+) value is: (.*)', res.stdout.strip())
    assert match, res.stdout + res.stderr
    return match.groups()


def test_launch_argument_overrides_are_the_node_parameters(ros2, launched):
    got = {name: value_line(ros2.until(lambda r: r.returncode == 0, 'param', 'get', NODE,
                                       name))
           for name in OVERRIDES}
    assert got == {'initial_speed': ('Double', '5.0'), 'initial_roll_rate': ('Double', '0.0'),
                   'sensors': ('Boolean', 'True'), 'real_time_factor': ('Double', '1.0')}
    # The namespace gives the frame prefix; what was not overridden is the parameter file's.
    assert value_line(ros2('param', 'get', NODE, 'frame_prefix')) == \
        ('String', 'bike1/')
    assert value_line(ros2('param', 'get', NODE, 'command_timeout')) == \
        ('Double', '0.5')


def listed(res):
    """{name: type} from ``ros2 topic/service/action list -t``."""
    out = {}
    for line in res.stdout.splitlines():
        match = re.match(r'(\S+) \[(\S+)\]$', line.strip())
        if match:
            out[match.group(1)] = match.group(2)
    return out


def expected_topics():
    """The table's topics resolved in the namespace, /clock remapped there by the launch file
    (each simulator its own clock)."""
    from bicycle_sim.interface import settings as st, topics
    values = dict(st.defaults(), **OVERRIDES)
    return {(f'{NS}/clock' if spec.name == '/clock' else topics.absolute(spec.name, NS)):
            spec.type for spec in topics.enabled(values)}


def test_topic_list_shows_every_topic_of_the_table_with_its_type(ros2, launched):
    expected = expected_topics()
    res = ros2.until(lambda r: expected.items() <= listed(r).items(), 'topic', 'list', '-t',
                     '--no-daemon', '--spin-time', '2')
    ours = {name: kind for name, kind in listed(res).items() if name.startswith(NS + '/')}
    assert ours.keys() <= expected.keys(), sorted(ours.keys() - expected.keys())


def test_topic_echo_once_gives_odometry_in_the_prefixed_frames(ros2, launched):
    res = ros2('topic', 'echo', '--once', f'{NS}/odom', 'nav_msgs/msg/Odometry')
    # The message from its first field on: a QoS event ("A message was lost!!!") may come first.
    msg = yaml.safe_load(res.stdout[res.stdout.index('header:'):].split('\n---')[0])
    assert msg['header']['frame_id'] == 'bike1/odom'
    assert msg['child_frame_id'] == 'bike1/base_link'
    # Upright and straight at 5 m/s (stable: between the weave 4.29 and capsize 6.02 m/s).
    assert msg['twist']['twist']['linear']['x'] == pytest.approx(5.0, abs=0.05)
    q = msg['pose']['pose']['orientation']
    assert math.isclose(q['w'], 1.0, abs_tol=1e-3)


def test_topic_hz_measures_the_publication_rate(ros2, launched):
    """``ros2 topic hz`` over its 200-message window: 100 Hz within 5 %."""
    log_path = launched.log.parent / 'hz.log'
    with open(log_path, 'wb') as log:
        proc = ros2.popen('topic', 'hz', '--window', '200', f'{NS}/joint_states', log=log)
        try:
            wait_until(lambda: len(re.findall(r'average rate: ([\d.]+)',
                                              log_path.read_text())) >= 4
                       or proc.poll() is not None, 30.0, 'four rate reports')
        finally:
            proc.send_signal(signal.SIGINT)
            proc.wait(10)
    rates = [float(r) for r in re.findall(r'average rate: ([\d.]+)', log_path.read_text())]
    assert len(rates) >= 4, log_path.read_text()
    assert rates[-1] == pytest.approx(100.0, rel=0.05), rates


def test_param_describe_gives_the_description_and_constraints(ros2, launched):
    from bicycle_sim.interface.settings import SPECS
    res = ros2('param', 'describe', NODE, 'publish_rate_hz', 'rate_hz')
    text = ' '.join(res.stdout.split())
    for name in ('publish_rate_hz', 'rate_hz'):
        assert ' '.join(SPECS[name].description.split()) in text, text
    assert 'Min value: 0.1' in text and 'Max value: 100000.0' in text, text
    assert 'Read only' in text, text


def test_param_set_takes_a_value_and_refuses_one_with_the_reason(ros2, launched):
    res = ros2('param', 'set', NODE, 'command_timeout', '0.25')
    assert 'Set parameter successful' in res.stdout
    assert value_line(ros2('param', 'get', NODE, 'command_timeout')) == \
        ('Double', '0.25')
    # 1000 Hz steps cannot be published at 300 Hz: refused, with the reason, value kept.
    res = ros2('param', 'set', NODE, 'publish_rate_hz', '300.0', check=False)
    said = res.stdout + res.stderr
    assert 'Setting parameter failed' in said and 'publish_rate_hz' in said, said
    assert 'integer' in said, said
    assert value_line(ros2('param', 'get', NODE, 'publish_rate_hz')) == \
        ('Double', '100.0')
    res = ros2('param', 'set', NODE, 'rate_hz', '500', check=False)
    assert 'read-only' in res.stdout + res.stderr


def response(res):
    """The ``key=value`` fields of the response ``ros2 service call`` prints."""
    body = res.stdout.split('response:', 1)[-1]
    return dict(re.findall(r"(\w+)=((?:'[^']*')|[^,()]+)", body))


def test_service_calls_pause_step_and_reset(ros2, launched):
    res = ros2('service', 'call', f'{NS}/pause', 'std_srvs/srv/SetBool', '{data: true}')
    assert response(res)['success'] == 'True', res.stdout
    res = ros2('service', 'call', f'{NS}/step_simulation',
               'simulation_interfaces/srv/StepSimulation', '{steps: 25}')
    assert 'result=1' in res.stdout.replace(' ', ''), res.stdout     # RESULT_OK
    res = ros2('service', 'call', f'{NS}/reset', 'std_srvs/srv/Trigger')
    assert response(res)['success'] == 'True', res.stdout
    res = ros2('service', 'call', f'{NS}/pause', 'std_srvs/srv/SetBool', '{data: false}')
    assert response(res)['success'] == 'True', res.stdout


def test_action_send_goal_simulate_steps_with_feedback(ros2, launched):
    ros2('service', 'call', f'{NS}/pause', 'std_srvs/srv/SetBool', '{data: true}')
    try:
        res = ros2('action', 'send_goal', '--feedback', f'{NS}/simulate_steps',
                   'simulation_interfaces/action/SimulateSteps', '{steps: 300}')
    finally:
        ros2('service', 'call', f'{NS}/pause', 'std_srvs/srv/SetBool', '{data: false}')
    assert 'Goal accepted' in res.stdout, res.stdout
    feedback = [(int(c), int(r)) for c, r in re.findall(
        r'completed_steps: (\d+)\s+remaining_steps: (\d+)', res.stdout)]
    assert feedback, res.stdout
    assert all(c + r == 300 for c, r in feedback), feedback
    assert 'Goal finished with status: SUCCEEDED' in res.stdout, res.stdout


def interface_fields(name):
    """The field names of a ROS interface type (from its Python class), by part."""
    import importlib
    pkg, kind, base = name.split('/')
    cls = getattr(importlib.import_module(f'{pkg}.{kind}'), base)
    parts = {'msg': ('',), 'srv': ('Request', 'Response'),
             'action': ('Goal', 'Result', 'Feedback')}[kind]
    return [list(getattr(cls, part, cls).get_fields_and_field_types()) for part in parts]


def test_interface_show_of_every_interface_the_node_serves(ros2, launched):
    topics = expected_topics()
    services = {name: kind for name, kind in listed(ros2.until(
        lambda r: f'{NS}/step_simulation' in r.stdout, 'service', 'list', '-t',
        '--no-daemon', '--spin-time', '2')).items() if name.startswith(NODE + '/')
        or name.startswith(NS + '/')}
    actions = listed(ros2('action', 'list', '-t'))
    assert f'{NS}/simulate_steps' in actions, actions
    served = {*topics.values(), *services.values(), actions[f'{NS}/simulate_steps']}
    assert {'simulation_interfaces/srv/StepSimulation', 'std_srvs/srv/SetBool',
            'rcl_interfaces/srv/SetParameters'} <= served
    for name in sorted(served):
        res = ros2('interface', 'show', name)
        parts = res.stdout.split('---')
        fields = interface_fields(name)
        assert len(parts) == len(fields), (name, res.stdout)
        for text, names in zip(parts, fields):
            shown = {m.group(1) for m in re.finditer(r'^\s*[\w/\[\]<=]+\s+(\w+)', text, re.M)
                     if not text[:m.start()].endswith('#')}
            assert set(names) <= shown, (name, names, text)


def test_sigint_to_ros2_launch_ends_the_node_cleanly_with_its_recording(launched):
    from bicycle_sim.recording import analysis, runs
    t0 = time.monotonic()
    launched.proc.send_signal(signal.SIGINT)
    code = launched.proc.wait(15)
    elapsed = time.monotonic() - t0
    text = launched.log.read_text()
    assert code == 0, text
    assert elapsed < 5.0, text
    assert re.search(r'\[bicycle_sim_node-1\]: process has finished cleanly', text), text
    assert 'Traceback' not in text
    summary = analysis.summarize(runs.load_run(launched.record))
    assert summary['complete'] and not summary['fell'], summary
    assert summary['resets'] == 1 and summary['pauses'] >= 2, summary


@pytest.mark.parametrize('executable, param', [('bicycle_sim_node', 'duration:=0.5'),
                                               ('balance_controller', 'duration:=1.0')])
def test_ros2_run_finds_and_runs_each_executable(ros2, executable, param):
    res = ros2('run', PACKAGE, executable, '--ros-args', '-p', param,
               '-p', 'real_time_factor:=0.0' if executable == 'bicycle_sim_node'
               else 'target_speed:=4.6', '-r', '__ns:=/ros2_run')
    said = res.stdout + res.stderr
    assert 'duration' in said and 'stopping' in said, said
    assert 'Traceback' not in said
