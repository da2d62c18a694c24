# Every person tracked in one camera frame, with who holds control (sk_tracking's own;
# the REP 155 list of ids is humans/bodies/tracked, hri IdsList).
std_msgs/Header header  # stamp of the frame; frame_id the camera frame
string operator_id      # who holds control ("" = nobody)
TrackedPerson[] people
