# Batavus Browser with its instrumentation: benchmark parameters, without a rider
# bicycle: Browserins (Batavus Browser with its instrumentation)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Browserins/RawData/BrowserinsMeasured.txt (sha256 b5109b96bf989e0b)
# method: bicycleparameters Bicycle('Browserins', forceRawCalc=True): the benchmark parameters of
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
  w: 1.121                    # +/- 0.002; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.0681671329297956       # +/- 0.0017; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.3996803987067016     # +/- 0.0035; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                     # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.3407752185356082      # +/- 0.00012; rear wheel radius [m]
  mR: 3.11                    # +/- 0.02; rear wheel mass [kg]
  IRxx: 0.09041143163230705   # +/- 0.00037; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.15239125076716586   # +/- 0.0011; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.21719466252876474     # +/- 0.0026; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.6223136293431694     # +/- 0.0029; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 14.71                   # +/- 0.02; rear body (frame and rider) mass [kg]
  IBxx: 1.0450830781746312    # +/- 0.005; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 2.4030260656053084    # +/- 0.0068; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 1.8500928412113573    # +/- 0.0077; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: -0.1125762161562257   # +/- 0.0034; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.8669496402465259      # +/- 0.0038; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.7472569858002478     # +/- 0.0026; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 3.22                    # +/- 0.02; front handlebar and fork assembly mass [kg]
  IHxx: 0.25335539588002987   # +/- 0.0013; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.24582790803623056   # +/- 0.003; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.09556863434733212   # +/- 0.00074; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.07202172632930028  # +/- 0.00079; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.34255040828547934     # +/- 0.00012; front wheel radius [m]
  mF: 2.02                    # +/- 0.02; front wheel mass [kg]
  IFxx: 0.08838268707959397   # +/- 0.00036; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.14922120733614125   # +/- 0.0015; front wheel moment of inertia about its axle (y axis) [kg m^2]
