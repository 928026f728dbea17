"""Generate the measured bicycles and riders, config/bicycles/<name>.yaml, from BicycleParameters.

``tools/make_bicycles.py [--data DIR] [--output DIR] [--check] [--test-data DIR]``

DIR (``--data``) is a copy of moorepants/BicycleParameters' ``data/`` with its README.md (which
names the commit) and LICENSE.txt beside it (default: /work/shared/reference/bicycleparameters,
the project machine's copy).  Development dependencies: ``bicycleparameters`` (1.5.2) and
``yeadon`` (2.0.1).

Every bicycle of the data set is written (:data:`BICYCLES`), from its raw measurements
(``RawData/<Name>Measured.txt``: geometry, masses, pendulum periods; ``bicycleparameters``
computes the benchmark parameters, ``Bicycle(..., forceRawCalc=True)``) where they exist and
are complete, from its published ``Parameters/<Name>Benchmark.txt`` otherwise; and every
measured rider on the bicycle it was measured on (:data:`RIDERS`, the ``<Rider><Bicycle>
YeadonCFG.txt`` files of the data): ``yeadon`` builds the rider from the 95 anthropometric
measurements, ``bicycleparameters.rider.configure_rider`` seats it on the bicycle (hands on the
handlebar, feet on the bottom bracket), and :func:`bicycle_sim.dynamics.measured.combine_rider`
adds it to the rear body (checked against bicycleparameters' own ``combine_bike_rider`` to
:data:`COMBINATION_TOLERANCE`).  The data set's Benchmark bicycle is checked to equal
config/bicycles/benchmark.yaml (Meijaard et al. 2007) and not written; Tms, the two-mass-skate
(wheels of zero radius and mass), cannot be modelled with rolling wheels and is not shipped.

``--check`` writes nothing and exits with status 1 naming every file whose text differs.
``--test-data DIR`` also copies the raw files the sets are computed from, the licence and a
README with their checksums to DIR (test/data/bicycleparameters: the tests recompute every set
with bicycleparameters from them, since a clone has no /work/shared).
"""

import argparse
import contextlib
import hashlib
import io
import pathlib
import re
import shutil
import sys
import warnings

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from bicycle_sim.dynamics import measured  # noqa: E402
from bicycle_sim.dynamics.parameters import load_parameters  # noqa: E402
from bicycle_sim.dynamics.parameters import validate_parameters  # noqa: E402
from bicycle_sim.dynamics.tables import BENCHMARK_PARAMETERS  # noqa: E402

DEFAULT_DATA = pathlib.Path('/work/shared/reference/bicycleparameters')
OUTPUT = REPO / 'config' / 'bicycles'
TEST_DATA = REPO / 'test' / 'data' / 'bicycleparameters'
#: Largest relative difference allowed between our rider combination and bicycleparameters'.
COMBINATION_TOLERANCE = 1e-12
#: Largest residual [m] of the rider's seating equations accepted (hands and feet placement).
SEATING_TOLERANCE = 0.02
#: file name -> (the data set's bicycle, what it is).
BICYCLES = {
    'balanceassistv1': ('Balanceassistv1', 'the balance-assist electric bicycle, version 1'),
    'browser': ('Browser', 'Batavus Browser, a Dutch city bicycle'),
    'browserins': ('Browserins', 'Batavus Browser with its instrumentation'),
    'crescendo': ('Crescendo', 'Batavus Crescendo Deluxe'),
    'fisher': ('Fisher', 'Gary Fisher mountain bicycle'),
    'gyro': ('Gyro', "a child's bicycle with a flywheel in its front wheel"),
    'pista': ('Pista', 'Bianchi Pista, a track bicycle'),
    'rigid': ('Rigid', 'the instrumented bicycle with its rigid rider harness'),
    'rigidcl': ('Rigidcl', 'the instrumented bicycle, harness set as Charlie and Luke rode it'),
    'silver': ('Silver', 'the Silver bicycle of the data set'),
    'stratos': ('Stratos', 'Batavus Stratos Deluxe'),
    'yellow': ('Yellow', 'the Yellow bicycle'),
    'yellowrev': ('Yellowrev', 'the Yellow bicycle with its fork reversed'),
}
#: (file name of the bicycle, the data set's rider, about the rider).
RIDERS = (
    ('balanceassistv1', 'Jason', 'Jason K. Moore'),
    ('browser', 'Jason', 'Jason K. Moore'),
    ('browserins', 'Jason', 'Jason K. Moore'),
    ('rigid', 'Jason', 'Jason K. Moore'),
    ('stratos', 'Jason', 'Jason K. Moore'),
    ('rigidcl', 'Charlie', 'Charlie'),
    ('rigidcl', 'Luke', 'Luke'),
    ('gyro', 'Child', "a five-year-old: Charlie's measurements scaled by 1.016/1.758 "
     '(riders/Child/RawData/convert.py)'),
)
#: Bicycles whose raw file cannot give the benchmark parameters, and why.
INCOMPLETE_RAW = {'Silver': 'its RawData/SilverMeasured.txt holds only the seat and handlebar '
                            'geometry, no pendulum measurements'}
