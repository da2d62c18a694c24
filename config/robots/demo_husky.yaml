# Robot control for the main job's simulated Husky: brisk speeds so that a few seconds of
# gestures move the base visibly.
cmd_vel_topics: [cmd_vel]
linear_speed_mps: 0.5
angular_speed_radps: 1.5
max_linear_mps: 1.0
max_angular_radps: 2.0
max_linear_accel_mps2: 2.0
max_angular_accel_radps2: 6.0
timeout_s: 0.5
rate_hz: 20.0
stop_repeats: 3
