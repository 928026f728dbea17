# A child's bicycle with a flywheel in its front wheel with rider Child: benchmark parameters
# bicycle: Gyro (a child's bicycle with a flywheel in its front wheel)
# rider: Child (a five-year-old: Charlie's measurements scaled by 1.016/1.758
#   (riders/Child/RawData/convert.py)), 18.96 kg, a rigid body in body B
# source: moorepants/BicycleParameters data/, commit e061bc9 of 2026-03-05, BSD 2-clause licence
#   (Copyright (c) 2011-2025, BicycleParameters Authors)
# files: bicycles/Gyro/RawData/GyroMeasured.txt (sha256 521e54f24419ad55)
#   riders/Child/RawData/ChildYeadonMeas.txt (sha256 4a76458466a1bc91)
#   riders/Child/RawData/ChildGyroYeadonCFG.txt (sha256 e2dbcd4043414ef0)
# method: bicycleparameters Bicycle('Gyro', forceRawCalc=True): the benchmark parameters of
#   Meijaard et al. (2007) from the raw measurements (geometry, masses, mass centres from the lines
#   of the hanging pendulum orientations, inertias from compound and torsional pendulum periods;
#   Moore, Hubbard, Kooijman, Schwab 2009; Moore 2012 ch. 2); the flywheel D in the front wheel (mD
#   2.4494 kg, IDxx 0.00534375 kg m^2, IDyy 0.00859468 kg m^2) is not part of the Carvallo-Whipple
#   model and not in this file (bicycleparameters' linear model ignores it as well): this is the
#   bicycle without its flywheel, mF being the front wheel weighed without it; rider: yeadon Human
#   from ChildYeadonMeas.txt, seated by bicycleparameters rider.configure_rider per
#   ChildGyroYeadonCFG.txt (fsolve status 1, feet within < 1e-09 m and hands within < 1e-09 m of
#   the pedals and grips), added to body B by bicycle_sim.dynamics.measured.combine_rider
#   (bicycleparameters' combine_bike_rider agrees to < 1e-15 relative); out of the bicycle's plane,
#   so not in the benchmark form: yB < 1e-12 m, IBxy and IByz < 7e-13 kg m^2 in magnitude
# uncertainties: one standard deviation, in each value's comment, propagated by bicycleparameters
#   (the uncertainties package, linear, with correlations) from the measurement uncertainties in
#   the raw file; the Yeadon rider carries none
# generated: by tools/make_bicycles.py with bicycleparameters 1.5.2, yeadon 2.0.1, uncertainties
#   3.2.3; do not edit (a test regenerates it and requires the same text)
parameterisation: benchmark
parameters:
  w: 0.5460545814474809       # +/- 8.1e-05; wheelbase, horizontal distance between the wheel contact points [m]
  c: 0.04445211876300659      # +/- 0.00016; trail, horizontal distance from the front contact point back to where the steer axis meets the ground (positive when the contact point is behind it) [m]
  lam: 0.2931997759467162     # +/- 0.001; steer axis tilt, angle of the steer axis from the vertical (pi/2 minus the head angle), in (-pi/2, pi/2) [rad]
  g: 9.81                     # +/- 0.01; gravitational acceleration [m/s^2]
  rR: 0.1500679276080973      # +/- 4.9e-06; rear wheel radius [m]
  mR: 1.54221406              # +/- 0.01; rear wheel mass [kg]
  IRxx: 0.007244357217298404  # +/- 1.6e-05; rear wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IRyy: 0.010210525072587205  # +/- 7.7e-05; rear wheel moment of inertia about its axle (y axis) [kg m^2]
  xB: 0.21563191537688317     # +/- 0.00018; rear body (frame and rider) mass centre, x coordinate from the rear contact point [m]
  zB: -0.5144123963257243     # +/- 0.00016; rear body (frame and rider) mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mB: 21.999068880000003      # +/- 0.01; rear body (frame and rider) mass [kg]
  IBxx: 0.8999331581764558    # +/- 0.0013; rear body moment of inertia about its mass centre, x axis [kg m^2]
  IByy: 0.9288768312812912    # +/- 0.0017; rear body moment of inertia about its mass centre, y axis [kg m^2]
  IBzz: 0.21712599178012795   # +/- 0.00015; rear body moment of inertia about its mass centre, z axis [kg m^2]
  IBxz: -0.10661448363189999  # +/- 0.00099; rear body product of inertia x-z (tensor component) about its mass centre [kg m^2]
  xH: 0.47565100753149353     # +/- 0.00091; front handlebar and fork assembly mass centre, x coordinate from the rear contact point [m]
  zH: -0.4471270366772895     # +/- 0.0012; front handlebar and fork assembly mass centre, z coordinate from the rear contact point (negative: above the ground) [m]
  mH: 1.36077711              # +/- 0.01; front handlebar and fork assembly mass [kg]
  IHxx: 0.04843657003983129   # +/- 0.00018; front handlebar and fork moment of inertia about its mass centre, x axis [kg m^2]
  IHyy: 0.04390034532844411   # +/- 0.00048; front handlebar and fork moment of inertia about its mass centre, y axis [kg m^2]
  IHzz: 0.01468543537633612   # +/- 5.1e-05; front handlebar and fork moment of inertia about its mass centre, z axis [kg m^2]
  IHxz: -0.01013574144220395  # +/- 8.2e-05; front handlebar and fork product of inertia x-z (tensor component) about its mass centre [kg m^2]
  rF: 0.14724078915615466     # +/- 4.9e-06; front wheel radius [m]
  mF: 1.40613635              # +/- 0.01; front wheel mass [kg]
  IFxx: 0.008524882109981124  # +/- 1.8e-05; front wheel moment of inertia about its centre, about a diameter (x and z axes) [kg m^2]
  IFyy: 0.013452246535965072  # +/- 0.0001; front wheel moment of inertia about its axle (y axis) [kg m^2]
