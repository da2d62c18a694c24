# cmd_vel_mux.test: two inputs, a Bool lock between them and the fall alarm above both.
inputs:
  - {name: low, topic: low/cmd_vel, priority: 10, timeout_s: 0.5}
  - {name: high, topic: high/cmd_vel, priority: 20, timeout_s: 0.5}
locks:
  - {name: stop, topic: stop, kind: bool, priority: 15}
  - {name: fall_alarm, topic: alarm, kind: alarm, priority: 255}
