"""Optional features without their optional group: one line naming what to install.

The optional groups (requirements/foxglove.txt, sweep.txt, gym.txt; setup.py's extras) are not
in the runtime that ``make run`` installs.  Using a feature whose group is missing gives one
line naming the package and the group (``pip install -r requirements/<group>.txt``), with exit
status 2 from the command line (1 from the node, whose start-up errors all exit 1), or a
:class:`~bicycle_sim.errors.MissingDependencyError` (an ImportError) from an import; never a
traceback.  The absence is simulated in a subprocess: a meta path finder, first on
``sys.meta_path``, refuses the blocked top-level modules as a missing module would
(ModuleNotFoundError with its ``name``), so libraries that import them optionally (pandas and
pyarrow) behave as without them.
"""

import json
import socket
import subprocess
import sys
import textwrap

from conftest import REPO, ros_environment
import pytest

#: Runs ``python -m MODULE ARGS...`` or ``python -c CODE``, with the modules in argv[1] (comma
#: separated) refused.
BLOCKING_RUNNER = textwrap.dedent("""
    import runpy
    import sys

    BLOCKED = set(sys.argv[1].split(','))


    class Refuse:
        def find_spec(self, name, path=None, target=None):
            if name.partition('.')[0] in BLOCKED:
                raise ModuleNotFoundError(f'No module named {name!r}', name=name)
            return None


    for loaded in [m for m in sys.modules if m.partition('.')[0] in BLOCKED]:
        del sys.modules[loaded]
    sys.meta_path.insert(0, Refuse())
    if sys.argv[2] == '-c':
        code, sys.argv = sys.argv[3], ['-c'] + sys.argv[4:]
        exec(compile(code, '<string>', 'exec'), {'__name__': '__main__'})
    else:
        module, sys.argv = sys.argv[2], [sys.argv[2]] + sys.argv[3:]
        runpy.run_module(module, run_name='__main__', alter_sys=True)
""")

#: What each optional group's packages are (the import names refused to simulate its absence).
GROUP_MODULES = {'foxglove': ['foxglove'], 'sweep': ['dask', 'distributed', 'pyarrow'],
                 'gym': ['gymnasium']}
ALL_OPTIONAL = sorted(m for modules in GROUP_MODULES.values() for m in modules)


def run_blocked(blocked, module, *args, timeout=120, env=None):
    return subprocess.run([sys.executable, '-c', BLOCKING_RUNNER, ','.join(blocked), module,
                           *map(str, args)], capture_output=True, text=True, cwd=REPO,
                          timeout=timeout, env=env)


def assert_one_line(res, status, package, group):
    """Exit ``status``; stderr holds no traceback and exactly one line naming the package and
    how to install its group."""
    assert res.returncode == status, res.stdout + res.stderr
    assert 'Traceback' not in res.stderr, res.stderr
    lines = [line for line in res.stderr.splitlines() if 'is not installed' in line]
    assert len(lines) == 1, res.stderr
    assert f'{package} is not installed' in lines[0]
    assert f'optional group {group} (pip install -r requirements/{group}.txt' in lines[0]
    assert f'pip install -e ".[{group}]"' in lines[0]
    return lines[0]


def small_spec(tmp_path):
    spec = tmp_path / 'tiny.yaml'
    spec.write_text('bicycle: benchmark\nduration: 0.05\ngrid:\n  speed: [5.0]\n')
    return spec


@pytest.mark.parametrize('blocked, package', [
    (['distributed'], 'distributed'), (['dask', 'distributed'], 'distributed'),
    (['pyarrow'], 'pyarrow'), (GROUP_MODULES['sweep'], 'pyarrow')])
def test_sweep_without_the_sweep_group(tmp_path, blocked, package):
    res = run_blocked(blocked, 'bicycle_sim.cli', 'sweep', small_spec(tmp_path), '--output',
                      tmp_path / 'out.parquet')
    line = assert_one_line(res, 2, package, 'sweep')
    assert line.startswith('bicycle_sim sweep: error: ')
    assert not (tmp_path / 'out.parquet').exists()


