# MediaPipe landmarks of one camera frame.
#
# H_Key and Name keep the field names of the original UR10e project so its
# tools still read the message. The other fields say how to trust the numbers.
std_msgs/Header header
float64[] H_Key     # x,y,z,visibility for each landmark, parts in `parts` order
string Name         # class label while recording, "" otherwise
string[] parts      # e.g. right_hand, left_hand, pose (face when enabled)
bool[] present      # per part: false means its values are zeros, not a detection
uint32 width        # image size in pixels, for pixel-space rules
uint32 height
string operator_id  # operator publisher: track id of the person in control, "" = nobody (parts all absent while the operator is not found)
