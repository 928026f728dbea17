"""Edges of the ``bicycle_sim`` command: outputs are never overwritten silently (``--force``),
and bad inputs give one ``error:`` line and exit status 2, never a traceback."""

import os
from pathlib import Path
import subprocess
import sys

from conftest import ros_environment
import pytest

from bicycle_sim import cli

BENCHMARK = Path(__file__).resolve().parents[1] / 'config' / 'bicycles' / 'benchmark.yaml'


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    """A short recorded run (its bytes are compared to see it is not overwritten)."""
    from bicycle_sim.ros import headless
    path = tmp_path_factory.mktemp('recording') / 'run.mcap'
    headless.simulate_to_mcap(path, 0.3, progress=False)
    return path


def _error(capsys):
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and ': error: ' in err, err
    return err


# ------------------------------------------------------------------------------------------
# never overwrite silently


def test_analyze_never_overwrites_its_input(recording, capsys):
    before = recording.read_bytes()
    for force in ([], ['--force']):
        assert cli.main(['analyze', str(recording), '--csv', str(recording)] + force) == 2
        assert 'is an input' in _error(capsys)
    assert recording.read_bytes() == before


def _outputs(recording, tmp):
    """(argv, the existing file it would write) of every verb's output option."""
    plots = tmp / 'plots'
    plots.mkdir()
    cases = [(['analyze', str(recording), '--csv', str(tmp / 'old.csv')], tmp / 'old.csv')]
    cases += [(['analyze', str(recording), '--plots', str(plots)], plots / name)
              for name in ('states.png', 'torques.png', 'track.png')]
    cases += [(['eig', '--speeds', '0:2:1', '--plot', str(tmp / 'old.png')], tmp / 'old.png'),
              (['simulate', '--duration', '0.05', '--quiet', '--output', str(tmp / 'old.mcap')],
               tmp / 'old.mcap')]
    return cases


def test_existing_outputs_are_refused_without_force(recording, tmp_path, capsys):
    for argv, existing in _outputs(recording, tmp_path):
        existing.write_bytes(b'precious')
        assert cli.main(argv) == 2, argv
        err = _error(capsys)
        assert f'{existing} exists; use --force' in err, err
        assert existing.read_bytes() == b'precious', argv
        existing.unlink()


def test_force_overwrites(recording, tmp_path, capsys):
    from bicycle_sim.recording import read_mcap
    for argv, existing in _outputs(recording, tmp_path):
        existing.write_bytes(b'old')
        assert cli.main(argv + ['--force']) == 0, argv
        capsys.readouterr()
        assert existing.read_bytes() != b'old', argv
    assert read_mcap(tmp_path / 'old.mcap').complete
    assert not [p for p in tmp_path.iterdir() if 'partial' in p.name]


