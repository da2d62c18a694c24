"""sk_tracking: gesture and body-pose control of ROS robots from a camera.

The library is ROS-free: everything that computes from numbers lives here and is
tested with plain pytest. ``sk_tracking.ros`` holds the thin glue that imports rospy.
"""

import pkgutil

# Run from a checkout, this directory shadows the catkin devel space's sk_tracking, which
# holds the generated messages (sk_tracking.msg): extend the package over both.
__path__ = pkgutil.extend_path(__path__, __name__)

__version__ = '0.1.0'
