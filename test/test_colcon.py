"""``colcon build`` of the package, and running the built node the way ``ros2 run`` finds it.

The repository's files (tracked and untracked-but-not-ignored, as git lists them; a plain
copy without build products when git is unavailable) are copied into ``tmp_path/src``, built
with the venv's colcon (colcon-core + colcon-ros from PyPI) into ``tmp_path/install``, and the
executable is resolved with ament_index_python from ``AMENT_PREFIX_PATH`` = that install, as
``ros2 run bicycle_sim bicycle_sim_node`` does.  colcon's ``setup.sh`` would prepend the
install's site-packages to PYTHONPATH and the prefix to AMENT_PREFIX_PATH; the test sets both
directly (its hooks are checked to say exactly that).
"""

import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time
from types import SimpleNamespace

from conftest import ros_environment, RosContext, venv_tool, wait_until
import pytest

PACKAGE = 'bicycle_sim'


@pytest.fixture(scope='module')
def install(colcon_install):
    return colcon_install


def test_install_tree_has_the_ros2_run_layout(install):
    prefix = install / PACKAGE       # colcon's default isolated layout
    exe = prefix / 'lib' / PACKAGE / 'bicycle_sim_node'
    assert exe.is_file() and os.access(exe, os.X_OK)
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()
    share = prefix / 'share' / PACKAGE
    assert (share / 'package.xml').is_file()
    assert (share / 'config' / 'bicycle_sim.yaml').is_file()
    for name in ('benchmark.yaml', 'benchmark_moore.yaml'):
        assert (share / 'config' / 'bicycles' / name).is_file()
    site = prefix / 'lib' / f'python{sys.version_info.major}.{sys.version_info.minor}' / \
        'site-packages'
    assert (site / PACKAGE / 'ros' / 'node.py').is_file()
    # The script runs the venv's interpreter; colcon's hooks add exactly what the test sets.
    shebang = exe.read_text().splitlines()[0]
    assert shebang.startswith('#!')
    assert Path(shebang[2:].strip()).resolve() == Path(sys.executable).resolve()
    hooks = (share / 'hook' / 'pythonpath.dsv').read_text()
    assert 'PYTHONPATH' in hooks and 'site-packages' in hooks
    assert 'AMENT_PREFIX_PATH' in (share / 'hook' / 'ament_prefix_path.dsv').read_text()


@pytest.fixture(scope='module')
def ros2_run(install):
    """Resolve the executable as ros2 run does, run it until it publishes, stop it (SIGINT)."""
    from ament_index_python.packages import get_package_prefix, get_package_share_directory
    prefix = install / PACKAGE
    with pytest.MonkeyPatch.context() as monkeypatch:
        monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
        found = Path(get_package_prefix(PACKAGE))
        share = Path(get_package_share_directory(PACKAGE))
    exe = found / 'lib' / PACKAGE / 'bicycle_sim_node'    # what ros2 run executes
    site = prefix / 'lib' / f'python{sys.version_info.major}.{sys.version_info.minor}' / \
        'site-packages'
    path = [str(site)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]
    env = ros_environment(AMENT_PREFIX_PATH=str(prefix), PYTHONPATH=os.pathsep.join(path))
    # The built package, not the source tree, is what that environment imports.
    where = subprocess.run([sys.executable, '-c',
                            'import bicycle_sim.ros.node as n; print(n.__file__)'],
                           env=env, capture_output=True, text=True, cwd=install, timeout=60)

    from sensor_msgs.msg import JointState
    ros = RosContext('colcon_probe')
    received = []
    ros.node.create_subscription(JointState, 'joint_states', received.append, 10)
    log = install / 'node.log'
    code = elapsed = None
    with open(log, 'wb') as out:
        proc = subprocess.Popen([str(exe), '--ros-args', '-p', 'duration:=60.0'], env=env,
                                stdout=out, stderr=subprocess.STDOUT, cwd=install)
        try:
            wait_until(lambda: received or proc.poll() is not None, 60.0, 'joint_states')
            if received:
                t0 = time.monotonic()
                proc.send_signal(signal.SIGINT)
                code = proc.wait(10)
                elapsed = time.monotonic() - t0
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            ros.close()
    return SimpleNamespace(prefix=prefix, found=found, share=share, site=site, where=where,
                           received=list(received), code=code, elapsed=elapsed,
                           log=log.read_text())


def test_ros2_run_resolution_starts_publishes_and_stops_on_sigint(ros2_run):
    run = ros2_run
    prefix = run.prefix
    assert run.found == prefix
    assert run.share == prefix / 'share' / PACKAGE
    assert Path(run.where.stdout.strip()).is_relative_to(run.site), \
        run.where.stdout + run.where.stderr
    assert run.received, run.log
    assert list(run.received[-1].name) == ['rear_wheel_joint', 'steer_joint',
                                           'front_wheel_joint']
    text = run.log
    assert run.code == 0, text
    assert 'Traceback' not in text
    # The bicycle file came from the install's share directory (found via AMENT_PREFIX_PATH).
    assert str(prefix / 'share' / PACKAGE / 'config' / 'bicycles' / 'benchmark.yaml') in text


@pytest.mark.timing
def test_ros2_run_node_stops_within_a_second_of_sigint(ros2_run):
    assert ros2_run.received, ros2_run.log
    assert ros2_run.elapsed < 1.0, ros2_run.log


#: A fast, ROS-free selection of the suite for ``colcon test`` (the package's own tests, run
#: the way colcon runs any ament_python package's: pytest in the source directory).
COLCON_TEST_SELECTION = ('test/test_package_xml.py', 'test/test_layouts.py')


def test_colcon_test_and_test_result_report_no_failures(install):
    """``colcon test --packages-select bicycle_sim`` then ``colcon test-result``, as in any
    workspace: the selection runs, passes, and its JUnit result is found and counted."""
    base = install.parent
    colcon = venv_tool('colcon')
    paths = ['--base-paths', str(base / 'src'), '--build-base', str(base / 'build'),
             '--install-base', str(install)]
    res = subprocess.run([colcon, 'test', *paths, '--packages-select', PACKAGE,
                          '--event-handlers', 'console_direct+', '--pytest-args',
                          *COLCON_TEST_SELECTION], cwd=base, env=ros_environment(),
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    passed = re.search(r'(\d+) passed', res.stdout)
    assert passed and int(passed.group(1)) >= 10, res.stdout
    res = subprocess.run([colcon, 'test-result', '--test-result-base', str(base / 'build'),
                          '--verbose'], cwd=base, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    summary = re.search(r'Summary: (\d+) tests, (\d+) errors, (\d+) failures, (\d+) skipped',
                        res.stdout)
    assert summary, res.stdout
    tests, errors, failures, _ = map(int, summary.groups())
    assert tests == int(passed.group(1)) + int(_) and errors == failures == 0, res.stdout
