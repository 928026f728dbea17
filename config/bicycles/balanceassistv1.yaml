# The balance-assist electric bicycle, version 1: benchmark parameters, without a rider
# bicycle: Balanceassistv1 (the balance-assist electric bicycle, version 1)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Balanceassistv1/RawData/Balanceassistv1Measured.txt (sha256 c3e087d612f039ee)
# method: bicycleparameters Bicycle('Balanceassistv1', forceRawCalc=True): the benchmark parameters
#   of Meijaard et al. (2007) from the raw measurements (geometry, masses, mass centres from the
#   lines of the hanging pendulum orientations, inertias from compound and torsional pendulum
#   periods; Moore, Hubbard, Kooijman, Schwab 2009; Moore 2012 ch. 2)
# uncertainties: one standard deviation, in each value's comment, propagated by bicycleparameters
#   (the uncertainties package, linear, with correlations) from the measurement uncertainties in
#   the raw file
# generated: by tools/make_bicycles.py with bicycleparameters 1.5.2, yeadon 2.0.1, uncertainties
#   3.2.3; do not edit (a test regenerates it and requires the same text)
parameterisation: benchmark
parameters:
  w: 1.1132722200610523        # +/- 0.0077; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.041754825960194364      # +/- 0.01; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.25453392722979173     # +/- 0.026; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.80665                   # +/- 0; gravitational acceleration [m/s^2]
  rR: 0.3489472127289805       # +/- 0.00014; rear wheel radius [m]
  mR: 4.085                    # +/- 0.01; rear wheel mass [kg]
  IRxx: 0.10227402063146704    # +/- 0.00056; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.188650224204159      # +/- 0.00073; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.5191964830280268       # +/- 0.012; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.5212573173045935      # +/- 0.015; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 22.5                     # +/- 0.01; rear body (frame and rider) mass [kg]
  IBxx: 1.1198294073097574     # +/- 0.018; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 3.1605715358789173     # +/- 0.078; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 2.119013566627578      # +/- 0.03; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: 0.04677946293356294    # +/- 0.028; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.9208250036668604       # +/- 0.016; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.8600415661998936      # +/- 0.0057; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 4.3                      # +/- 0.01; front handlebar and fork assembly mass [kg]
  IHxx: 0.29844912984370775    # +/- 0.0031; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.25662584619513296    # +/- 0.0056; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.0565633176260929     # +/- 0.0033; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.038264547425744116  # +/- 0.0066; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.3523093609017968       # +/- 0.00014; front wheel radius [m]
  mF: 2.235                    # +/- 0.01; front wheel mass [kg]
  IFxx: 0.09953289704359351    # +/- 0.00054; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.1901563876296875     # +/- 0.00085; front wheel moment of inertia about its axle (y axis) [kg m^2]
