# The benchmark bicycle of Meijaard, Papadopoulos, Ruina and Schwab (2007), "Linearized dynamics
# equations for the balance and steer of a bicycle: a benchmark and review", Proc. R. Soc. A
# 463:1955-1982, Table 1 (a bicycle with a rigid rider, body B, on its rear frame).
# bicycle: Benchmark (Meijaard et al. 2007; equal to the BicycleParameters data set's Benchmark)
# rider: rigid (the rigid rider of Meijaard et al. 2007, part of the rear body B)
#
# File format (read by bicycle_sim.dynamics.parameters.load_parameters):
#   parameterisation: 'benchmark' (Meijaard 2007 Table 1 names) or 'moore' (Moore 2012 names);
#   parameters: every parameter of that parameterisation exactly once, as a YAML number in SI
#     units (angles in radians; write exponents with a decimal point, 1.0e-3, or YAML reads a
#     string). No other keys; nothing has a default.
# Benchmark axes: origin at the rear wheel contact point in the upright reference
# configuration, x forward, y to the right, z down (so mass centre heights are negative).
# Inertias are tensor components about each body's mass centre in those axes; the wheels are
# symmetric (Izz = Ixx). The same bicycle in the Moore form is benchmark_moore.yaml.
parameterisation: benchmark
parameters:
  w: 1.02                   # wheelbase [m]
  c: 0.08                   # trail [m]
  lam: 0.3141592653589793   # steer axis tilt from the vertical, pi/10 (18 deg) [rad]
  g: 9.81                   # gravitational acceleration [m/s^2]
  # rear wheel R
  rR: 0.3                   # rear wheel radius [m]
  mR: 2.0                   # rear wheel mass [kg]
  IRxx: 0.0603              # rear wheel moment of inertia about a diameter (x and z) [kg m^2]
  IRyy: 0.12                # rear wheel moment of inertia about its axle (y) [kg m^2]
  # rear body and frame assembly B (frame and rider)
  xB: 0.3                   # rear body mass centre x coordinate [m]
  zB: -0.9                  # rear body mass centre z coordinate (above ground) [m]
  mB: 85.0                  # rear body mass [kg]
  IBxx: 9.2                 # rear body moment of inertia about its mass centre, x [kg m^2]
  IByy: 11.0                # rear body moment of inertia about its mass centre, y [kg m^2]
  IBzz: 2.8                 # rear body moment of inertia about its mass centre, z [kg m^2]
  IBxz: 2.4                 # rear body product of inertia x-z about its mass centre [kg m^2]
  # front handlebar and fork assembly H
  xH: 0.9                   # front assembly mass centre x coordinate [m]
  zH: -0.7                  # front assembly mass centre z coordinate (above ground) [m]
  mH: 4.0                   # front assembly mass [kg]
  IHxx: 0.05892             # front assembly moment of inertia about its mass centre, x [kg m^2]
  IHyy: 0.06                # front assembly moment of inertia about its mass centre, y [kg m^2]
  IHzz: 0.00708             # front assembly moment of inertia about its mass centre, z [kg m^2]
  IHxz: -0.00756            # front assembly product of inertia x-z about its mass centre [kg m^2]
  # front wheel F
  rF: 0.35                  # front wheel radius [m]
  mF: 3.0                   # front wheel mass [kg]
  IFxx: 0.1405              # front wheel moment of inertia about a diameter (x and z) [kg m^2]
  IFyy: 0.28                # front wheel moment of inertia about its axle (y) [kg m^2]
