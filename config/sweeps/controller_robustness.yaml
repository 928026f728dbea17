# Robustness of the balance controller: 200 rides at random speeds, rider masses and initial
# roll rates, each hit by a sideways push (a roll torque pulse) of random strength.
# (bicycle_sim sweep config/sweeps/controller_robustness.yaml; README "Sweeps on Dask").
bicycle: benchmark
duration: 8.0
settle: {roll: 0.01, speed: 0.05}   # bands of settle_time_s [rad, m/s]
fixed:
  controller: balance
disturbances:
  - {topic: roll_torque, start: 2.0, duration: 0.2, magnitude: 0.0}
random:
  seed: 2026
  count: 200
  draw:
    speed: {uniform: [1.5, 8.0]}              # initial speed, also the target [m/s]
    mB: {normal: [85.0, 10.0]}                # rear body (frame and rider) mass [kg]
    initial_roll_rate: {uniform: [-1.0, 1.0]}  # [rad/s]
    pulse1_magnitude: {uniform: [-600.0, 600.0]}   # push [N m] for 0.2 s
