"""flake8 with ament_flake8's configuration (setup.cfg) over the package, tests, benchmarks, tools.

Zero findings: pycodestyle at 99 columns, pyflakes, Google import order (flake8-import-order),
single quotes (flake8-quotes).
"""

import pathlib
import re
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]


def test_flake8_finds_nothing():
    result = subprocess.run(
        [sys.executable, '-m', 'flake8', '--config', str(REPO / 'setup.cfg'),
         'bicycle_sim', 'test', 'benchmarks', 'tools'],
        cwd=REPO, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_flake8_reports_a_finding(tmp_path):
    # The linter runs with the plugins and options of setup.cfg (so the test above can fail).
    bad = tmp_path / 'bad.py'
    bad.write_text('import sys\nimport os\nx = "double"\ny = ' + repr('a' * 99) + '\n')
    result = subprocess.run(
        [sys.executable, '-m', 'flake8', '--config', str(REPO / 'setup.cfg'), str(bad)],
        capture_output=True, text=True)
    codes = set(re.findall(r'^\S+:\d+:\d+: ([A-Z]+\d+) ', result.stdout, flags=re.M))
    assert {'F401', 'I100', 'Q000', 'E501'} <= codes, result.stdout
