"""Names for landmark indices, so that no rule says ``8`` where it means a fingertip.

The numbering is MediaPipe's (hand: 21 points, pose: 33 points). These enums are our
own copies so that the ROS-free library can name landmarks without importing
mediapipe (which takes a second to load); a unit test checks that they agree.
"""

import enum


class Hand(enum.IntEnum):
    """The 21 hand landmarks."""
    WRIST = 0
    THUMB_CMC = 1
    THUMB_MCP = 2
    THUMB_IP = 3
    THUMB_TIP = 4
    INDEX_FINGER_MCP = 5
    INDEX_FINGER_PIP = 6
    INDEX_FINGER_DIP = 7
    INDEX_FINGER_TIP = 8
    MIDDLE_FINGER_MCP = 9
    MIDDLE_FINGER_PIP = 10
    MIDDLE_FINGER_DIP = 11
    MIDDLE_FINGER_TIP = 12
    RING_FINGER_MCP = 13
    RING_FINGER_PIP = 14
    RING_FINGER_DIP = 15
    RING_FINGER_TIP = 16
    PINKY_MCP = 17
    PINKY_PIP = 18
    PINKY_DIP = 19
    PINKY_TIP = 20


class Pose(enum.IntEnum):
    """The 33 body landmarks. LEFT/RIGHT are the person's own sides."""
    NOSE = 0
    LEFT_EYE_INNER = 1
    LEFT_EYE = 2
    LEFT_EYE_OUTER = 3
    RIGHT_EYE_INNER = 4
    RIGHT_EYE = 5
    RIGHT_EYE_OUTER = 6
    LEFT_EAR = 7
    RIGHT_EAR = 8
    MOUTH_LEFT = 9
    MOUTH_RIGHT = 10
    LEFT_SHOULDER = 11
    RIGHT_SHOULDER = 12
    LEFT_ELBOW = 13
    RIGHT_ELBOW = 14
    LEFT_WRIST = 15
    RIGHT_WRIST = 16
    LEFT_PINKY = 17
    RIGHT_PINKY = 18
    LEFT_INDEX = 19
    RIGHT_INDEX = 20
    LEFT_THUMB = 21
    RIGHT_THUMB = 22
    LEFT_HIP = 23
    RIGHT_HIP = 24
    LEFT_KNEE = 25
    RIGHT_KNEE = 26
    LEFT_ANKLE = 27
    RIGHT_ANKLE = 28
    LEFT_HEEL = 29
    RIGHT_HEEL = 30
    LEFT_FOOT_INDEX = 31
    RIGHT_FOOT_INDEX = 32


#: Per finger, its joints from the knuckle out (used by the finger rules).
FINGERS = {
    'thumb': (Hand.THUMB_CMC, Hand.THUMB_MCP, Hand.THUMB_IP, Hand.THUMB_TIP),
    'index': (Hand.INDEX_FINGER_MCP, Hand.INDEX_FINGER_PIP, Hand.INDEX_FINGER_DIP, Hand.INDEX_FINGER_TIP),
    'middle': (Hand.MIDDLE_FINGER_MCP, Hand.MIDDLE_FINGER_PIP, Hand.MIDDLE_FINGER_DIP, Hand.MIDDLE_FINGER_TIP),
    'ring': (Hand.RING_FINGER_MCP, Hand.RING_FINGER_PIP, Hand.RING_FINGER_DIP, Hand.RING_FINGER_TIP),
    'pinky': (Hand.PINKY_MCP, Hand.PINKY_PIP, Hand.PINKY_DIP, Hand.PINKY_TIP),
}
