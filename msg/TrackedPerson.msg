# One person tracked by the operator publisher (sk_tracking's own, for its own consumers;
# REP 155 tools read humans/bodies/tracked and humans/bodies/<id>/roi instead).
string id                         # body id, as on humans/bodies/tracked ("<5 letters><n>")
sensor_msgs/RegionOfInterest body # body region in pixels of the full image (the crop MediaPipe runs on)
sensor_msgs/RegionOfInterest face # the detected (or, out of view, last known) face in pixels
float32 confidence                # face detector score, 0..1
bool visible                      # detected in this frame (false: briefly out of view, track kept)
bool is_operator                  # holds control of the robot
time first_seen                   # when the track began (ROS time; video time in a replay)
float32 claim_progress            # 0..1 of the claim gesture's required hold
