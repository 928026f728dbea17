# Batavus Stratos Deluxe with rider Jason: benchmark parameters
# bicycle: Stratos (Batavus Stratos Deluxe)
# rider: Jason (Jason K. Moore), 83.5 kg, a rigid body in body B
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Stratos/RawData/StratosMeasured.txt (sha256 58fa4b57456cc8a7)
#   riders/Jason/RawData/JasonYeadonMeas.txt (sha256 b368373f03c6dba2)
#   riders/Jason/RawData/JasonStratosYeadonCFG.txt (sha256 4989ab010b9de649)
# method: bicycleparameters Bicycle('Stratos', forceRawCalc=True): the benchmark parameters of
#   Meijaard et al. (2007) from the raw measurements (geometry, masses, mass centres from the lines
#   of the hanging pendulum orientations, inertias from compound and torsional pendulum periods;
#   Moore, Hubbard, Kooijman, Schwab 2009; Moore 2012 ch. 2); rider: yeadon Human from
#   JasonYeadonMeas.txt, seated by bicycleparameters rider.configure_rider per
#   JasonStratosYeadonCFG.txt (fsolve status 4, feet within 1.1e-05 m and hands within 8.1e-03 m of
#   the pedals and grips, not converged: "The iteration is not making good progress, as measured by
#   the improvement from the last five Jacobian evaluations.", so the hands are placed that far
#   from the grips (the arms cannot reach them exactly)), added to body B by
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
  w: 1.037                     # +/- 0.002; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.05626998711805831       # +/- 0.0016; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.29496064358704177     # +/- 0.0035; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                      # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.338477091115578        # +/- 0.00011; rear wheel radius [m]
  mR: 3.96                     # +/- 0.02; rear wheel mass [kg]
  IRxx: 0.09387109992870839    # +/- 0.00038; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.1542264480253569     # +/- 0.0011; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.4532514900332094       # +/- 0.00026; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.9802599447438913      # +/- 0.00024; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 90.71999999999998        # +/- 0.02; rear body (frame and rider) mass [kg]
  IBxx: 11.675626079474961     # +/- 0.02; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 12.626370214154672     # +/- 0.022; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 3.0965795962588194     # +/- 0.0063; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: 0.4735468448408506     # +/- 0.012; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.9106573267080197       # +/- 0.0037; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.7302812158759062      # +/- 0.0024; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 3.04                     # +/- 0.02; front handlebar and fork assembly mass [kg]
  IHxx: 0.17684141949871102    # +/- 0.00082; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.14362051582791002    # +/- 0.0025; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.044632358231408514   # +/- 0.00031; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.027331980252591023  # +/- 0.00058; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.340003929196009        # +/- 0.00012; front wheel radius [m]
  mF: 3.334                    # +/- 0.02; front wheel mass [kg]
  IFxx: 0.09156382237275022    # +/- 0.00037; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.15678445500719673    # +/- 0.0011; front wheel moment of inertia about its axle (y axis) [kg m^2]