#: Bicycles of the data set not shipped, and why.
NOT_SHIPPED = {
    'Benchmark': 'equal to config/bicycles/benchmark.yaml (Meijaard et al. 2007 Table 1), '
                 'which is shipped as benchmark',
    'Tms': 'the two-mass-skate: wheels of zero radius and mass, which a model of rolling '
           'wheels cannot take (radii and masses must be > 0)',
}
FLYWHEEL_NOTE = ('the flywheel D in the front wheel (mD {mD} kg, IDxx {IDxx} kg m^2, IDyy {IDyy} '
                 'kg m^2) is not '
                 "part of the Carvallo-Whipple model and not in this file (bicycleparameters' "
                 'linear model ignores it as well): this is the bicycle without its flywheel, '
                 'mF being the front wheel weighed without it')


def data_commit(root):
    """(commit, date) of the data set, from its README.md."""
    text = (root / 'README.md').read_text(encoding='utf-8')
    match = re.search(r'commit ([0-9a-f]{7,40})\s+of\s+(\d{4}-\d{2}-\d{2})', text)
    if not match:
        raise SystemExit(f'{root / "README.md"} names no commit ("commit <sha> of <date>")')
    return match.groups()


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@contextlib.contextmanager
def _quiet():
    """bicycleparameters prints its progress, uncertainties warns of exact values."""
    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter('ignore')
        yield


@contextlib.contextmanager
def _recorded_fsolve(record):
    """Record fsolve's residual in the rider's configuration (bicycleparameters.rider)."""
    from bicycleparameters import rider
    from scipy.optimize import fsolve

    def solve(function, guess):
        solution, info, ier, message = fsolve(function, guess, full_output=True)
        residual = np.abs(info['fvec'])
        # configure_rider's equations: 0-1 the feet on the pedals (bottom bracket), 2-9 the
        # hands on the handlebar grips (their distances to the hubs, the arms' angles)
        record.update(feet=float(np.max(residual[:2])), hands=float(np.max(residual[2:])),
                      ier=int(ier), message=' '.join(message.split()))
        return solution

    original, rider.fsolve = rider.fsolve, solve
    try:
        yield
    finally:
        rider.fsolve = original


def _capital(text):
    return text[:1].upper() + text[1:]


def _nominal(values):
    return {name: float(getattr(values[name], 'nominal_value', values[name]))
            for name in BENCHMARK_PARAMETERS}


def _std(values):
    return {name: float(getattr(values[name], 'std_dev', 0.0)) for name in BENCHMARK_PARAMETERS}


def bicycle_set(data, name):
    """(bicycleparameters Bicycle, raw: bool, [source files]) of a data-set bicycle."""
    import bicycleparameters as bp
    directory = data / 'bicycles' / name
    raw_file = directory / 'RawData' / f'{name}Measured.txt'
    raw = raw_file.is_file() and name not in INCOMPLETE_RAW
    with _quiet():
        bicycle = bp.Bicycle(name, pathToData=str(data), forceRawCalc=raw)
    used = raw_file if raw else directory / 'Parameters' / f'{name}Benchmark.txt'
    return bicycle, raw, [used]