def test_the_check_comes_before_any_work(recording, tmp_path, capsys):
    plots = tmp_path / 'plots'
    plots.mkdir()
    (plots / 'track.png').write_bytes(b'old')
    argv = ['analyze', str(recording), '--csv', str(tmp_path / 'new.csv'), '--plots', str(plots)]
    assert cli.main(argv) == 2
    assert 'track.png exists' in _error(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ['plots']
    assert sorted(p.name for p in plots.iterdir()) == ['track.png']


def test_simulate_force_keeps_the_old_file_when_the_run_fails(tmp_path, capsys):
    old = tmp_path / 'run.mcap'
    old.write_bytes(b'old')
    (tmp_path / 'torques.csv').write_text('time,steer_torque\nsoon,1\n')
    assert cli.main(['simulate', '--duration', '0.05', '--quiet', '--output', str(old),
                     '--torques', str(tmp_path / 'torques.csv'), '--force']) == 2
    assert 'torques.csv:2: time must be' in _error(capsys)
    assert old.read_bytes() == b'old'
    assert sorted(p.name for p in tmp_path.iterdir()) == ['run.mcap', 'torques.csv']


# ------------------------------------------------------------------------------------------
# bad inputs: one error line and status 2, every verb, in a subprocess


def _files(tmp, recording):
    """The bad input files of the table, in the directory the commands run in."""
    (tmp / 'run.mcap').write_bytes(recording.read_bytes())
    (tmp / 'input.mcap').write_bytes(recording.read_bytes())   # the one case to overwrite it
    (tmp / 'afile').write_text('a regular file\n')
    (tmp / 'dir.mcap').mkdir()
    (tmp / 'huge_time.csv').write_text('time,steer_torque\n1e308,1\n')
    (tmp / 'late.csv').write_text('time,steer_torque\n0.5,1\n5.0,0\n')
    (tmp / 'wide.csv').write_text('time,steer_torque\n0,' + '1' * (200 * 1024) + '\n')
    text = BENCHMARK.read_text()
    assert '\n  w: 1.02' in text
    (tmp / 'w.yaml').write_text(text.replace('\n  w: 1.02', '\n  w: 1.0e+300', 1))
    (tmp / 'deep.yaml').write_text('[' * 20000 + ']' * 20000 + '\n')
    (tmp / 'noread.mcap').write_bytes(recording.read_bytes())
    (tmp / 'noread.mcap').chmod(0)
    os.symlink('/proc/self/mem', tmp / 'eio.mcap')    # a regular file whose read fails (EIO)
    os.symlink('/dev/full', tmp / 'full.png')          # writes fail (ENOSPC)


AS_ROOT = pytest.mark.skipif(os.geteuid() == 0, reason='root reads a chmod 000 file')
SIM = ['simulate', '--quiet']
OUT = SIM + ['--duration', '1', '--output', 'out.mcap']
BAD = [
    SIM + ['--duration', '1e308'],
    SIM + ['--duration', 'inf'],
    SIM + ['--dt', '1e-320'],
    SIM + ['--dt', '1e308'],
    OUT + ['--torques', 'huge_time.csv'],
    OUT + ['--torques', 'late.csv'],
    OUT + ['--torques', 'wide.csv'],
    OUT + ['--torques', 'dir.mcap'],
    SIM + ['--bicycle', 'deep.yaml', '--duration', '0.1'],
    SIM + ['--bicycle', 'w.yaml', '--duration', '0.1'],
    SIM + ['--duration', '0.1', '--output', 'nodir/x.mcap'],
    SIM + ['--duration', '0.1', '--output', 'run.mcap'],
    ['eig', '--bicycle', 'w.yaml', '--speeds', '0:10:1'],
    ['eig', '--bicycle', 'deep.yaml', '--speeds', '0:10:1'],
    ['eig', '--speeds', '0:1e308:1e307'],
    ['eig', '--speeds', '0:2:1', '--plot', 'full.png'],
    ['eig', '--speeds', '0:2:1', '--plot', 'afile.png'],
    ['analyze', 'dir.mcap'],
    pytest.param(['analyze', 'noread.mcap'], marks=AS_ROOT),
    ['analyze', 'eio.mcap'],
    ['analyze', 'input.mcap', '--csv', 'input.mcap'],
    ['analyze', 'run.mcap', '--csv', '/dev/full'],
    ['analyze', 'run.mcap', '--csv', 'nodir/x.csv'],
    ['analyze', 'run.mcap', '--csv', 'dir.mcap'],
    ['analyze', 'run.mcap', '--plots', 'afile'],
    ['replay', 'dir.mcap'],
    pytest.param(['replay', 'noread.mcap'], marks=AS_ROOT),
    ['replay', 'eio.mcap'],
    ['play', 'run.mcap', '--delay', 'inf'],
    ['play', 'run.mcap', '--delay', 'nan'],
    ['play', 'run.mcap', '--delay', '-1'],
    ['play', 'dir.mcap'],
    pytest.param(['play', 'noread.mcap'], marks=AS_ROOT),
    ['play', 'eio.mcap'],
    ['demo', '--duration', 'inf'],
    ['demo', '--duration', '1e308'],
    ['demo', '--speed', '1e308'],
    ['demo', '--record-dir', 'afile'],
]


@pytest.fixture(scope='module')
def bad_files(tmp_path_factory, recording):
    tmp = tmp_path_factory.mktemp('bad')
    _files(tmp, recording)
    (tmp / 'afile.png').write_bytes(b'old')
    return tmp


@pytest.mark.parametrize('argv', BAD, ids=' '.join)
def test_bad_input_is_one_error_line_and_status_2(argv, bad_files, recording):
    proc = subprocess.run([sys.executable, '-m', 'bicycle_sim.cli'] + argv, cwd=bad_files,
                          env=ros_environment(), capture_output=True, text=True, timeout=120)
    out = bad_files / 'out.mcap'
    recorded = out.exists()
    if recorded:
        out.unlink()   # the next case starts without it
    err = proc.stderr.strip()
    assert (bad_files / 'run.mcap').read_bytes() == recording.read_bytes(), 'overwritten'
    assert 'Traceback' not in err, err
    assert proc.returncode == 2, (proc.returncode, err)
    lines = err.splitlines()
    if lines and lines[0].startswith('usage:'):   # argparse: the usage, then the error line
        lines = lines[-1:]
    assert 1 <= len(lines) <= 3 and 'error: ' in lines[0], err
    assert not recorded
