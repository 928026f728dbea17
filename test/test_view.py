"""``bicycle_sim view``: the 3D page of a recorded run, its data, its errors, a real browser.

The reference for every position is written here from Moore's definitions (the rotations
yaw-roll-pitch-steer, the rear wheel centre rr above the contact along the roll frame's
vertical, the steer axis point d1 ahead of it along c1, the front wheel centre d2 down the
steer axis and d3 along e1), not from the generated code the page's data comes from; the
page's axes are (x, -z, y) of the model's.  Tolerances: positions 1e-9 m (the issue's bound;
the data carry the positions with repr precision), rotations 1e-12, between two samples
linear interpolation (1e-12 m) and scipy's Slerp of the rotations (1e-12); the drawn objects'
float32 matrices 1e-5 m.  The browser test needs a Chromium (Debian's ``chromium``; ``make test``
installs it where it can) and skips without one.
"""

import io
import json
import os
import pathlib
import time
import urllib.request

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from bicycle_sim import cli, recording
from bicycle_sim.cli import view as view_cli
from bicycle_sim.recording import runs, view
from bicycle_sim.recording.view_browser import find_chromium, HeadlessChromium
from bicycle_sim.ros import headless


@pytest.fixture(scope='module')
def fall_run(tmp_path_factory):
    """A torque-free run at 2 m/s: it falls (by steer) after 0.92 s, 93 samples."""
    path = tmp_path_factory.mktemp('view') / 'fall.mcap'
    result = headless.simulate_to_mcap(path, 3.0, {'initial_speed': 2.0}, progress=False)
    assert result['fell']
    return path


