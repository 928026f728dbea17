"""``bicycle_sim sweep``: parameter and controller sweeps on Dask, one Parquet row per run.

``bicycle_sim sweep SPEC.yaml [--scheduler ADDRESS] [--workers N] [--output RESULTS.parquet]
[--resume | --force]`` parses its arguments and delegates to :mod:`bicycle_sim.sweep`.
"""

import argparse
from pathlib import Path
import sys

from bicycle_sim.cli.common import add_force_argument, verb_main


def _workers(text):
    """Argparse type: an integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not an integer') from None
    if value < 0:
        raise argparse.ArgumentTypeError(f'{text!r} is not >= 0')
    return value


def run(args):
    """Handler of the ``sweep`` verb (``args`` from :func:`add_parser`); returns 0 (130 after
    Ctrl-C, with the finished rows kept for ``--resume``)."""
    from bicycle_sim.sweep import load_spec, run_sweep
    from bicycle_sim.sweep.driver import check_output
    from bicycle_sim.sweep.output import parts_directory
    if args.scheduler and args.workers is not None:
        raise ValueError('--workers sets the size of the LocalCluster; with --scheduler the '
                         "cluster's own workers run the sweep")
    output = args.output or Path(args.spec).stem + '.parquet'
    if Path(output).resolve() == Path(args.spec).resolve():
        raise ValueError(f'{output} is the spec; it is never overwritten')
    check_output(output, args.resume, args.force)   # before any work
    spec = load_spec(args.spec)
    try:
        summary = run_sweep(spec, output, scheduler=args.scheduler, workers=args.workers,
                            resume=args.resume, force=args.force, progress=sys.stderr)
    except KeyboardInterrupt:
        print(f'\nbicycle_sim sweep: interrupted; the finished rows are kept in '
              f'{parts_directory(output)}: --resume continues the sweep', file=sys.stderr)
        return 130
    print(f'{summary["runs"]} runs in {summary["output"]}: {summary["computed"]} computed, '
          f'{summary["kept"]} kept, {summary["seconds"]:.1f} s')
    return 0


def add_parser(subparsers):
    """Register the ``sweep`` verb on an argparse subparsers object; return its parser."""
    sweep = subparsers.add_parser(
        'sweep', help='parameter and controller sweeps on Dask (one Parquet row per run)',
        description=__doc__.splitlines()[0])
    sweep.add_argument('spec', metavar='SPEC.yaml', help='the sweep spec (config/sweeps/ has '
                       'examples; README "Sweeps on Dask")')
    sweep.add_argument('--scheduler', default=None, metavar='ADDRESS',
                       help='a running Dask scheduler, e.g. tcp://host:8786 (default: a '
                       'LocalCluster on this machine)')
    sweep.add_argument('--workers', type=_workers, default=None, metavar='N',
                       help='worker processes of the LocalCluster (default: the CPU count); 0 '
                       'runs in this process without Dask')
    sweep.add_argument('--output', default=None, metavar='RESULTS.parquet',
                       help='results file (default: the name of the spec with .parquet, '
                       'in the working directory)')
    sweep.add_argument('--resume', action='store_true',
                       help='keep the rows of an existing output (or an interrupted sweep) of '
                       'the same spec and run only the missing runs')
    add_force_argument(sweep)
    sweep.set_defaults(func=run)
    return sweep


def main(argv=None):
    """Run ``bicycle_sim sweep`` with the arguments ``argv`` (after ``sweep``); return the
    status."""
    return verb_main('sweep', add_parser, argv)


if __name__ == '__main__':
    sys.exit(main())
