# The balance-assist electric bicycle, version 1 with rider Jason: benchmark parameters
# bicycle: Balanceassistv1 (the balance-assist electric bicycle, version 1)
# rider: Jason (Jason K. Moore), 83.5 kg, a rigid body in body B
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Balanceassistv1/RawData/Balanceassistv1Measured.txt (sha256 c3e087d612f039ee)
#   riders/Jason/RawData/JasonYeadonMeas.txt (sha256 b368373f03c6dba2)
#   riders/Jason/RawData/JasonBalanceassistv1YeadonCFG.txt (sha256 f79b59458eebb868)
# method: bicycleparameters Bicycle('Balanceassistv1', forceRawCalc=True): the benchmark parameters
#   of Meijaard et al. (2007) from the raw measurements (geometry, masses, mass centres from the
#   lines of the hanging pendulum orientations, inertias from compound and torsional pendulum
#   periods; Moore, Hubbard, Kooijman, Schwab 2009; Moore 2012 ch. 2); rider: yeadon Human from
#   JasonYeadonMeas.txt, seated by bicycleparameters rider.configure_rider per
#   JasonBalanceassistv1YeadonCFG.txt (fsolve status 1, feet within < 1e-09 m and hands within <
#   1e-09 m of the pedals and grips), added to body B by
#   bicycle_sim.dynamics.measured.combine_rider (bicycleparameters' combine_bike_rider agrees to <
#   1e-15 relative); out of the bicycle's plane, so not in the benchmark form: yB < 1e-12 m, IBxy
#   and IByz < 1e-11 kg m^2 in magnitude
# uncertainties: one standard deviation, in each value's comment, propagated by bicycleparameters
#   (the uncertainties package, linear, with correlations) from the measurement uncertainties in
#   the raw file; the Yeadon rider carries none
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
  xB: 0.37430384487162016      # +/- 0.0025; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -1.009365940238417       # +/- 0.0032; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 106.00000000000001       # +/- 0.01; rear body (frame and rider) mass [kg]
  IBxx: 19.663439474356068     # +/- 0.34; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 22.67542809114369      # +/- 0.36; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 5.001000644019923      # +/- 0.1; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: -3.5176015925879804    # +/- 0.16; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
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
