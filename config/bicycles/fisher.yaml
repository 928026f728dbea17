# Gary Fisher mountain bicycle: benchmark parameters, without a rider
# bicycle: Fisher (Gary Fisher mountain bicycle)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Fisher/RawData/FisherMeasured.txt (sha256 c86db22656c34c83)
# method: bicycleparameters Bicycle('Fisher', forceRawCalc=True): the benchmark parameters of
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
  w: 1.07                      # +/- 0.002; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.07235129587682057       # +/- 0.0016; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.3298672286269284      # +/- 0.0035; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                      # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.33863624605866993      # +/- 0.00011; rear wheel radius [m]
  mR: 1.94                     # +/- 0.02; rear wheel mass [kg]
  IRxx: 0.06302208047532455    # +/- 0.00026; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.1008315631316323     # +/- 0.0011; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.367006269531638        # +/- 0.0025; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.4990350321005716      # +/- 0.003; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 4.48                     # +/- 0.02; rear body (frame and rider) mass [kg]
  IBxx: 0.2825238432278481     # +/- 0.0013; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 0.46971406975302943    # +/- 0.0028; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 0.26773647796052513    # +/- 0.0012; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: 0.0559047839186465     # +/- 0.00032; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.9597296310206316       # +/- 0.0063; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.7191946933011967      # +/- 0.0035; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 2.52                     # +/- 0.02; front handlebar and fork assembly mass [kg]
  IHxx: 0.1146532552311935     # +/- 0.00097; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.09999903768095664    # +/- 0.0037; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.02264906325496986    # +/- 0.00059; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.018241919692386782  # +/- 0.0012; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.33017829765435774      # +/- 0.00011; front wheel radius [m]
  mF: 1.5                      # +/- 0.02; front wheel mass [kg]
  IFxx: 0.06314422592715027    # +/- 0.00026; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.10622392504921951    # +/- 0.0014; front wheel moment of inertia about its axle (y axis) [kg m^2]
