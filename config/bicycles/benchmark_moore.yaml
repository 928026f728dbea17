# The benchmark bicycle of Meijaard et al. (2007), Table 1, in the parameterisation of Moore
# (2012), "Human Control of a Bicycle", PhD dissertation, UC Davis: the values of the PyDy
# Carvallo-Whipple example (converted as dtk.bicycle.benchmark_to_moore does, front frame mass
# centre measured from the front wheel centre). Same bicycle as benchmark.yaml.
# bicycle: Benchmark (Meijaard et al. 2007, in Moore's parameterisation)
# rider: rigid (the rigid rider of Meijaard et al. 2007, part of the rear frame C)
#
# File format (read by bicycle_sim.dynamics.parameters.load_parameters):
#   parameterisation: 'benchmark' (Meijaard 2007 Table 1 names) or 'moore' (Moore 2012 names);
#   parameters: every parameter of that parameterisation exactly once, as a YAML number in SI
#     units (write exponents with a decimal point, 1.0e-3, or YAML reads a string). No other
#     keys; nothing has a default.
# Moore axes (z down): rear frame C has c2 along the rear axle (right), c3 parallel to the
# steer axis (down) and c1 = c2 x c3 (forward, perpendicular to the steer axis); front frame E
# is C rotated by the steer angle about c3, so e3 lies along the steer axis. Rear frame C
# carries the rider; D is the rear wheel, E the fork and handlebar, F the front wheel. Inertias
# are about each body's mass centre; the wheels are symmetric (id33 = id11, if33 = if11).
parameterisation: moore
parameters:
  rf: 0.35                    # front wheel radius [m]
  rr: 0.3                     # rear wheel radius [m]
  d1: 0.9534570696121849      # perpendicular distance, steer axis to rear wheel centre [m]
  d2: 0.2676445084476887      # distance between the wheel offsets along the steer axis [m]
  d3: 0.03207142672761929     # perpendicular distance, steer axis to front wheel centre [m]
  l1: 0.4707271515135145      # rear wheel centre to rear frame mass centre, along c1 [m]
  l2: -0.47792881146460797    # rear wheel centre to rear frame mass centre, along c3 [m]
  l3: -0.00597083392418685    # front wheel centre to front frame mass centre, along e1 [m]
  l4: -0.3699518200282974     # front wheel centre to front frame mass centre, along e3 [m]
  mc: 85.0                    # rear frame mass (frame and rider) [kg]
  md: 2.0                     # rear wheel mass [kg]
  me: 4.0                     # front frame mass (fork and handlebar) [kg]
  mf: 3.0                     # front wheel mass [kg]
  ic11: 7.178169776497895     # rear frame moment of inertia, c1 axis [kg m^2]
  ic22: 11.0                  # rear frame moment of inertia, c2 axis [kg m^2]
  ic33: 4.821830223502103     # rear frame moment of inertia, c3 axis [kg m^2]
  ic31: 3.8225535938357873    # rear frame product of inertia c3-c1 [kg m^2]
  id11: 0.0603                # rear wheel moment of inertia about a diameter (c1, c3) [kg m^2]
  id22: 0.12                  # rear wheel moment of inertia about its axle (c2) [kg m^2]
  ie11: 0.05841337700152972   # front frame moment of inertia, e1 axis [kg m^2]
  ie22: 0.06                  # front frame moment of inertia, e2 axis [kg m^2]
  ie33: 0.007586622998470264  # front frame moment of inertia, e3 axis [kg m^2]
  ie31: 0.009119225261946298  # front frame product of inertia e3-e1 [kg m^2]
  if11: 0.1405                # front wheel moment of inertia about a diameter (e1, e3) [kg m^2]
  if22: 0.28                  # front wheel moment of inertia about its axle (e2) [kg m^2]
  g: 9.81                     # gravitational acceleration [m/s^2]
