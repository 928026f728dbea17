"""What every verb of the ``bicycle_sim`` command shares: argument types and error handling."""

import argparse
import math
import os
import pathlib
import re
import sys

from bicycle_sim.errors import BicycleSimError


def finite_float(text):
    """Argparse type: a finite real number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{text!r} is not finite')
    return value


def positive_float(text):
    """Argparse type: a finite number > 0."""
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f'{text!r} is not > 0')
    return value


def bounded_float(low, high, unit=''):
    """Argparse type factory: a finite number in [low, high] (the message names the range)."""
    def parse(text):
        value = finite_float(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f'{text!r} is not in [{low:g}, {high:g}]{unit}')
        return value
    return parse


def add_force_argument(parser):
    """``--force``: overwrite existing output files (see :func:`check_output`)."""
    parser.add_argument('--force', action='store_true',
                        help='overwrite existing output files (never the input files)')


def _same_file(path, other):
    try:
        return os.path.samefile(path, other)
    except OSError:   # one of them does not exist (or cannot be looked at)
        return os.path.realpath(path) == os.path.realpath(other)


def check_output(path, force=False, inputs=()):
    """Check, before any work, that the output file ``path`` may be written.

    Raises ValueError naming the path when it is one of ``inputs`` (the files the command
    reads are never overwritten, not even with ``force``), a directory, in a directory that
    does not exist, or an existing regular file and not ``force``.  Devices (``/dev/null``)
    are fine.
    """
    for other in inputs:
        if other is not None and _same_file(path, other):
            raise ValueError(f'{path} is an input of this command; it is never overwritten')
    target = pathlib.Path(path)
    if target.is_dir():
        raise ValueError(f'{path} is a directory')
    if not target.parent.is_dir():
        raise ValueError(f'directory does not exist: {target.parent}')
    if target.is_file() and not force:
        raise ValueError(f'{path} exists; use --force to overwrite it')


def check_output_directory(directory, names, force=False, inputs=()):
    """:func:`check_output` for the files ``names`` in ``directory`` (created if missing)."""
    if os.path.lexists(directory) and not os.path.isdir(directory):
        raise ValueError(f'{directory} exists and is not a directory')
    if os.path.isdir(directory):
        for name in names:
            check_output(os.path.join(directory, name), force, inputs)


def add_bicycle_argument(parser):
    """``--bicycle NAME|FILE`` (like the node setting), with ``--parameters`` as an alias."""
    parser.add_argument('--bicycle', '--parameters', dest='bicycle', default=None,
                        metavar='NAME|FILE',
                        help='a shipped bicycle (bicycle_sim bicycles lists them) or a '
                        'parameter file (default: the benchmark bicycle)')


def json_ready(obj):
    """``obj`` with non-finite floats as None and NumPy values as Python ones (for JSON)."""
    if isinstance(obj, dict):
        return {str(key): json_ready(value) for key, value in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(value) for value in obj]
    if hasattr(obj, 'tolist') and not isinstance(obj, (str, bytes)):   # NumPy arrays, scalars
        return json_ready(obj.tolist())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def json_text(obj, indent=2):
    """Strict JSON text of ``obj`` (what ``--json`` prints): ``null`` for NaN and infinities,
    never the ``NaN``/``Infinity`` that are not JSON."""
    import json
    return json.dumps(json_ready(obj), indent=indent, allow_nan=False)


#: What a verb reports as ``error: ...`` with exit status 2 instead of a traceback.
EXPECTED_ERRORS = (BicycleSimError, ValueError, FileNotFoundError)


def run_verb(command, func, args):
    """Run a verb's handler; print an expected error as one line and return 2."""
    try:
        return func(args)
    except EXPECTED_ERRORS as exc:
        print(f'bicycle_sim {command}: error: {exc}', file=sys.stderr)
        return 2
    except BrokenPipeError:   # the reader of stdout left (`bicycle_sim eig | head`): quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # (Python docs)
        return 1
    except OSError as exc:   # a file the verb reads or writes, not converted where it is used
        where = f'{exc.filename}: ' if exc.filename else ''
        print(f'bicycle_sim {command}: error: {where}{exc.strerror or exc}', file=sys.stderr)
        return 2


