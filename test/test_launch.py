"""``ros2 launch`` of the shipped launch files on a colcon-built workspace.

``launch/bicycle_sim.launch.py`` (the node) and ``launch/demo.launch.py`` (node, balance
controller, and the resume-once-controlled handshake) run under the real ``ros2 launch`` (a
sourced ROS 2 installation's, or the Jazzy sources ``make test`` installs from
../shared/ros2-tools; skipped with one line where there is neither).  The overrides reaching
the node's parameters are checked in test_ros2_cli.py, against a launched node.
"""

import ast
from pathlib import Path
import re
import signal
import subprocess
import time

from conftest import PACKAGE, REPO, ros2_command, RosContext, wait_until, workspace_environment
import pytest

pytestmark = pytest.mark.slow


def declared_arguments(path):
    """The names of the DeclareLaunchArgument calls of a launch file (read, not run)."""
    names = []
    for node in ast.walk(ast.parse(Path(path).read_text())):
        if isinstance(node, ast.Call) and getattr(node.func, 'id', '') == \
                'DeclareLaunchArgument':
            first = node.args[0]
            if isinstance(first, ast.Constant):
                names.append(first.value)
            elif isinstance(first, ast.Name):   # the loop over the SETTINGS tuple
                names.extend(ast.literal_eval(next(
                    n.value for n in ast.walk(ast.parse(Path(path).read_text()))
                    if isinstance(n, ast.Assign) and n.targets[0].id == 'SETTINGS')))
    return names


def launch(install, *args, log, **env):
    return subprocess.Popen([ros2_command(), 'launch', PACKAGE, *args],
                            env=workspace_environment(install, **env), cwd=install, stdout=log,
                            stderr=subprocess.STDOUT, start_new_session=True)


def show_args(install, name):
    """{argument: (description, default)} as ``ros2 launch ... --show-args`` prints them."""
    res = subprocess.run([ros2_command(), 'launch', PACKAGE, name, '--show-args'],
                         env=workspace_environment(install), cwd=install, capture_output=True,
                         text=True, timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    found = re.findall(r"^    '(\w+)':\n((?:        .*\n)+?)        \(default: '(.*)'\)$",
                       res.stdout, re.M)
    return {name: (' '.join(text.split()), default) for name, text, default in found}


def test_show_args_lists_every_argument_with_its_description(colcon_install):
    from bicycle_sim.interface.settings import SPECS
    shown = show_args(colcon_install, 'bicycle_sim.launch.py')
    assert list(shown) == declared_arguments(REPO / 'launch' / 'bicycle_sim.launch.py')
    wanted = {'bicycle', 'initial_speed', 'initial_roll_rate', 'real_time_factor', 'record',
              'foxglove_port', 'namespace', 'frame_prefix', 'publish_clock', 'start_paused',
              'sensors', 'duration', 'params_file'}
    assert wanted <= shown.keys()
    for name in wanted & SPECS.keys() - {'frame_prefix'}:
        description, default = shown[name]
        assert description == ' '.join(SPECS[name].description.split()), name
        value = SPECS[name].default
        assert default == (str(value).lower() if isinstance(value, bool) else str(value))
    assert shown['params_file'][1] == str(colcon_install / PACKAGE / 'share' / PACKAGE /
                                          'config' / 'bicycle_sim.yaml')
    demo = show_args(colcon_install, 'demo.launch.py')
    assert list(demo) == declared_arguments(REPO / 'launch' / 'demo.launch.py')
    assert {'speed', 'duration', 'record', 'rviz', 'foxglove_port', 'namespace'} <= demo.keys()
    assert all(description for description, _ in demo.values())


def test_a_bad_launch_argument_is_one_line_naming_it(colcon_install, tmp_path):
    log_path = tmp_path / 'launch.log'
    with open(log_path, 'wb') as log:
        proc = launch(colcon_install, 'bicycle_sim.launch.py', 'initial_speed:=fast', log=log)
        code = proc.wait(60)
    text = log_path.read_text()
    assert code != 0, text
    assert "launch argument initial_speed:='fast': expected a number" in text, text
    assert 'Traceback' not in text and 'process started' not in text, text


def test_a_run_with_a_duration_that_falls_ends_the_launch(colcon_install, tmp_path):
    """3 m/s is weave-unstable: the bicycle falls within seconds; the launch then ends by
    itself (exit 0) with the recording closed, long before the duration."""
    from bicycle_sim.recording import analysis, runs
    log_path = tmp_path / 'launch.log'
    with open(log_path, 'wb') as log:
        proc = launch(colcon_install, 'bicycle_sim.launch.py', 'initial_speed:=3.0',
                      'duration:=60.0', 'real_time_factor:=0.0', f'record:={tmp_path}',
                      log=log)
        try:
            code = proc.wait(60)
        finally:
            if proc.poll() is None:
                proc.kill()
    text = log_path.read_text()
    assert code == 0, text
    assert 'process has finished cleanly' in text, text
    summary = analysis.summarize(runs.load_run(next(tmp_path.glob('*.mcap'))))
    assert summary['complete'] and summary['fell'], summary
    assert summary['duration_s'] < 10.0, summary


def test_demo_rides_at_2_m_s_and_sigint_ends_every_process_cleanly(colcon_install, tmp_path):
    """The demo at 2 m/s (where the bicycle alone falls within a second): resumed once the
    controller answers, upright, at the speed; SIGINT to ros2 launch ends the simulator and the
    controller with status 0 within a few seconds and leaves a complete recording."""
    from rosgraph_msgs.msg import Clock

    from bicycle_sim.recording import analysis, runs
    log_path = tmp_path / 'launch.log'
    probe = RosContext('demo_probe')
    clock = []
    probe.node.create_subscription(Clock, '/clock', lambda m: clock.append(
        m.clock.sec + 1e-9 * m.clock.nanosec), 10)
    with open(log_path, 'wb') as log:
        proc = launch(colcon_install, 'demo.launch.py', 'speed:=2.0', f'record:={tmp_path}',
                      log=log)
        try:
            wait_until(lambda: (clock and clock[-1] >= 8.0) or proc.poll() is not None, 90.0,
                       '8 s of simulated time')
            assert proc.poll() is None, log_path.read_text()
            t0 = time.monotonic()
            proc.send_signal(signal.SIGINT)
            code = proc.wait(30)
            elapsed = time.monotonic() - t0
        finally:
            probe.close()
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    text = log_path.read_text()
    assert code == 0, text
    assert elapsed < 5.0, text
    assert 'resumed the simulator: the controller answered the state' in text, text
    for process in ('resume_when_controlled-3', 'bicycle_sim_node-1', 'balance_controller-2'):
        assert re.search(rf'\[{process}\]: process has finished cleanly', text), text
    assert 'Traceback' not in text and 'exit code' not in text, text
    run = runs.load_run(next(tmp_path.glob('*.mcap')))
    summary = analysis.summarize(run)
    assert summary['complete'] and not summary['fell'], summary
    assert summary['duration_s'] >= 8.0, summary
    speed = runs.speed(run)[run.time >= run.time[-1] - 2.0]
    assert abs(speed - 2.0).max() < 0.05, (speed.min(), speed.max())
