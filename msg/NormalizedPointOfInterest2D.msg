# One keypoint in an image (REP 155 / ROS4HRI shape, as hri_msgs/NormalizedPointOfInterest2D).
float32 x  # column / image width, 0..1 (0 = left edge of the full image)
float32 y  # row / image height, 0..1 (0 = top edge)
float32 c  # confidence 0..1 (MediaPipe's visibility; 0 for a keypoint not found)
