"""Shared test helpers: this run's ROS domain, the node as a process, and test nodes (probes).

One ROS domain id per test run (``ros_domain_id()``): derived from the pytest process id and
claimed with a lock file, so concurrent runs on one machine do not hear each other.  Every
process started by the tests (``ros_environment()``) and every in-process rclpy context
(``RosContext``) uses it, with discovery limited to localhost.  rclpy and the message packages
are imported only when a helper needs them: tests without ROS do not load them.

Waiting: ``wait_until`` polls a condition with a deadline; the deadline only bounds how long
the test waits (a fail-safe), it is not what the test checks.
"""

import functools
import itertools
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import pytest

try:
    import fcntl
except ImportError:  # not POSIX: no lock, the pid alone picks the domain
    fcntl = None

#: Domain ids whose DDS ports stay clear of Linux's ephemeral port range (Fast DDS and
#: Cyclone: 0..101 and 215..232); 0, the default every other ROS process uses, is left out.
DOMAIN_IDS = tuple(range(1, 102)) + tuple(range(215, 233))
_DOMAIN_LOCKS = []     # the open lock file of the claimed domain, held until the run ends
_EXIT_STATUS = []      # pytest's exit status, once the session has finished


@functools.cache
def ros_domain_id():
    """The ROS domain id of this test run (one per pytest process, shared by every test).

    Starts from the pid and takes the first id that no other live process has claimed (an
    exclusive lock on a file per id in the temporary directory, released when the process
    ends); if all are taken, the pid's.
    """
    start = os.getpid() % len(DOMAIN_IDS)
    order = [DOMAIN_IDS[(start + i) % len(DOMAIN_IDS)] for i in range(len(DOMAIN_IDS))]
    if fcntl is None:
        return order[0]
    for domain in order:
        path = Path(tempfile.gettempdir()) / f'bicycle_sim_test_ros_domain_{domain}.lock'
        try:
            lock = open(path, 'a')
        except OSError:
            continue
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        _DOMAIN_LOCKS.append(lock)
        return domain
    return order[0]


def pytest_sessionfinish(session, exitstatus):
    """Keep pytest's exit status for :func:`pytest_unconfigure`."""
    _EXIT_STATUS.append(int(exitstatus))


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """The claimed domain is released with the test process: close its lock file.  Then the
    process ends with pytest's exit status at once, without the interpreter's teardown: native
    threads of the libraries the tests load in this process (Fast DDS participants of rclpy
    contexts, Dask and Arrow pools) may call std::terminate while the interpreter is torn down
    (seen once in CI after a failed DDS test: "terminate called without an active exception",
    status 134, every result already reported).  Everything a test writes is on disk by now
    (the JUnit XML of colcon test is written at session finish)."""
    while _DOMAIN_LOCKS:
        _DOMAIN_LOCKS.pop().close()
    if _EXIT_STATUS and 'rclpy' in sys.modules:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS[-1])


def ros_environment(**extra):
    """The environment for a ROS process started by a test: this run's domain, localhost."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(ros_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               RCUTILS_LOGGING_BUFFERED_STREAM='0', PYTHONUNBUFFERED='1')
    env.update(extra)
    return env


def node_executable():
    """The installed console script (the venv's, else the one on PATH)."""
    path = (shutil.which('bicycle_sim_node', path=str(Path(sys.prefix) / 'bin'))
            or shutil.which('bicycle_sim_node'))
    if path is None:
        pytest.skip('bicycle_sim_node is not installed (pip install -e .)')
    return path


def wait_until(predicate, timeout=10.0, what='condition', interval=0.01):
    """Poll ``predicate`` until it returns a true value (returned); fail after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() >= deadline:
            raise AssertionError(f'timed out after {timeout} s waiting for {what}')
        time.sleep(interval)


def call_idempotent(client, request, timeout=10.0, attempts=2):
    """The response of a service whose second call does no harm (pause, reset), asked again
    when no answer comes within ``timeout / attempts`` s: Fast DDS drops a response when the
    client's response reader is not matched yet within 100 ms ("failed to send response
    (timeout)", ros2/ros2#1253).  The client's node must be spinning in another thread."""
    for _ in range(attempts):
        future = client.call_async(request)
        deadline = time.monotonic() + timeout / attempts
        while not future.done() and time.monotonic() < deadline:
            time.sleep(0.01)
        if future.done():
            return future.result()
    raise AssertionError(f'service {client.srv_name} did not answer {attempts} calls in '
                         f'{timeout:g} s')


def stamp(msg):
    """Header stamp [s] of a message (a MarkerArray: of its first marker; a Clock: clock)."""
    if hasattr(msg, 'markers'):
        msg = msg.markers[0]
    t = msg.clock if hasattr(msg, 'clock') else msg.header.stamp
    return t.sec + 1e-9 * t.nanosec


# ------------------------------------------------------------------------------------------
# the node as a process

class NodeProcess:
    """The node as a subprocess on this run's domain; its log (stderr and stdout) in a file.

    ``params`` are (name, value) pairs given as ``-p name:=value``; ``args`` go before
    ``--ros-args``, ``ros_args`` after it (e.g. ``('-r', '__ns:=/x')``).
    """

    def __init__(self, log_path, *params, args=(), ros_args=()):
        self.log_path = Path(log_path)
        self._log = open(self.log_path, 'wb')
        cmd = [node_executable(), *args, '--ros-args', *ros_args]
        for name, value in params:
            cmd += ['-p', f'{name}:={value}']
        self.proc = subprocess.Popen(cmd, stdout=self._log, stderr=subprocess.STDOUT,
                                     env=ros_environment())

    def log(self):
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors='replace')

    def stop(self, sig=signal.SIGINT, timeout=10.0):
        """Send ``sig``; return (exit code, seconds until exit)."""
        if self.proc.poll() is not None:
            self._log.close()
            return self.proc.returncode, 0.0
        t0 = time.monotonic()
        self.proc.send_signal(sig)
        try:
            code = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            code = self.proc.wait()
        self._log.close()
        return code, time.monotonic() - t0