def rider_set(data, bicycle, name):
    """(bicycle-alone values, rider dict, bicycleparameters' combination, record, files).

    The rider dict has ``mass``, ``centre`` (3,) and ``inertia`` (3, 3) in the benchmark axes.
    """
    from bicycleparameters import rider as bp_rider
    alone = dict(bicycle.parameters['Benchmark'])
    record = {}
    path = data / 'riders' / name
    with _quiet(), _recorded_fsolve(record):
        rider_par, human, combined = bp_rider.configure_rider(
            str(path), bicycle.bicycleName, dict(alone), bicycle.parameters['Measured'], False)
    # configure_rider's rotation from the Yeadon frame to the bicycle's
    rotation = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    inertia = np.asarray(human.inertia_transformed(rotmat=rotation), dtype=float)
    scale = float(np.max(np.abs(inertia)))
    for key, index in (('IBxx', (0, 0)), ('IByy', (1, 1)), ('IBzz', (2, 2)), ('IBxz', (2, 0))):
        if not abs(inertia[index] - float(rider_par[key])) <= 1e-13 * scale:
            raise SystemExit(f"{name}: the Yeadon tensor differs from configure_rider's {key}")
    body = {'mass': float(rider_par['mB']), 'inertia': inertia,
            'centre': np.array([float(rider_par[k]) for k in ('xB', 'yB', 'zB')])}
    files = [path / 'RawData' / f'{name}YeadonMeas.txt',
             path / 'RawData' / f'{name}{bicycle.bicycleName}YeadonCFG.txt']
    return alone, body, combined, record, files


def _bound(value, floor):
    """``value`` with two digits, or ``< floor`` below it: rounding-level numbers differ in the
    last bits from one process to another (NumPy's sums round by memory alignment)."""
    return f'< {floor:.0e}' if value < floor else f'{value:.1e}'


def _relative_difference(ours, theirs):
    scale = {name: max(abs(theirs[name]), 1e-300) for name in measured.REAR_BODY}
    return max(abs(ours[name] - theirs[name]) / scale[name] for name in measured.REAR_BODY)


def _header(root, name, description, files, method, uncertainty, rider_text):
    commit, date = data_commit(root)
    import bicycleparameters
    import uncertainties
    import yeadon
    listed = '\n'.join(f'{path.relative_to(root / "data")} (sha256 {_sha(path)[:16]})'
                       for path in files)
    return {
        'bicycle': f'{name} ({description})',
        'rider': rider_text,
        'source': f'moorepants/BicycleParameters data/, commit {commit} of {date}, BSD '
                  '2-clause licence (Copyright (c) 2011-2025, BicycleParameters Authors)',
        'files': listed,
        'method': method,
        'uncertainties': uncertainty,
        'generated': f'by tools/make_bicycles.py with bicycleparameters '
                     f'{bicycleparameters.__version__}, yeadon {yeadon.__version__}, '
                     f'uncertainties {uncertainties.__version__}; do not edit (a test '
                     'regenerates it and requires the same text)',
    }


def _method(raw, name):
    if raw:
        return (f'bicycleparameters Bicycle({name!r}, forceRawCalc=True): the benchmark '
                'parameters of Meijaard et al. (2007) from the raw measurements (geometry, '
                'masses, mass centres from the lines of the hanging pendulum orientations, '
                'inertias from compound and torsional pendulum periods; Moore, Hubbard, '
                'Kooijman, Schwab 2009; Moore 2012 ch. 2)')
    why = INCOMPLETE_RAW.get(name, 'there is no raw measurement file')
    return (f'the published benchmark parameters, read by bicycleparameters Bicycle({name!r}) '
            f'({why})')


def _uncertainty_text(std, raw):
    if not any(std.values()):
        return 'none given (the data set gives +/- 0.0 for every value)'
    return ("one standard deviation, in each value's comment, propagated by bicycleparameters "
            '(the uncertainties package, linear, with correlations) from the measurement '
            f'uncertainties in the {"raw" if raw else "published"} file')


def triangle_excess(values):
    """{body: how far its largest principal moment exceeds the sum of the other two} [kg m^2]
    (ufloats) of the benchmark bodies B and H whose tensor violates the triangle inequality.

    In-plane principal moments (Ixx + Izz) / 2 +/- r, r = sqrt(((Ixx - Izz) / 2)^2 + Ixz^2):
    the inequality fails when Iyy > Ixx + Izz or 2 r > Iyy.
    """
    from uncertainties import umath
    excess = {}
    for body in 'BH':
        xx, yy, zz, xz = (values[f'I{body}{axes}'] for axes in ('xx', 'yy', 'zz', 'xz'))
        radius = umath.sqrt(((xx - zz) / 2.0) ** 2 + xz ** 2)
        worst = max((yy - (xx + zz), 2.0 * radius - yy), key=lambda u: u.nominal_value)
        if worst.nominal_value > 0.0:
            excess[body] = worst
    return excess


