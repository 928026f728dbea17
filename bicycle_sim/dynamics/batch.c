/* batch: to be written (see bicycle_sim/dynamics/codegen.py RUNTIME_SOURCES). */
