# A body's 2D keypoints in the full camera image (REP 155 / ROS4HRI shape, as
# hri_msgs/Skeleton2D): 18 points in the OpenPose COCO order below, built from
# MediaPipe's 33 pose landmarks (NECK is the midpoint of the shoulders). LEFT and RIGHT
# are the person's own sides.
std_msgs/Header header  # stamp and frame of the camera image

uint8 NOSE = 0
uint8 NECK = 1
uint8 RIGHT_SHOULDER = 2
uint8 RIGHT_ELBOW = 3
uint8 RIGHT_WRIST = 4
uint8 LEFT_SHOULDER = 5
uint8 LEFT_ELBOW = 6
uint8 LEFT_WRIST = 7
uint8 RIGHT_HIP = 8
uint8 RIGHT_KNEE = 9
uint8 RIGHT_ANKLE = 10
uint8 LEFT_HIP = 11
uint8 LEFT_KNEE = 12
uint8 LEFT_ANKLE = 13
uint8 LEFT_EYE = 14
uint8 RIGHT_EYE = 15
uint8 LEFT_EAR = 16
uint8 RIGHT_EAR = 17

NormalizedPointOfInterest2D[] skeleton  # 18 points, indexed by the constants above
