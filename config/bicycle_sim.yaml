# Default parameters of the bicycle_sim node (ROS 2 parameter file format).
#   ros2 run bicycle_sim bicycle_sim_node --ros-args --params-file config/bicycle_sim.yaml
# Every value here equals the node's built-in default (test/test_node.py checks it); the
# parameter descriptions (ros2 param describe /bicycle_sim <name>) give units and ranges.
# Initial conditions use REP-103 signs: x forward, y left, z up; roll about x (positive leans
# right), steer about the steer axis pointing up (positive steers left), yaw about z up.
/**/bicycle_sim:
  ros__parameters:
    rate_hz: 1000                  # integration rate [Hz] (read-only)
    publish_rate_hz: 100.0         # publication rate [Hz]; rate_hz / publish_rate_hz integer
    real_time_factor: 1.0          # simulation s per wall-clock s; 0 = as fast as possible
    bicycle: benchmark             # parameter file path, or a name in share/bicycle_sim/config/bicycles (read-only)
    initial_speed: 4.6             # [m/s]
    initial_roll: 0.0              # [rad]
    initial_roll_rate: 0.5         # [rad/s]
    initial_steer: 0.0             # [rad]
    initial_steer_rate: 0.0        # [rad/s]
    initial_yaw: 0.0               # [rad]
    initial_x: 0.0                 # [m]
    initial_y: 0.0                 # [m]
    command_timeout: 0.5           # [s] of simulation time; 0 = never
    max_roll_torque: 200.0         # [N m]
    max_rear_wheel_torque: 100.0   # [N m]
    max_steer_torque: 20.0         # [N m]
    fall_angle: 0.7853981633974483 # [rad] (pi/4)
    steer_limit: 1.4               # [rad]; |steer| beyond is a fall (constraints singular at pi/2)
    on_fall: stop                  # stop | reset
    publish_clock: true            # publish /clock (read-only)
    frame_id: odom                 # (read-only)
    base_frame_id: base_link       # (read-only) the rear frame at the rear wheel centre
    frame_prefix: ''               # prefix of every frame id, e.g. 'bike1/' (read-only)
    foxglove_port: 0               # Foxglove WebSocket server port; 0 = off (read-only)
    foxglove_address: 127.0.0.1    # address it listens on (read-only)
    record: ''                     # MCAP file (*.mcap) or directory for <timestamp>.mcap; '' = off (read-only)
    duration: 0.0                  # stop after this much simulated time [s]; 0 = run forever (read-only)
    lockstep: false                # with real_time_factor 0: wait for the controller's answers (read-only)
    lockstep_timeout: 1.0          # [s] of wall time a lockstep wait lasts at most
    start_paused: false            # start paused until the pause service resumes it (read-only)
    # Simulated sensors (README "Simulated sensors"; sources of the defaults in
    # bicycle_sim/sensors/devices.py): imu and sensors/joint_states when sensors is true.
    sensors: false                 # publish imu and sensors/joint_states (read-only)
    sensor_seed: 0                 # seed of the sensor noise (read-only)
    imu_rate_hz: 200.0             # [Hz]; rate_hz / imu_rate_hz integer
    imu_latency: 0.002             # [s], whole steps
    imu_x: 0.3                     # [m] from the rear wheel centre, base_link axes
    imu_y: 0.0                     # [m]
    imu_z: 0.5                     # [m]
    imu_gyro_noise_density: 8.7e-05      # [rad/s/sqrt(Hz)] (0.005 deg/s/sqrt(Hz))
    imu_gyro_bias: 0.001                 # [rad/s]
    imu_gyro_bias_random_walk: 2.0e-05   # [rad/s^2/sqrt(Hz)]
    imu_gyro_resolution: 0.00027         # [rad/s]
    imu_accel_noise_density: 0.00098     # [m/s^2/sqrt(Hz)] (100 ug/sqrt(Hz))
    imu_accel_bias: 0.02                 # [m/s^2]
    imu_accel_bias_random_walk: 0.0002   # [m/s^3/sqrt(Hz)]
    imu_accel_resolution: 0.0024         # [m/s^2]
    encoder_rate_hz: 100.0         # [Hz]; rate_hz / encoder_rate_hz integer
    encoder_latency: 0.001         # [s], whole steps
    encoder_wheel_counts: 4096     # [counts/rev]; 0 = exact
    encoder_steer_counts: 4096     # [counts/rev]; 0 = exact
    encoder_velocity: true         # velocities from successive positions
