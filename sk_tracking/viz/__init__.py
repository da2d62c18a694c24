"""What the viewers (RViz, rviz/sk_tracking.rviz) are fed beside the robots' own topics.

Plain Python, no rospy: :class:`~sk_tracking.viz.trail.PathTrail` turns odometry into the
base's bounded path (the ``odom_path`` node); :mod:`sk_tracking.viz.frames` reads a fixed
frame such as ``odom -> camera`` (the ``static_frame`` node).
"""
