"""Synthetic pose landmarks for unit tests: a stick figure facing the camera."""

import numpy as np

from sk_tracking.perception.landmarks import Pose

W, H = 640, 480


def figure(left_wrist=(380, 300), right_wrist=(260, 300), left_elbow=None, right_elbow=None,
           left_knee=(345, 360), right_knee=(295, 360), shift=(0, 0), visibility=1.0):
    """(33, 4) normalised landmarks of a standing person; pixel positions can be overridden."""
    px = {p: (320, 120) for p in Pose}
    px.update({
        Pose.NOSE: (320, 80),
        Pose.LEFT_SHOULDER: (360, 140), Pose.RIGHT_SHOULDER: (280, 140),
        Pose.LEFT_HIP: (345, 260), Pose.RIGHT_HIP: (295, 260),
        Pose.LEFT_KNEE: left_knee, Pose.RIGHT_KNEE: right_knee,
        Pose.LEFT_ANKLE: (345, 460), Pose.RIGHT_ANKLE: (295, 460),
        Pose.LEFT_WRIST: left_wrist, Pose.RIGHT_WRIST: right_wrist,
    })
    px[Pose.LEFT_ELBOW] = left_elbow or tuple((np.add(px[Pose.LEFT_SHOULDER], left_wrist)) / 2)
    px[Pose.RIGHT_ELBOW] = right_elbow or tuple((np.add(px[Pose.RIGHT_SHOULDER], right_wrist)) / 2)
    arr = np.zeros((len(Pose), 4))
    for p, (x, y) in px.items():
        arr[p] = ((x + shift[0]) / W, (y + shift[1]) / H, 0.0, visibility)
    return arr
