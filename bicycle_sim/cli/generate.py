"""``bicycle_sim generate``: derive, generate and compile the model code cache."""

import time


def add_parser(subparsers):
    """Register the verb."""
    parser = subparsers.add_parser('generate',
                                   help='derive, generate and compile the model code cache')
    parser.set_defaults(func=run)
    return parser


def run(args):
    """Build the cache; print where it is."""
    from bicycle_sim.dynamics import codegen
    start = time.perf_counter()
    directory, lib = codegen.generate(verbose=True)
    print(f'model code cache ready in {time.perf_counter() - start:.1f} s: {directory}')
    if lib is None:
        print('no C compiler found: only the pure-NumPy model is available')
    else:
        print(f'compiled library: {lib}')
    return 0
