"""Draw docs/eig_benchmark.png: the benchmark bicycle's eigenvalues against speed.

Meijaard et al. (2007) Fig. 3 through the command, ``bicycle_sim eig --speeds 0:10:0.01
--plot docs/eig_benchmark.png``.  Usage: ``python docs/eig_figure.py [OUT]`` (default
docs/eig_benchmark.png; .png at 200 dpi, .pdf or .svg).
"""

import pathlib
import sys

from bicycle_sim.cli import eig

OUT = pathlib.Path(__file__).resolve().parent / 'eig_benchmark.png'


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = argv[0] if argv else str(OUT)
    return eig.main(['--speeds', '0:10:0.01', '--plot', out, '--force'])


if __name__ == '__main__':
    sys.exit(main())
