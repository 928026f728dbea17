"""Parameter and controller sweeps: many headless runs on Dask, one Parquet row per run.

:func:`load_spec` reads and validates a sweep spec (:mod:`bicycle_sim.sweep.spec`),
:func:`expand` lists its runs, :func:`simulate_run` computes one (:mod:`bicycle_sim.sweep.run`:
the metrics and their definitions), :func:`run_sweep` runs them all on a Dask cluster or in
this process (:mod:`bicycle_sim.sweep.driver`) and :func:`read_results` reads the results
file back (:mod:`bicycle_sim.sweep.output`).  ``bicycle_sim sweep`` is the command line.
"""

from bicycle_sim.sweep.driver import run_sweep
from bicycle_sim.sweep.output import read_results
from bicycle_sim.sweep.run import OUTPUTS, simulate_run
from bicycle_sim.sweep.spec import expand, load_spec

__all__ = ['OUTPUTS', 'expand', 'load_spec', 'read_results', 'run_sweep', 'simulate_run']