def _refused(values, problems):
    """Why a set the parameter validation refuses is not shipped."""
    parts = [f'body {body}: the largest principal moment exceeds the sum of the other two by '
             f'{u.nominal_value:.3g} +/- {u.std_dev:.2g} kg m^2 '
             f'({u.nominal_value / u.std_dev:.1f} standard deviations)'
             for body, u in triangle_excess(values).items() if u.std_dev > 0.0]
    return ('refused by the parameter validation: ' + '; '.join(parts or problems) +
            ': no rigid body has such an inertia tensor')


def generate(root):
    """({file name: text} of every shipped measured bicycle and rider, {file name: why not
    shipped} of the sets the parameter validation refuses) (see the module docstring)."""
    data = root / 'data'
    texts, refused = {}, {}
    _check_benchmark(data)
    for filename, (name, description) in BICYCLES.items():
        bicycle, raw, files = bicycle_set(data, name)
        values = bicycle.parameters['Benchmark']
        problems = validate_parameters(_nominal(values), 'benchmark')
        if problems:
            refused[f'{filename}.yaml'] = _refused(values, problems)
        method = _method(raw, name)
        if 'mD' in values:
            shown = {k: f'{values[k].nominal_value:.6g}' for k in ('mD', 'IDxx', 'IDyy')}
            method += '; ' + FLYWHEEL_NOTE.format(**shown)
        std = _std(values)
        header = _header(root, name, description, files, method, _uncertainty_text(std, raw),
                         'none (the bicycle alone: body B is the rear frame)')
        if not problems:
            texts[f'{filename}.yaml'] = measured.bicycle_file_text(
                _nominal(values), header, std if any(std.values()) else None,
                title=f'{_capital(description)}: benchmark parameters, without a rider')
        for bike, rider, about in RIDERS:
            if bike == filename:
                texts[f'{filename}_{rider.lower()}.yaml'] = _rider_text(
                    root, bicycle, files, method, description, rider, about)
    return texts, refused


def _rider_text(root, bicycle, files, method, description, rider, about):
    alone, body, combined, record, rider_files = rider_set(root / 'data', bicycle, rider)
    ours, out_of_plane = measured.combine_rider(_nominal(alone), body['mass'], body['centre'],
                                                body['inertia'])
    difference = _relative_difference(ours, _nominal(combined))
    scale = 1e-12 * float(np.max(np.abs(body['inertia'])))
    if not difference <= COMBINATION_TOLERANCE:
        raise SystemExit(f'{rider} on {bicycle.bicycleName}: the combination differs from '
                         f"bicycleparameters' by {difference:.3g} (relative)")
    if not max(record['hands'], record['feet']) < SEATING_TOLERANCE:
        raise SystemExit(f'{rider} on {bicycle.bicycleName}: the seating is off by more than '
                         f'{SEATING_TOLERANCE} m: {record}')
    seated = (f'fsolve status {record["ier"]}, feet within {_bound(record["feet"], 1e-9)} m '
              f'and hands within {_bound(record["hands"], 1e-9)} m of the pedals and grips')
    if record['ier'] != 1:
        seated += (f', not converged: "{record["message"]}", so the hands are placed that far '
                   'from the grips (the arms cannot reach them exactly)')
    method += (f'; rider: yeadon Human from {rider}YeadonMeas.txt, seated by bicycleparameters '
               f'rider.configure_rider per {rider}{bicycle.bicycleName}YeadonCFG.txt '
               f'({seated}), added to body B '
               "by bicycle_sim.dynamics.measured.combine_rider (bicycleparameters' "
               f'combine_bike_rider agrees to {_bound(difference, 1e-15)} relative); out of '
               "the bicycle's plane, so not in the benchmark form: yB "
               f'{_bound(abs(out_of_plane["yB"]), 1e-12)} m, IBxy and IByz '
               f'{_bound(max(abs(out_of_plane["IBxy"]), abs(out_of_plane["IByz"])), scale)} '
               'kg m^2 in magnitude')
    problems = validate_parameters(ours, 'benchmark')
    if problems:
        raise SystemExit(f'{rider} on {bicycle.bicycleName}: ' + '; '.join(problems))
    std = _std(combined)
    header = _header(root, bicycle.bicycleName, description, files + rider_files, method,
                     _uncertainty_text(std, True) + '; the Yeadon rider carries none',
                     f'{rider} ({about}), {body["mass"]:g} kg, a rigid body in body B')
    return measured.bicycle_file_text(ours, header, std,
                                      title=f'{_capital(description)} with rider {rider}: '
                                      'benchmark parameters')


