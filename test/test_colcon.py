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
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'bicycle_sim'
EXCLUDE = {'.git', '.venv', '.cache', 'build', 'install', 'log', '.pytest_cache', '__pycache__',
           'runs'}
DOMAIN_ID = 1 + (os.getpid() + 101) % 200


def repo_files():
    """Relative paths of the repository's source files."""
    try:
        out = subprocess.run(['git', 'ls-files', '--cached', '--others', '--exclude-standard'],
                             cwd=REPO, capture_output=True, text=True, check=True).stdout
        files = [Path(line) for line in out.splitlines() if line]
    except (OSError, subprocess.CalledProcessError):
        files = [p.relative_to(REPO) for p in REPO.rglob('*') if p.is_file()]
    return [f for f in files
            if not EXCLUDE.intersection(f.parts) and not f.parts[0].endswith('.egg-info')
            and (REPO / f).is_file()]


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    from bicycle_sim import Simulator
    Simulator()   # build the generated-code cache (shared with the built package) first
    colcon = shutil.which('colcon', path=str(Path(sys.prefix) / 'bin')) or shutil.which('colcon')
    if colcon is None:
        pytest.skip('colcon is not installed')
    base = tmp_path_factory.mktemp('colcon')
    src = base / 'src' / PACKAGE
    for rel in repo_files():
        (src / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / rel, src / rel)
    env = {k: v for k, v in os.environ.items()
           if k not in ('AMENT_PREFIX_PATH', 'COLCON_PREFIX_PATH', 'CMAKE_PREFIX_PATH')}
    res = subprocess.run([colcon, 'build', '--base-paths', str(base / 'src'),
                          '--build-base', str(base / 'build'),
                          '--install-base', str(base / 'install')],
                         cwd=base, env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    assert f'Finished <<< {PACKAGE}' in res.stdout
    return base / 'install'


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
    assert (site / PACKAGE / 'node.py').is_file()
    # The script runs the venv's interpreter; colcon's hooks add exactly what the test sets.
    shebang = exe.read_text().splitlines()[0]
    assert shebang.startswith('#!')
    assert Path(shebang[2:].strip()).resolve() == Path(sys.executable).resolve()
    hooks = (share / 'hook' / 'pythonpath.dsv').read_text()
    assert 'PYTHONPATH' in hooks and 'site-packages' in hooks
    assert 'AMENT_PREFIX_PATH' in (share / 'hook' / 'ament_prefix_path.dsv').read_text()


def test_ros2_run_resolution_starts_publishes_and_stops_on_sigint(install, monkeypatch):
    from ament_index_python.packages import get_package_prefix, get_package_share_directory
    prefix = install / PACKAGE
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    found = Path(get_package_prefix(PACKAGE))
    assert found == prefix
    assert Path(get_package_share_directory(PACKAGE)) == prefix / 'share' / PACKAGE
    exe = found / 'lib' / PACKAGE / 'bicycle_sim_node'    # what ros2 run executes
    site = prefix / 'lib' / f'python{sys.version_info.major}.{sys.version_info.minor}' / \
        'site-packages'
    env = dict(os.environ)
    env.update(AMENT_PREFIX_PATH=str(prefix),
               PYTHONPATH=os.pathsep.join([str(site)] + [p for p in
                                           env.get('PYTHONPATH', '').split(os.pathsep) if p]),
               ROS_DOMAIN_ID=str(DOMAIN_ID), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONUNBUFFERED='1')
    # The built package, not the source tree, is what that environment imports.
    where = subprocess.run([sys.executable, '-c',
                            'import bicycle_sim.ros.node as n; print(n.__file__)'],
                           env=env, capture_output=True, text=True, cwd=install, timeout=60)
    assert Path(where.stdout.strip()).is_relative_to(site), where.stdout + where.stderr

    import rclpy
    from rclpy.context import Context
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions
    from sensor_msgs.msg import JointState

    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN_ID,
               signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('colcon_probe', context=context)
    received = []
    node.create_subscription(JointState, 'joint_states', received.append, 10)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)

    def spin():
        try:
            executor.spin()
        except (ExternalShutdownException, KeyboardInterrupt):
            pass
    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    log = install / 'node.log'
    with open(log, 'wb') as out:
        proc = subprocess.Popen([str(exe), '--ros-args', '-p', 'duration:=60.0'], env=env,
                                stdout=out, stderr=subprocess.STDOUT, cwd=install)
        try:
            deadline = time.monotonic() + 60
            while not received and time.monotonic() < deadline and proc.poll() is None:
                time.sleep(0.05)
            assert received, log.read_text()
            assert list(received[-1].name) == ['rear_wheel_joint', 'steer_joint',
                                               'front_wheel_joint']
            t0 = time.monotonic()
            proc.send_signal(signal.SIGINT)
            code = proc.wait(10)
            elapsed = time.monotonic() - t0
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            executor.shutdown(timeout_sec=1.0)
            node.destroy_node()
            rclpy.try_shutdown(context=context)
            thread.join(timeout=2.0)
    text = log.read_text()
    assert code == 0, text
    assert elapsed < 1.0
    assert 'Traceback' not in text
    # The bicycle file came from the install's share directory (found via AMENT_PREFIX_PATH).
    assert str(prefix / 'share' / PACKAGE / 'config' / 'bicycles' / 'benchmark.yaml') in text
