# The instrumented bicycle, harness set as Charlie and Luke rode it with rider Charlie: benchmark parameters
# bicycle: Rigidcl (the instrumented bicycle, harness set as Charlie and Luke rode it)
# rider: Charlie (Charlie), 78.745 kg, a rigid body in body B
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Rigidcl/RawData/RigidclMeasured.txt (sha256 e83b2dd3d86c31c5)
#   riders/Charlie/RawData/CharlieYeadonMeas.txt (sha256 708eba0b1c2ef39e)
#   riders/Charlie/RawData/CharlieRigidclYeadonCFG.txt (sha256 e2dbcd4043414ef0)
# method: bicycleparameters Bicycle('Rigidcl', forceRawCalc=True): the benchmark parameters of
#   Meijaard et al. (2007) from the raw measurements (geometry, masses, mass centres from the lines
#   of the hanging pendulum orientations, inertias from compound and torsional pendulum periods;
#   Moore, Hubbard, Kooijman, Schwab 2009; Moore 2012 ch. 2); rider: yeadon Human from
#   CharlieYeadonMeas.txt, seated by bicycleparameters rider.configure_rider per
#   CharlieRigidclYeadonCFG.txt (fsolve status 1, feet within < 1e-09 m and hands within < 1e-09 m
#   of the pedals and grips), added to body B by bicycle_sim.dynamics.measured.combine_rider
#   (bicycleparameters' combine_bike_rider agrees to < 1e-15 relative); out of the bicycle's plane,
#   so not in the benchmark form: yB < 1e-12 m, IBxy and IByz < 1e-11 kg m^2 in magnitude
# uncertainties: one standard deviation, in each value's comment, propagated by bicycleparameters
#   (the uncertainties package, linear, with correlations) from the measurement uncertainties in
#   the raw file; the Yeadon rider carries none
# generated: by tools/make_bicycles.py with bicycleparameters 1.5.2, yeadon 2.0.1, uncertainties
#   3.2.3; do not edit (a test regenerates it and requires the same text)
parameterisation: benchmark
parameters:
  w: 1.0637867768464286       # +/- 0.00017; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.05993991257153374      # +/- 0.00014; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.31748907849893154    # +/- 0.00032; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                     # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.3325280269779597      # +/- 9.2e-06; rear wheel radius [m]
  mR: 4.9                     # +/- 0.01; rear wheel mass [kg]
  IRxx: 0.07009638045670648   # +/- 0.00023; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.12934189355042697   # +/- 0.00059; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.3259031461876219      # +/- 0.00054; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -1.007342318096222      # +/- 0.00035; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 101.74213320000001      # +/- 0.01; rear body (frame and rider) mass [kg]
  IBxx: 15.43706203101575     # +/- 0.02; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 17.256908589516925    # +/- 0.024; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 3.9495972957407504    # +/- 0.0098; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: -0.6834345143464782   # +/- 0.015; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.8183964450619823      # +/- 0.0013; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.9858567313504905     # +/- 0.0016; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 5.4                     # +/- 0.014; front handlebar and fork assembly mass [kg]
  IHxx: 0.3438738496819576    # +/- 0.003; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.33992504317242833   # +/- 0.004; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.10310836331956127   # +/- 0.00071; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.09189991641956183  # +/- 0.0014; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.3355725613022099      # +/- 9.2e-06; front wheel radius [m]
  mF: 1.55                    # +/- 0.01; front wheel mass [kg]
  IFxx: 0.05244751283960626   # +/- 0.00017; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.09837205893238832   # +/- 0.00068; front wheel moment of inertia about its axle (y axis) [kg m^2]