def _check_benchmark(data):
    """The data set's Benchmark bicycle must be Meijaard et al. (2007)'s, benchmark.yaml."""
    from bicycle_sim.dynamics.tables import benchmark_to_moore
    bicycle, _, _ = bicycle_set(data, 'Benchmark')
    ours = load_parameters(OUTPUT / 'benchmark.yaml')
    theirs = benchmark_to_moore(_nominal(bicycle.parameters['Benchmark']))
    if ours != theirs:
        raise SystemExit("the data set's Benchmark bicycle differs from benchmark.yaml")


def copy_test_data(root, target):
    """Copy the raw files of every shipped set, the licence and a README to ``target``."""
    data = root / 'data'
    files = [data / 'bicycles' / 'Benchmark' / 'Parameters' / 'BenchmarkBenchmark.txt']
    for name, _ in BICYCLES.values():
        files += bicycle_set(data, name)[2]
    for bike, rider, _ in RIDERS:
        name = BICYCLES[bike][0]
        files += [data / 'riders' / rider / 'RawData' / f'{rider}YeadonMeas.txt',
                  data / 'riders' / rider / 'RawData' / f'{rider}{name}YeadonCFG.txt']
    if target.exists():
        shutil.rmtree(target)
    rows = []
    for path in sorted(set(files)):
        relative = path.relative_to(root)
        (target / relative).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, target / relative)
        rows.append(f'| `{relative}` | `{_sha(path)}` |')
    shutil.copyfile(root / 'LICENSE.txt', target / 'LICENSE.txt')
    commit, date = data_commit(root)
    (target / 'README.md').write_text(TEST_README.format(
        commit=commit, date=date, count=len(rows), rows='\n'.join(rows)), encoding='utf-8')


TEST_README = """\
# BicycleParameters raw data for test/test_bicycles.py

These {count} files come from [moorepants/BicycleParameters](https://github.com/moorepants/\
BicycleParameters) `data/` at commit `{commit}` ({date}), copied byte for byte by
`tools/make_bicycles.py --test-data test/data/bicycleparameters`: the raw measurements (or,
where there are none, the published benchmark parameters) of every bicycle and rider that
script computes, the sets shipped in `config/bicycles/` and those the parameter validation
refuses. The tests recompute each set with `bicycleparameters` and `yeadon` from them (a clone
has no `/work/shared`) and compare it with the shipped file and with bicycle_sim's own
eigenvalues.

| file | sha256 |
|---|---|
{rows}

Licence: BicycleParameters is under the BSD 2-Clause License, Copyright (c) 2011-2025,
BicycleParameters Authors (`LICENSE.txt` here, copied from the data set).
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--data', type=pathlib.Path, default=DEFAULT_DATA,
                        help=f'the data set (README.md, LICENSE.txt, data/) ({DEFAULT_DATA})')
    parser.add_argument('--output', type=pathlib.Path, default=OUTPUT,
                        help='where the bicycle files go (config/bicycles)')
    parser.add_argument('--check', action='store_true',
                        help='write nothing; exit 1 if a file would change')
    parser.add_argument('--test-data', type=pathlib.Path, default=None, metavar='DIR',
                        help='also copy the raw files to DIR (test/data/bicycleparameters)')
    args = parser.parse_args(argv)
    if not (args.data / 'data' / 'bicycles').is_dir():
        parser.error(f'{args.data} has no data/bicycles directory')
    texts, refused = generate(args.data)
    for name, why in refused.items():
        print(f'not shipped: {name}: {why}')
    if args.check:
        changed = [name for name, text in texts.items()
                   if not (args.output / name).is_file()
                   or (args.output / name).read_text(encoding='utf-8') != text]
        for name in changed:
            print(f'would change: {args.output / name}')
        return 1 if changed else 0
    for name, text in texts.items():
        (args.output / name).write_text(text, encoding='utf-8')
        print(f'wrote {args.output / name}')
    if args.test_data is not None:
        copy_test_data(args.data, args.test_data)
        print(f'copied the raw files to {args.test_data}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