# ------------------------------------------------------------------------------------------
# test nodes in this process

_names = itertools.count()


class RosContext:
    """An rclpy context of its own on this run's domain, one node spinning in a thread."""

    def __init__(self, name):
        rclpy = pytest.importorskip('rclpy')
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        self.context = Context()
        # The discovery range is read from the environment when the context is initialised.
        saved = os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE')
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        try:
            rclpy.init(context=self.context, domain_id=ros_domain_id(),
                       signal_handler_options=SignalHandlerOptions.NO)
        finally:
            if saved is None:
                os.environ.pop('ROS_AUTOMATIC_DISCOVERY_RANGE', None)
            else:
                os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = saved
        self.node = rclpy.create_node(f'{name}_{os.getpid()}_{next(_names)}',
                                      context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        from rclpy.executors import ExternalShutdownException
        try:
            while not self._stop.is_set():
                self.executor.spin_once(timeout_sec=0.05)
        except (ExternalShutdownException, KeyboardInterrupt):
            pass

    def close(self):
        import rclpy
        # The spinning thread leaves the executor on its own before anything is destroyed
        # (shutting the executor down under a waiting thread destroys the guard condition it
        # wakes on: rclpy raises InvalidHandle in that thread).
        self._stop.set()
        self.thread.join(timeout=5.0)
        self.executor.shutdown(timeout_sec=5.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def probe_topics():
    """The topics a Probe records, with their message types."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from visualization_msgs.msg import MarkerArray
    return {'joint_states': JointState, 'state': JointState, 'pose': PoseStamped,
            'odom': Odometry, 'markers': MarkerArray, '/clock': Clock,
            'diagnostics': DiagnosticArray}


class Probe(RosContext):
    """A test node for the bicycle_sim node: records every message with its arrival time.

    It subscribes to the node's topics (``probe_topics()``) and ``fallen``, publishes its
    commands, and calls its services and parameters, in ``namespace``.
    """

    def __init__(self, namespace=''):
        super().__init__('probe')
        from rclpy.parameter_client import AsyncParameterClient
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import Bool, Float64
        from std_srvs.srv import SetBool, Trigger

        self.ns = namespace
        self.lock = threading.Lock()
        topics = probe_topics()
        self.messages = {topic: [] for topic in topics}
        for topic, kind in topics.items():
            self.node.create_subscription(   # state: latched (a paused node's frozen state)
                kind, self._name(topic), lambda msg, topic=topic: self._record(topic, msg),
                QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL
                           if topic == 'state' else DurabilityPolicy.VOLATILE))
        self.fallen = []
        self.node.create_subscription(
            Bool, self._name('fallen'), lambda msg: self._record_fallen(msg),
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.commands = {name: self.node.create_publisher(Float64, self._name(name), 10)
                         for name in ('steer_torque', 'rear_wheel_torque', 'roll_torque')}
        self.reset_client = self.node.create_client(Trigger, self._name('reset'))
        self.pause_client = self.node.create_client(SetBool, self._name('pause'))
        self.params = AsyncParameterClient(self.node, self._name('bicycle_sim'))
        self._entity_client = None

    def _name(self, name):
        return name if name.startswith('/') or not self.ns else f'{self.ns}/{name}'

    def _record(self, topic, msg):
        with self.lock:
            self.messages[topic].append((time.monotonic(), msg))

    def _record_fallen(self, msg):
        with self.lock:
            self.fallen.append(msg.data)

    # -- helpers -----------------------------------------------------------------------

    def clear(self):
        with self.lock:
            for messages in self.messages.values():
                messages.clear()

    def since(self, topic, t0):
        with self.lock:
            return [(t, m) for t, m in self.messages[topic] if t >= t0]

    def latest(self, topic):
        with self.lock:
            return self.messages[topic][-1][1] if self.messages[topic] else None

    def wait_for(self, predicate, timeout=10.0, what='condition'):
        return wait_until(predicate, timeout, what)

    def wait_ready(self, timeout=60.0):
        """Wait until the node is up: messages arrive and its services answer."""
        self.wait_for(lambda: self.latest('state') is not None, timeout, 'the first state')
        assert self.reset_client.wait_for_service(timeout_sec=timeout)
        assert self.pause_client.wait_for_service(timeout_sec=timeout)
        assert self.params.wait_for_services(timeout_sec=timeout)
        for pub in self.commands.values():
            self.wait_for(lambda pub=pub: pub.get_subscription_count() > 0, timeout,
                          'the command subscriptions')

    def wait_for_messages(self, topic, count, t0=None, timeout=10.0):
        """Wait until ``count`` messages of ``topic`` arrived since ``t0`` (default: now)."""
        t0 = time.monotonic() if t0 is None else t0
        return self.wait_for(lambda: (lambda s: s if len(s) >= count else None)(
            self.since(topic, t0)), timeout, f'{count} {topic} messages')

    def wait_past(self, topic, t, timeout=30.0):
        """Wait until a message of ``topic`` arrives at (monotonic) time ``t`` or later."""
        self.wait_for(lambda: self.since(topic, t), timeout + max(0.0, t - time.monotonic()),
                      f'a {topic} message after the window')

    def result(self, future, timeout=10.0):
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        assert done.wait(timeout), 'no response'
        return future.result()

    def pause(self, on):
        import re
        from std_srvs.srv import SetBool
        res = call_idempotent(self.pause_client, SetBool.Request(data=on))
        assert res.success, res.message
        return float(re.search(r'clock ([0-9.]+) s', res.message).group(1))

    def reset(self):
        from std_srvs.srv import Trigger
        res = call_idempotent(self.reset_client, Trigger.Request())
        assert res.success, res.message
        return res

    def set_parameters(self, **values):
        from rclpy.parameter import Parameter
        params = [Parameter(name, value=value) for name, value in values.items()]
        return self.result(self.params.set_parameters(params)).results

    def set_ok(self, **values):
        for name, result in zip(values, self.set_parameters(**values)):
            assert result.successful, f'{name}: {result.reason}'

    def publish(self, name, value):
        from std_msgs.msg import Float64
        self.commands[name].publish(Float64(data=float(value)))

    def acceleration(self):
        """The node's entity acceleration now (linear and angular, 6 numbers): that of the
        state with the torque commands in effect (simulation_interfaces GetEntityState)."""
        from simulation_interfaces.srv import GetEntityState
        if self._entity_client is None:
            self._entity_client = self.node.create_client(GetEntityState,
                                                          self._name('get_entity_state'))
            assert self._entity_client.wait_for_service(timeout_sec=30.0)
        state = self.result(self._entity_client.call_async(
            GetEntityState.Request(entity='bicycle'))).state
        a = state.acceleration
        return (a.linear.x, a.linear.y, a.linear.z, a.angular.x, a.angular.y, a.angular.z)

    def publish_taken(self, name, value, timeout=10.0):
        """While nothing moves (paused), publish a command that changes the torque in effect
        and wait until the node has taken it: its entity acceleration changes (nothing else
        does then, and the command subscriptions are best effort: no message is
        acknowledged)."""
        before = self.acceleration()
        self.publish(name, value)
        wait_until(lambda: self.acceleration() != before, timeout,
                   f'the {name} command {value!r} to be taken')

    def fresh_state(self, after_clock=None, timeout=5.0):
        """Wait for a state message published after now (and stamped >= after_clock)."""
        t0 = time.monotonic()

        def ready():
            for _, msg in self.since('state', t0):
                if after_clock is None or stamp(msg) >= after_clock - 1e-9:
                    return msg
            return None
        return self.wait_for(ready, timeout, 'a fresh state')

    def restart(self, **params):
        """Pause, set parameters, reset; return the frozen clock [s] (the new episode start)."""
        clock = self.pause(True)
        if params:
            self.set_ok(**params)
        self.reset()
        return clock


# ------------------------------------------------------------------------------------------
# fixtures

@pytest.fixture(scope='session')
def domain_id():
    """This run's ROS domain id."""
    return ros_domain_id()


@pytest.fixture
def node_process(tmp_path):
    """Start node processes: ``node_process(*params, log=..., args=..., ros_args=...)``.

    Each is stopped (SIGINT, then SIGKILL) after the test if it is still running.
    """
    started = []

    def start(*params, log=None, **kwargs):
        log = tmp_path / f'node{len(started)}.log' if log is None else log
        started.append(NodeProcess(log, *params, **kwargs))
        return started[-1]
    yield start
    for node in started:
        node.stop()


@pytest.fixture
def probe():
    """Create probes: ``probe(namespace='')``; each is closed after the test."""
    made = []

    def create(namespace=''):
        made.append(Probe(namespace))
        return made[-1]
    yield create
    for p in made:
        p.close()


@pytest.fixture(scope='module')
def ros_node():
    """A test node of its own rclpy context on this run's domain, spinning in a thread."""
    ros = RosContext('observer')
    yield ros.node
    ros.close()


# ------------------------------------------------------------------------------------------
# the package built with colcon, and the ros2 command line

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'bicycle_sim'
_NOT_SOURCE = {'.git', '.venv', '.cache', 'build', 'install', 'log', '.pytest_cache',
               '__pycache__', 'runs'}


def repo_files():
    """Relative paths of the repository's source files (tracked and untracked-but-not-ignored,
    as git lists them; without git, every file but build products)."""
    try:
        out = subprocess.run(['git', 'ls-files', '--cached', '--others', '--exclude-standard'],
                             cwd=REPO, capture_output=True, text=True, check=True).stdout
        files = [Path(line) for line in out.splitlines() if line]
    except (OSError, subprocess.CalledProcessError):
        files = [p.relative_to(REPO) for p in REPO.rglob('*') if p.is_file()]
    return [f for f in files
            if not _NOT_SOURCE.intersection(f.parts) and not f.parts[0].endswith('.egg-info')
            and (REPO / f).is_file()]


def venv_tool(name):
    """The venv's console script ``name``, else the one on PATH, else None."""
    return shutil.which(name, path=str(Path(sys.prefix) / 'bin')) or shutil.which(name)


@pytest.fixture(scope='session')
def colcon_install(tmp_path_factory):
    """The repository copied into a workspace's ``src`` and built with ``colcon build``; the
    workspace's ``install`` directory (``install/bicycle_sim`` is the package's prefix)."""
    from bicycle_sim import Simulator
    Simulator()   # build the generated-code cache (shared with the built package) first
    colcon = venv_tool('colcon')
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


def workspace_environment(install, **extra):
    """``ros_environment`` with the colcon install overlaid the way its ``setup.sh`` does it:
    the package's prefix first on AMENT_PREFIX_PATH (then the venv, itself an ament prefix of
    the ROS wheels, then whatever was sourced), its site-packages first on PYTHONPATH, the
    venv's scripts on PATH."""
    prefix = install / PACKAGE
    site = prefix / 'lib' / f'python{sys.version_info.major}.{sys.version_info.minor}' / \
        'site-packages'

    def joined(first, name):
        rest = [p for p in os.environ.get(name, '').split(os.pathsep) if p and p not in first]
        return os.pathsep.join([*first, *rest])

    return ros_environment(
        AMENT_PREFIX_PATH=joined([str(prefix), sys.prefix], 'AMENT_PREFIX_PATH'),
        PYTHONPATH=joined([str(site)], 'PYTHONPATH'),
        PATH=joined([str(Path(sys.prefix) / 'bin')], 'PATH'), **extra)


def ros2_command():
    """The ``ros2`` command line: a sourced ROS 2 installation's, or the copy of the Jazzy
    sources that ``make test`` installs into the venv from ../shared/ros2-tools; skips the test
    with one line where neither exists."""
    path = shutil.which('ros2') or venv_tool('ros2')
    if path is None:
        pytest.skip('no ros2 command line: source a ROS 2 Jazzy installation, or run make test '
                    'where ../shared/ros2-tools exists')
    return path