def figure_path(path):
    """Argparse type for --plot: a .png, .pdf or .svg file (the suffix is the format) in an
    existing directory."""
    if not str(path).lower().endswith(('.png', '.pdf', '.svg')):
        raise argparse.ArgumentTypeError(f'{path!r} does not end in .png, .pdf or .svg (the '
                                         'format of the figure)')
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise argparse.ArgumentTypeError(f'directory {directory!r} of {path!r} does not exist')
    return path


png_path = figure_path   # its name before PDF and SVG


def speeds_argument(parser, default, searched):
    """``--speeds START:STOP:STEP`` [m/s], the same in every verb (negative speeds: ridden
    backwards); ``searched``: what the verb does with them."""
    from bicycle_sim.dynamics.stability import speed_range

    def parse(text):
        try:
            return speed_range(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    parser.add_argument('--speeds', type=parse, default=default, metavar='START:STOP:STEP',
                        help=f'speeds [m/s] from START to STOP by STEP, as in every verb '
                        f'(negative: ridden backwards; |speed| <= 1000) ({default}); {searched}')


_MARKUP = re.compile(r':(?:func|class|meth|mod|data|attr):`~?([^`]*)`|``([^`]*)``|`([^`]*)`')


def plain(text):
    """``text`` without reStructuredText markup (for --help): ``x`` and :func:`x` -> x."""
    if text is None or text is argparse.SUPPRESS:
        return text
    return _MARKUP.sub(lambda m: next(g for g in m.groups() if g is not None), text)


def plain_help(parser):
    """Strip the markup from a parser's description and every argument's help."""
    parser.description = plain(parser.description)
    for action in parser._actions:
        action.help = plain(action.help)
    return parser


_NEGATIVE_VALUE = re.compile(r'^-(\d|\.\d)')


def attach_negative_values(argv):
    """``argv`` with ``--option -5:5:1`` joined into ``--option=-5:5:1``: argparse takes a
    value that starts with '-' and is not a plain decimal (``-5:5:1``, ``-1e-3``) for an
    option, so negative speed ranges and exponents would otherwise need the '='."""
    out = []
    for arg in argv:
        if (out and out[-1].startswith('--') and '=' not in out[-1]
                and _NEGATIVE_VALUE.match(arg)):
            out[-1] = f'{out[-1]}={arg}'
        else:
            out.append(arg)
    return out


def reject_unknown(parser, extras):
    """Exit through ``parser.error`` (the verb's usage, status 2) naming the unknown
    arguments ``extras``, with a "did you mean" for a misspelt option."""
    import difflib
    options = [s for action in parser._actions for s in action.option_strings
               if s.startswith('--')]
    hints = []
    for extra in extras:
        name = extra.split('=', 1)[0]
        if name.startswith('-'):
            close = difflib.get_close_matches(name, options, n=1, cutoff=0.6)
            if close:
                hints.append(f'{name}: did you mean {close[0]}?')
    parser.error(f'unrecognized arguments: {" ".join(extras)}'
                 + (f' ({"; ".join(hints)})' if hints else ''))


def report(args, result, module):
    """Write ``module.plot(result, args.plot)`` if --plot was given, then print the result as
    JSON (--json) or as ``module.format_text(result)`` (the eig and stability-map verbs)."""
    if args.plot:
        module.plot(result, args.plot)
    if args.json:
        print(json_text(result, indent=None))
    else:
        print(module.format_text(result))
        if args.plot:
            print(f'plot written to {args.plot}')


def parse_verb_arguments(parser, verbs, argv):
    """Parse ``argv`` with the command's ``parser`` whose verb parsers are ``verbs`` (name ->
    parser): negative values attached (:func:`attach_negative_values`), markup stripped from
    the help, an unknown argument reported with the verb's usage and a suggestion."""
    for sub in verbs.values():
        plain_help(sub)
    args, extras = parser.parse_known_args(attach_negative_values(argv))
    if extras:
        reject_unknown(verbs.get(getattr(args, 'command', None), parser), extras)
    return args


def verb_main(verb, add_parser, argv=None):
    """Run one verb as ``bicycle_sim VERB ARGV...`` would, with the parser that ``add_parser``
    registers (the verb modules' ``main``); return the exit status."""
    parser = argparse.ArgumentParser(prog='bicycle_sim')
    sub = parser.add_subparsers(dest='command', required=True)
    add_parser(sub)
    args = parse_verb_arguments(parser, sub.choices,
                                [verb] + list(sys.argv[1:] if argv is None else argv))
    return run_verb(verb, args.func, args)
