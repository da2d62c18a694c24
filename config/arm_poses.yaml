# Arm poses -> joint targets of a 6-joint arm (the arm manual's targets, in degrees).
# Published as trajectory_msgs/JointTrajectory on arm/command, in radians.
# Joint names are those of pybullet_data's xarm/xarm6_robot.urdf, which the simulator loads.
joint_names: [joint1, joint2, joint3, joint4, joint5, joint6]
# Limits of xarm6_robot.urdf (degrees); a target outside them is refused at start-up.
joint_limits_deg:
  - [-360.0, 360.0]
  - [-118.0, 120.0]
  - [-225.0, 11.0]
  - [-360.0, 360.0]
  - [-97.0, 180.0]
  - [-360.0, 360.0]
# Where the arm rests, and returns to after hold_s.
reset: [0.0, 0.0, 0.0, 0.0, 0.0, -45.0]
# Seconds the arm stays at a pose's target before it goes back to reset.
hold_s: 3.0
# Seconds the trajectory point takes to reach its target.
move_s: 1.5
# Consecutive frames a pose must be seen before the arm moves.
hold_frames: 3
# Pose names as sk_tracking.rules.body.ArmPoseRules gives them; NORMAL is the rest pose.
poses:
  RIGHT_UP: [90.0, 80.0, 0.0, -90.0, -90.0, -45.0]
  LEFT_UP: [-90.0, 80.0, 0.0, -90.0, 90.0, -45.0]
  ALL_HANDS_UP: [0.0, 0.0, 0.0, 80.0, 0.0, -45.0]
  TRIANGLE: [0.0, 90.0, -120.0, 50.0, 0.0, -45.0]
  AKIMBO: [0.0, 90.0, -120.0, -20.0, 0.0, -45.0]
