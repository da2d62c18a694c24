# cmd_vel_mux (scripts/cmd_vel_mux.py): which demo drives the base (launch/two_demos_one_base.launch).
# Each input is a geometry_msgs/Twist topic; the fresh input with the highest priority (0-255)
# drives, and an input silent for its timeout_s (at most 2 s) is ignored. A held lock forces
# zero for every input at or below its priority. Every input silent: zero (stop_repeats
# times), then nothing. Relative topics resolve in the mux's namespace.
inputs:
  - name: gestures          # robot control (gestures), remapped from cmd_vel by the launch file
    topic: gestures/cmd_vel
    priority: 100
    timeout_s: 0.5          # robot control repeats at 20 Hz while the base moves
  - name: fall_sway         # fall detection's sway while the person is down (20 Hz)
    topic: fall/cmd_vel
    priority: 200
    timeout_s: 0.5
locks:
  - name: fall_alarm        # sk_tracking/Alarm (active = held): while someone is down, gestures
    topic: alarm            # cannot drive; the sway (200) is above the lock and still does
    kind: alarm
    priority: 150
    # no timeout_s: the alarm is latched and sent on change only, so its last state holds
