"""Thin ROS glue: message conversion, parameter lookup and image topics (imports rospy)."""
