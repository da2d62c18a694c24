# Robot control for the Summit XL of the original project (parameters of robot_control.py).
# Speeds as the report published them; limits and ramps the report did not have.
cmd_vel_topics: [cmd_vel, /summit_xl_control/cmd_vel]
linear_speed_mps: 0.1          # GO / BACK (the report's slower variant: 0.05, see summit_xl_slow.yaml)
angular_speed_radps: 0.1       # LEFT (+, counter-clockwise, REP 103) / RIGHT (-)
max_linear_mps: 0.5
max_angular_radps: 1.0
max_linear_accel_mps2: 0.5
max_angular_accel_radps2: 1.0
timeout_s: 0.5                 # no gesture for this long: zero Twist
rate_hz: 20.0
stop_repeats: 3
