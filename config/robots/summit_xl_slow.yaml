# The report's slower variant: 0.05 m/s forward and back; otherwise as summit_xl.yaml.
cmd_vel_topics: [cmd_vel, /summit_xl_control/cmd_vel]
linear_speed_mps: 0.05
angular_speed_radps: 0.1
max_linear_mps: 0.5
max_angular_radps: 1.0
max_linear_accel_mps2: 0.5
max_angular_accel_radps2: 1.0
timeout_s: 0.5
rate_hz: 20.0
stop_repeats: 3
