# One person tracked by the operator publisher (one id per body, as ROS4HRI's REP 155).
string id             # track id, stable while the person stays in view ("b1", "b2", ...)
uint32 x_offset       # body region in pixels of the camera image (the crop MediaPipe runs on)
uint32 y_offset
uint32 width
uint32 height
uint32 face_x_offset  # the detected face in pixels
uint32 face_y_offset
uint32 face_width
uint32 face_height
float32 confidence    # face detector score, 0..1
bool visible          # detected in this frame (false: briefly out of view, track kept)
bool is_operator      # holds control of the robot
float64 seen_s        # seconds since first seen
float32 claim_progress  # 0..1 of the claim gesture's required hold
