"""Draw docs/bicycles/critical_speeds.png and real_parts.png (the README's bicycle figures).

``.venv/bin/python docs/bicycles/draw.py``: the weave and capsize speeds and the self-stable
band of every shipped bicycle but benchmark_moore (the benchmark in another form)
(``bicycle_sim.dynamics.catalogue.plot_speeds``), and the real parts of the eigenvalues
against speed of a few (what ``bicycle_sim bicycles --plot`` draws). It prints the table.
"""

import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from bicycle_sim.dynamics import catalogue  # noqa: E402


def main():
    result = catalogue.catalogue()
    # benchmark_moore is benchmark in Moore's parameterisation: drawn once
    catalogue.plot_speeds(dict(result, bicycles=[entry for entry in result['bicycles']
                                                 if entry['name'] != 'benchmark_moore']),
                          HERE / 'critical_speeds.png')
    shown = {entry['name']: entry for entry in result['bicycles']}
    catalogue.plot(dict(result, bicycles=[shown[name] for name in catalogue.DEFAULT_PLOT]),
                   HERE / 'real_parts.png')
    print(catalogue.format_text(result))


if __name__ == '__main__':
    main()