def _rotation(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def reference(q, par):
    """Wheel centres, contact point and body rotations (N <- body) from Moore's definitions."""
    A = _rotation(2, q[2])
    B = A @ _rotation(0, q[3])
    C = B @ _rotation(1, q[4])
    E = C @ _rotation(2, q[6])
    rear = np.array([q[0], q[1], 0.0]) - par['rr'] * B[:, 2]
    steer = rear + par['d1'] * C[:, 0]
    front = steer + par['d2'] * E[:, 2] + par['d3'] * E[:, 0]
    return {'rear_centre': rear, 'front_centre': front,
            'rear_contact': np.array([q[0], q[1], 0.0]),
            'rear_frame': C, 'rear_wheel': C @ _rotation(1, q[5]),
            'front_frame': E, 'front_wheel': E @ _rotation(1, q[7])}


def to_page(p):
    return np.array([p[0], -p[2], p[1]])


def from_page(p):
    return np.array([p[0], p[2], -p[1]])


def test_page_axes_are_a_proper_rotation_with_y_up():
    S = view.AXES
    np.testing.assert_array_equal(S @ S.T, np.eye(3))
    assert np.linalg.det(S) == 1.0
    np.testing.assert_array_equal(S @ [0, 0, -1], [0, 1, 0])   # up (-n3) is the page's +Y
    np.testing.assert_array_equal(view.page_vector([1.0, 2.0, 3.0]), [1.0, -3.0, 2.0])


def test_page_data_equal_the_recording(fall_run):
    run = runs.load_run(fall_run)
    data = view.view_data(run, speed=0.5)
    n = len(run.time)
    assert data['samples'] == n and len(data['time']) == n and data['speed'] == 0.5
    assert data['time'][0] == 0.0 and data['time'][-1] == pytest.approx(0.92, abs=1e-12)
    assert data['fall'] == {'time': pytest.approx(0.92, abs=1e-12), 'index': n - 1,
                            'reason': 'steer'}
    assert data['episodes'] == [[0, n]]
    assert data['shapes']['rear_radius'] == run.bicycle['rr']
    worst = {'position': 0.0, 'rotation': 0.0}
    for i in range(n):
        ref = reference(run.q[i], run.bicycle)
        for key in ('rear_centre', 'front_centre', 'rear_contact'):
            got = np.array(data[key][3 * i:3 * i + 3])
            worst['position'] = max(worst['position'],
                                    float(np.max(np.abs(got - to_page(ref[key])))))
        for key in ('rear_frame', 'rear_wheel', 'front_frame', 'front_wheel'):
            got = np.array(data[key][9 * i:9 * i + 9]).reshape(3, 3)
            page = np.array([to_page(col) for col in ref[key].T]).T   # columns mapped
            page = np.array([to_page(row) for row in page])           # rows too: S R S^T
            worst['rotation'] = max(worst['rotation'], float(np.max(np.abs(got - page))))
    assert worst['position'] < 1e-9, worst
    assert worst['rotation'] < 1e-12, worst
    json.dumps(data, allow_nan=False)   # strict JSON


def _error(capsys):
    """The one error line (argparse puts its usage before it)."""
    lines = capsys.readouterr().err.strip().splitlines()
    usage = lines[:-1]
    assert not usage or usage[0].startswith('usage: bicycle_sim view'), lines
    assert len(lines) and lines[-1].startswith('bicycle_sim view: error: '), lines
    assert sum('error' in line for line in lines) == 1, lines
    return lines[-1]


def test_writes_a_page_that_fetches_nothing_from_the_internet(fall_run, tmp_path, capsys):
    out = tmp_path / 'page'
    assert cli.main(['view', str(fall_run), '--output', str(out), '--speed', '2']) == 0
    printed = capsys.readouterr().out
    assert f'wrote {out / "index.html"}' in printed
    assert (out / 'index.html').resolve().as_uri() in printed
    assert sorted(os.listdir(out)) == sorted(view.PAGE_FILES)
    three, licence = view.three_js_files()
    assert (out / 'three.min.js').read_bytes() == three.read_bytes()
    assert 'MIT License' in (out / 'three.js-LICENSE').read_text()
    text = (out / 'run-data.js').read_text()
    assert text.startswith('window.BICYCLE_RUN = ') and text.endswith(';\n')
    data = json.loads(text[len('window.BICYCLE_RUN = '):-2])
    assert data['speed'] == 2.0 and data['file'] == 'fall.mcap'
    for name in ('index.html', 'view.js'):   # only files of the page are referenced
        page = (out / name).read_text()
        assert 'http://' not in page and 'https://' not in page and '//cdn' not in page
    assert 'src="three.min.js"' in (out / 'index.html').read_text()
    # the help states the range that is checked
    assert f'[{view.MIN_SPEED:g}, {view.MAX_SPEED:g}]' in cli.build_parser()._subparsers \
        ._group_actions[0].choices['view'].format_help()
    # the default directory is RUN-view beside the run
    assert view.default_output(fall_run) == fall_run.with_name('fall-view')


def test_bad_input_gives_one_clear_error(fall_run, tmp_path, capsys):
    other = tmp_path / 'other.mcap'   # a valid MCAP file of another tool: no state topic
    rec = recording.McapRecorder(other)
    rec.add_topic('/chatter', 'std_msgs/msg/String')
    rec.close()
    cut = tmp_path / 'cut.mcap'       # a run whose end is missing (a killed recording)
    data = fall_run.read_bytes()
    cut.write_bytes(data[:len(data) * 2 // 3])
    assert not recording.read_mcap(cut).complete
    cases = [
        ([str(other)], 'not a bicycle_sim run'),
        ([str(cut)], 'the recording is truncated (truncated: read up to the last complete '
                     'record); bicycle_sim view shows complete runs only'),
        ([str(tmp_path / 'missing.mcap')], 'no such file'),
        ([str(fall_run), '--speed', '0'], 'speed must be in [0.01, 100], got 0.0'),
        ([str(fall_run), '--speed', 'nan'], "'nan' is not finite"),
        ([str(fall_run), '--output', str(fall_run.parent)], 'holds the recording'),
        ([str(fall_run), '--output', str(fall_run)], 'exists and is not a directory'),
        ([str(fall_run), '--output', str(tmp_path / 'no' / 'dir')], 'directory does not exist'),
    ]
    for args, message in cases:
        out = tmp_path / 'out'
        code = None
        try:
            code = cli.main(['view', *args, '--output', str(out)] if '--output' not in args
                            else ['view', *args])
        except SystemExit as exc:   # argparse rejects the argument
            code = exc.code
        assert code == 2, args
        assert message in _error(capsys), args
        assert not out.exists(), args   # nothing written
    # an existing directory is refused without --force and its files are kept
    out = tmp_path / 'existing'
    out.mkdir()
    (out / 'index.html').write_text('mine')
    assert cli.main(['view', str(fall_run), '--output', str(out)]) == 2
    assert _error(capsys).endswith(f'{out} exists; use --force to replace the page in it')
    assert (out / 'index.html').read_text() == 'mine'
    (out / 'notes.txt').write_text('kept')
    assert cli.main(['view', str(fall_run), '--output', str(out), '--force']) == 0
    assert (out / 'index.html').read_text() != 'mine'
    assert (out / 'notes.txt').read_text() == 'kept'   # --force replaces the page's files only


def test_the_command_make_run_prints_makes_the_page(fall_run, tmp_path, monkeypatch):
    import shlex
    from bicycle_sim.cli.demo import view_command
    run = tmp_path / 'a run.mcap'
    run.write_bytes(fall_run.read_bytes())
    assert view_command(run, '.venv/bin/bicycle_sim') == \
        f".venv/bin/bicycle_sim view '{run}' --open"
    assert view_command(run, '/usr/lib/python3/bicycle_sim/cli/__main__.py').startswith(
        'bicycle_sim view ')
    words = shlex.split(view_command(run, 'bicycle_sim'))
    assert words[0] == 'bicycle_sim' and words[-1] == '--open'
    assert cli.main(words[1:-1]) == 0   # as printed, without --open
    assert (tmp_path / 'a run-view' / 'index.html').is_file()


def test_open_serves_the_page_on_loopback(fall_run, tmp_path, monkeypatch, capsys):
    opened = []

    def browser(url):   # the default browser: fetch the page as it would
        with urllib.request.urlopen(url, timeout=10) as reply:
            opened.append((url, reply.read()))
        with urllib.request.urlopen(url.replace('index.html', 'run-data.js'), timeout=10):
            pass
        return True

    def interrupt():
        raise KeyboardInterrupt

    import webbrowser
    monkeypatch.setattr(webbrowser, 'open', browser)
    monkeypatch.setattr(view_cli, 'wait_for_interrupt', interrupt)
    out = tmp_path / 'served'
    assert cli.main(['view', str(fall_run), '--output', str(out), '--open']) == 0
    (url, body), = opened
    assert url.startswith('http://127.0.0.1:') and url.endswith('/index.html')
    assert body == (out / 'index.html').read_bytes()
    assert f'serving {out} on {url}' in capsys.readouterr().out
    with pytest.raises(OSError):   # the server is gone after Ctrl-C
        urllib.request.urlopen(url, timeout=2)


def _png(data):
    import matplotlib.image
    return matplotlib.image.imread(io.BytesIO(data))[:, :, :3]


def _box(browser, radius):
    """Pixel box (x0, x1, y0, y1) around both wheels at the page's current time."""
    corners = []
    for body in ('rear_wheel', 'front_wheel'):
        x, y, z = browser.evaluate(f'bicycleView.pose.{body}.origin')
        for dx, dy in ((-radius, -radius), (radius, radius), (-radius, radius), (radius, 0)):
            corners.append(browser.evaluate(f'bicycleView.screenOf({x + dx}, {y + dy}, {z})'))
    corners = np.array(corners)
    return (int(corners[:, 0].min()), int(corners[:, 0].max()) + 1,
            int(corners[:, 1].min()), int(corners[:, 1].max()) + 1)


def _group_alive(pgid):
    """True if a process (not a zombie) of the process group is still there."""
    for entry in pathlib.Path('/proc').iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / 'stat').read_text().rsplit(')', 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == pgid and fields[0] != 'Z':
                return True
    return False


@pytest.mark.slow
def test_the_page_in_headless_chromium(fall_run, tmp_path):
    if find_chromium() is None:
        pytest.skip('no chromium found (apt-get install chromium; make test installs it as '
                    'root): the page is not rendered')
    out = tmp_path / 'page'
    view.write_view(fall_run, out, speed=1.0)
    run = runs.load_run(fall_run)
    radius = run.bicycle['rr']
    browser = HeadlessChromium(tmp_path / 'profile', width=900, height=600)
    try:
        browser.start()
        pid = browser.pid
        browser.load((out / 'index.html').resolve().as_uri(),
                     'window.bicycleView && window.bicycleView.ready')
        assert browser.evaluate('bicycleView.renderer') == 'webgl'
        times = browser.evaluate('BICYCLE_RUN.time')
        # wheel centres at three sample times: the page's numbers and its drawn objects
        for i in (0, len(times) // 2, len(times) - 1):
            browser.evaluate(f'bicycleView.seek(BICYCLE_RUN.time[{i}])')
            assert browser.evaluate('[bicycleView.index, bicycleView.weight]') == [i, 0]
            ref = reference(run.q[i], run.bicycle)
            for body, key in (('rear_wheel', 'rear_centre'), ('front_wheel', 'front_centre'),
                              ('rear_frame', 'rear_centre'), ('front_frame', 'front_centre')):
                used = np.array(browser.evaluate(f'bicycleView.pose.{body}.origin'))
                assert np.max(np.abs(from_page(used) - ref[key])) < 1e-9, (i, body)
                drawn = browser.evaluate(
                    f'Array.from(bicycleView.objects.{body}.matrixWorld.elements)')
                assert np.max(np.abs(np.array(drawn[12:15]) - used)) < 1e-5, (i, body)
            fallen = browser.evaluate("document.getElementById('fallen').style.display")
            assert fallen == ('block' if i == len(times) - 1 else 'none')
        # between two samples: positions interpolated linearly, rotations by slerp
        i = len(times) // 3
        browser.evaluate(f'bicycleView.seek(0.75 * BICYCLE_RUN.time[{i}] + '
                         f'0.25 * BICYCLE_RUN.time[{i + 1}])')
        index, weight = browser.evaluate('[bicycleView.index, bicycleView.weight]')
        assert index == i and weight == pytest.approx(0.25, abs=1e-9)
        data = browser.evaluate('BICYCLE_RUN')
        for body, key in (('rear_wheel', 'rear_centre'), ('front_frame', 'front_centre')):
            pose = browser.evaluate(f'bicycleView.pose.{body}')
            a, b = (np.array(data[key][3 * j:3 * j + 3]) for j in (i, i + 1))
            assert np.max(np.abs(np.array(pose['origin']) - (a + weight * (b - a)))) < 1e-12
            rotations = Rotation.from_matrix([np.reshape(data[body][9 * j:9 * j + 9], (3, 3))
                                              for j in (i, i + 1)])
            expected = Slerp([0.0, 1.0], rotations)([weight]).as_matrix()[0]
            assert np.max(np.abs(np.reshape(pose['rotation'], (3, 3)) - expected)) < 1e-12
        assert 'fell at t = 0.920 s (steer' in browser.evaluate(
            "document.getElementById('fallen').textContent")
        # two times: the canvas is drawn, and differs where the bicycle is
        shots, boxes = [], []
        for t in (0.1, 0.85):
            browser.evaluate(f'bicycleView.seek({t})')
            shots.append(_png(browser.screenshot()))
            boxes.append(_box(browser, radius))
        for shot in shots:
            assert shot.std() > 0.05 and len(np.unique(shot.reshape(-1, 3), axis=0)) > 200
        x0, x1 = max(0, min(b[0] for b in boxes)), min(900, max(b[1] for b in boxes))
        y0, y1 = max(0, min(b[2] for b in boxes)), min(600, max(b[3] for b in boxes))
        assert x1 - x0 > 50 and y1 - y0 > 50, boxes
        region = [s[y0:y1, x0:x1] for s in shots]
        for r in region:   # the tyres are there: dark pixels
            assert np.mean(r.max(axis=2) < 0.25) > 0.005
        changed = np.mean(np.abs(region[0] - region[1]).max(axis=2) > 0.1)
        assert changed > 0.05, changed
        # play at 10x runs to the end and stops; the slider seeks
        browser.evaluate('bicycleView.seek(0); bicycleView.setSpeed(10); bicycleView.play()')
        browser.wait_for('!bicycleView.playing', timeout=20)
        assert browser.evaluate('bicycleView.time') == times[-1]
        browser.evaluate("var s = document.getElementById('slider'); s.value = '0.5'; "
                         "s.dispatchEvent(new Event('input'))")
        assert browser.evaluate('bicycleView.time') == 0.5
        assert browser.errors == []
        assert browser.requests and all(url.startswith('file://') for url in browser.requests)
    finally:
        browser.close()
    deadline = time.monotonic() + 10
    while _group_alive(pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _group_alive(pid), 'a chromium process is left'
