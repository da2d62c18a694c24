"""What moves: robot control with its limits and watchdog, pan-tilt PID, rc-car and
drone commands. Builds on sk_tracking.rules and sk_tracking.learning."""
