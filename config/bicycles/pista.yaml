# Bianchi Pista, a track bicycle: benchmark parameters, without a rider
# bicycle: Pista (Bianchi Pista, a track bicycle)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Pista/RawData/PistaMeasured.txt (sha256 7b83b2ca2b08222f)
# method: bicycleparameters Bicycle('Pista', forceRawCalc=True): the benchmark parameters of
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
  w: 0.989                      # +/- 0.002; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.06173001132625481        # +/- 0.0016; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.275762021815104        # +/- 0.0035; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                       # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.3320881569714605        # +/- 0.00011; rear wheel radius [m]
  mR: 1.38                      # +/- 0.02; rear wheel mass [kg]
  IRxx: 0.0552268228142539      # +/- 0.00022; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.07640348902419412     # +/- 0.0011; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.3829637826735908        # +/- 0.017; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.47679850714637545      # +/- 0.0074; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 4.49                      # +/- 0.02; rear body (frame and rider) mass [kg]
  IBxx: 0.2899685292911922      # +/- 0.0016; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 0.4758170942736938      # +/- 0.0093; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 0.24941801429517407     # +/- 0.0012; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: 0.05023175836367533     # +/- 0.001; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.9063213132984633        # +/- 0.0045; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.7323763567719973       # +/- 0.0023; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 2.27                      # +/- 0.02; front handlebar and fork assembly mass [kg]
  IHxx: 0.0979884309287712      # +/- 0.0004; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.0691907586692862      # +/- 0.0021; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.03961073774310279     # +/- 0.00017; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.0044082846786066745  # +/- 0.00029; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.33383886134547136       # +/- 0.00011; front wheel radius [m]
  mF: 1.58                      # +/- 0.02; front wheel mass [kg]
  IFxx: 0.05534764189516635     # +/- 0.00023; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.1061852877852335      # +/- 0.0014; front wheel moment of inertia about its axle (y axis) [kg m^2]