def test_sweep_in_process_needs_no_dask(tmp_path):
    # --workers 0 runs in this process: Parquet (pyarrow) yes, Dask no.
    res = run_blocked(['dask', 'distributed'], 'bicycle_sim.cli', 'sweep', small_spec(tmp_path),
                      '--workers', 0, '--output', tmp_path / 'out.parquet', timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    assert (tmp_path / 'out.parquet').is_file()


@pytest.mark.parametrize('module', ['bicycle_sim.envs', 'bicycle_sim.envs.balance',
                                    'bicycle_sim.envs.vector'])
def test_envs_without_gymnasium_raise_missing_dependency(module):
    code = textwrap.dedent(f"""
        import importlib
        from bicycle_sim.errors import MissingDependencyError
        try:
            importlib.import_module({module!r})
        except MissingDependencyError as exc:
            assert isinstance(exc, ImportError) and exc.name == 'gymnasium', exc.name
            assert exc.__cause__ is None and exc.__suppress_context__
            raise SystemExit(f'bicycle_sim.envs: error: {{exc}}')
    """)
    assert_one_line(run_blocked(['gymnasium'], '-c', code), 1, 'gymnasium', 'gym')


def free_port():
    with socket.socket() as sock:
        sock.bind(('127.0.0.1', 0))
        return sock.getsockname()[1]


def test_demo_foxglove_port_without_foxglove_sdk(tmp_path):
    res = run_blocked(['foxglove'], 'bicycle_sim.cli', 'demo', '--duration', 1,
                      '--record-dir', tmp_path, '--foxglove-port', free_port())
    line = assert_one_line(res, 2, 'foxglove-sdk', 'foxglove')
    assert line.startswith('bicycle_sim demo: error: --foxglove-port: ')
    assert list(tmp_path.iterdir()) == []   # nothing was started or recorded


def test_demo_without_foxglove_port_does_not_need_it():
    res = run_blocked(['foxglove'], 'bicycle_sim.cli', 'demo', '--help')
    assert res.returncode == 0 and '--foxglove-port' in res.stdout, res.stderr


def test_node_foxglove_port_without_foxglove_sdk():
    res = run_blocked(['foxglove'], 'bicycle_sim.ros.node', '--ros-args', '-p',
                      f'foxglove_port:={free_port()}', '-p', 'duration:=0.5',
                      env=ros_environment())
    line = assert_one_line(res, 1, 'foxglove-sdk', 'foxglove')
    assert 'FATAL' in line and 'foxglove_port' in line


def test_view_without_pydy(tmp_path):
    res = run_blocked(['pydy'], 'bicycle_sim.cli', 'view', tmp_path / 'run.mcap')
    assert res.returncode == 2 and 'Traceback' not in res.stderr, res.stderr
    assert res.stderr.strip().splitlines() == [
        'bicycle_sim view: error: bicycle_sim view needs the pydy package (it ships three.js), '
        'of the runtime requirements: pip install -r requirements/runtime.txt']


def test_the_command_and_every_verb_parser_need_no_optional_group():
    res = run_blocked(ALL_OPTIONAL, 'bicycle_sim.cli', '--help')
    assert res.returncode == 0, res.stderr
    for verb in ('sweep', 'view', 'demo', 'play', 'simulate'):
        assert verb in res.stdout


def test_missing_dependency_message_and_type():
    from bicycle_sim.errors import BicycleSimError, missing_dependency, MissingDependencyError
    exc = missing_dependency('the live Foxglove view (foxglove_port)', 'foxglove',
                             ModuleNotFoundError("No module named 'foxglove'", name='foxglove'))
    assert isinstance(exc, MissingDependencyError)
    assert isinstance(exc, ImportError) and isinstance(exc, BicycleSimError)
    assert exc.name == 'foxglove'
    assert str(exc) == ('foxglove-sdk is not installed: the live Foxglove view (foxglove_port) '
                        'needs the optional group foxglove (pip install -r '
                        'requirements/foxglove.txt, or pip install -e ".[foxglove]", in the '
                        'repository)')
    assert '\n' not in str(exc)
    sub = missing_dependency('x', 'sweep', ModuleNotFoundError('', name='pyarrow.parquet'))
    assert str(sub).startswith('pyarrow is not installed: x needs the optional group sweep')


@pytest.mark.parametrize('group', sorted(GROUP_MODULES) + ['bench', 'dev'])
def test_each_group_file_exists_and_setup_reads_it(group):
    # setup.py's extras are read from the files (no pins written twice).
    text = (REPO / 'requirements' / f'{group}.txt').read_text()
    assert '-r runtime.txt' in text
    code = ('import json, runpy, setuptools; got = {}; setuptools.setup = got.update; '
            "runpy.run_path('setup.py'); print(json.dumps([got['install_requires'], "
            "got['extras_require']]))")
    res = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         cwd=REPO, timeout=60)
    assert res.returncode == 0, res.stderr
    runtime, extras = json.loads(res.stdout.strip().splitlines()[-1])
    pins = [line.split('#')[0].strip() for line in text.splitlines()]
    own = [p for p in pins if p and not p.startswith('-')]
    assert own and set(own) <= set(extras[group]) | set(runtime)
    assert not set(extras[group]) & set(runtime)
    assert all('==' in r for r in runtime + extras[group])
    for module in GROUP_MODULES.get(group, []):
        assert any(r.split('==')[0].lower().startswith(module) for r in extras[group])
