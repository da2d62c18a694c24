# Every person tracked in one camera frame (a /humans/bodies/tracked-style list).
std_msgs/Header header  # stamp of the frame; frame_id the camera frame
string operator_id      # who holds control ("" = nobody)
TrackedPerson[] people
