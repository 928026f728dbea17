# The Silver bicycle of the data set: benchmark parameters, without a rider
# bicycle: Silver (the Silver bicycle of the data set)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Silver/Parameters/SilverBenchmark.txt (sha256 22ec4e5e631586b3)
# method: the published benchmark parameters, read by bicycleparameters Bicycle('Silver') (its
#   RawData/SilverMeasured.txt holds only the seat and handlebar geometry, no pendulum
#   measurements)
# uncertainties: none given (the data set gives +/- 0.0 for every value)
# generated: by tools/make_bicycles.py with bicycleparameters 1.5.2, yeadon 2.0.1, uncertainties
#   3.2.3; do not edit (a test regenerates it and requires the same text)
parameterisation: benchmark
parameters:
  w: 1.01           # wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.19           # trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.366519143  # steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81           # gravitational acceleration [m/s^2]
  rR: 0.35          # rear wheel radius [m]
  mR: 2.56          # rear wheel mass [kg]
  IRxx: 0.078       # rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.156       # rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.32          # rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.627        # rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 12.06         # rear body (frame and rider) mass [kg]
  IBxx: 0.8155      # rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 1.2         # rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 1.0825      # rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: 0.0327      # rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.907         # front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.8          # front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 2.54          # front handlebar and fork assembly mass [kg]
  IHxx: 0.086       # front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.1         # front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.0169      # front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.0311     # front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.3485        # front wheel radius [m]
  mF: 2.05          # front wheel mass [kg]
  IFxx: 0.081       # front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.162       # front wheel moment of inertia about its axle (y axis) [kg m^2]
