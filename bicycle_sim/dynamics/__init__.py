"""The model: names, bicycle parameters, the derivation, generated code, the simulator.

Depends on nothing else in bicycle_sim but :mod:`bicycle_sim.errors`.
"""
