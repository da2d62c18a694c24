# The ids currently tracked (REP 155 / ROS4HRI shape, as hri_msgs/IdsList), e.g. the
# bodies on /humans/bodies/tracked. sk_tracking's own copy: hri_msgs is not packaged here.
std_msgs/Header header  # stamp of the camera frame the list is for
string[] ids            # one per tracked body, unique across restarts of the publisher
