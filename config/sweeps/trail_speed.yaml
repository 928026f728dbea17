# Stability map of the uncontrolled benchmark bicycle over trail and speed
# (bicycle_sim sweep config/sweeps/trail_speed.yaml; README "Sweeps on Dask", where
# docs/sweep/sweep_figure.py draws the map). Each run starts upright at the given speed with a
# roll rate of 0.5 rad/s and rides 10 s with no torque: it falls (|roll| beyond 45 degrees or
# |steer| beyond 1.4 rad) or not. 10 trails x 19 speeds = 190 runs.
bicycle: benchmark
duration: 10.0
fixed:
  initial_roll_rate: 0.5
grid:
  c: [-0.02, 0.0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.14, 0.16]   # trail [m]
  speed: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 8.5, 9.0,
          9.5, 10.0]   # [m/s]
