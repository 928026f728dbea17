# The instrumented bicycle, harness set as Charlie and Luke rode it: benchmark parameters, without a rider
# bicycle: Rigidcl (the instrumented bicycle, harness set as Charlie and Luke rode it)
# rider: none (the bicycle alone: body B is the rear frame)
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Rigidcl/RawData/RigidclMeasured.txt (sha256 e83b2dd3d86c31c5)
# method: bicycleparameters Bicycle('Rigidcl', forceRawCalc=True): the benchmark parameters of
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
  w: 1.0637867768464286       # +/- 0.00017; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.05993991257153374      # +/- 0.00014; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.31748907849893154    # +/- 0.00032; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                     # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.3325280269779597      # +/- 9.2e-06; rear wheel radius [m]
  mR: 4.9                     # +/- 0.01; rear wheel mass [kg]
  IRxx: 0.07009638045670648   # +/- 0.00023; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.12934189355042697   # +/- 0.00059; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.3185260623301261      # +/- 0.0024; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.7311363842472501     # +/- 0.0015; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 22.9971332              # +/- 0.01; rear body (frame and rider) mass [kg]
  IBxx: 2.3707448772364046    # +/- 0.0082; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 4.173070575451809     # +/- 0.012; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 1.9006891230774379    # +/- 0.0096; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: 0.5305830258335449    # +/- 0.0019; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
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
