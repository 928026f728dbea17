# Batavus Crescendo Deluxe: benchmark parameters, without a rider
# bicycle: Crescendo (Batavus Crescendo Deluxe)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Crescendo/RawData/CrescendoMeasured.txt (sha256 ffd039124c07e98d)
# method: bicycleparameters Bicycle('Crescendo', forceRawCalc=True): the benchmark parameters of
#   Meijaard et al. (2007) from the raw measurements (geometry, masses, mass centres from the lines
#   of the hanging pendulum orientations, inertias from compound and torsional pendulum periods;
#   Moore, Hubbard, Kooijman, Schwab 2009; Moore 2012 ch. 2)
# uncertainties: one standard deviation, in each value's comment, propagated by bicycleparameters
#   (the uncertainties package, linear, with correlations) from the measurement uncertainties in
#   the raw file
# generated: by tools/make_bicycles.py with bicycleparameters 1.5.2, yeadon 2.0.1, uncertainties
#   3.2.3; do not edit (a test regenerates it and requires the same text)
parameterisation: benchmark
parameters:
  w: 1.101                    # +/- 0.002; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.08329125721382692      # +/- 0.0017; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.3665191429188092     # +/- 0.0035; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                     # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.3399549584442884      # +/- 0.00012; rear wheel radius [m]
  mR: 3.96                    # +/- 0.02; rear wheel mass [kg]
  IRxx: 0.09664556971046573   # +/- 0.00039; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.14377691974397572   # +/- 0.0011; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.3120738335223913      # +/- 0.0028; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.5258547516981588     # +/- 0.0034; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 9.18                    # +/- 0.02; rear body (frame and rider) mass [kg]
  IBxx: 0.49973328544904994   # +/- 0.0022; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 1.11746960046437      # +/- 0.0035; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 0.7392717022697003    # +/- 0.0031; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: -0.01484075057322587  # +/- 0.0011; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.9065695612507221      # +/- 0.005; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.8028350045908182     # +/- 0.0025; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 4.57                    # +/- 0.02; front handlebar and fork assembly mass [kg]
  IHxx: 0.3840330428002852    # +/- 0.0017; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.3631424618876513    # +/- 0.0041; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.16635744285916015   # +/- 0.0013; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.07779860894085243  # +/- 0.0011; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.34255040828547934     # +/- 0.00012; front wheel radius [m]
  mF: 3.545                   # +/- 0.02; front wheel mass [kg]
  IFxx: 0.09540286627729053   # +/- 0.00039; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.16562345994163608   # +/- 0.0012; front wheel moment of inertia about its axle (y axis) [kg m^2]
