"""People as metric 3-D skeletons in the camera frame, from MediaPipe's world landmarks. No ROS.

MediaPipe gives two sets of landmarks. The image landmarks say where each joint is in the
picture; the world landmarks say, in metres, where it is relative to the person: the
pose's origin midway between the hips, a hand's near its centre, axes as the image's (x
to the right, y down, z away from the camera). The world landmarks give the skeleton's
shape, not its place: where the person stands is fitted here.

Placement. With the frame's pinhole camera (a :class:`sk_tracking.perception.camera_model.CameraModel`:
a calibration's fx, fy, cx, cy, or without one an ideal pinhole whose *full* input image
spans ``horizontal_fov_deg``; a crop shifts its principal point, see that module) the
translation T that carries the world skeleton into the camera's optical frame is the one
whose projection of every visible joint lands on its (undistorted) pixel:
u = fx (X + Tx) / (Z + Tz) + cx, and the same for v. That is linear in T, so T is a
weighted least-squares fit over the joints, weighted by MediaPipe's visibility. It is the
"how big does the person look" depth estimate (a 0.33 m shoulder span 100 px wide at
f = 554 px is 1.8 m away) done with every joint instead of two. The depth is only as
good as the focal length: a wrong ``horizontal_fov_deg`` (or the full image's field of view
taken for a crop's) scales every distance.

Holistic gives no world landmarks for the hands. Its hands are back-projected at the
depth of the pose's wrist (their image z, in units of the image width like x, gives the
depth within the hand) and moved so that the hand's wrist is the pose's wrist. The hands
solution gives world landmarks per hand; each hand is then placed like a body.

Frames. The points come out in one of two REP 103 conventions for the camera frame:

- ``optical`` (a frame named ``*_optical_frame``): z forward, x right, y down;
- ``body`` (the project's default frame ``camera``): x forward, y left, z up, so a person
  standing in front of a level camera stands upright in RViz.

``auto`` picks ``optical`` for a frame name ending in ``_optical_frame`` or ``_optical``
(REP 103's suffix), ``body`` otherwise. A person's own frame (ROS4HRI's ``body_<id>``) has
its origin midway between the hips and REP 103 body axes: x where the person faces,
y to the person's left, z from the hips towards the shoulders.

A mirrored (selfie) input is unmirrored here, so the skeleton is the person as a plain
camera would see them.
"""

import collections
import math
from typing import Optional

import numpy as np

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.perception.camera_model import CameraModel
from sk_tracking.perception.landmark_detector import Detection
from sk_tracking.perception.landmarks import Hand, Pose

CONVENTIONS = ('auto', 'body', 'optical')

#: Rows: the body frame's x, y, z in optical coordinates (x_b = z_o, y_b = -x_o, z_b = -y_o).
OPTICAL_TO_BODY = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])

#: Joints less visible than this (MediaPipe's pose visibility, 0..1) are neither fitted nor drawn.
MIN_VISIBILITY = 0.5
#: Fewer visible pose joints than this and the person is not placed (too little to fit).
MIN_FIT_JOINTS = 4
#: A fit nearer than this (metres, along the optical axis; a close-up hand can be 0.15 m) is not in front of the camera.
MIN_DEPTH_M = 0.05

#: The pose's wrist each hand hangs from.
HAND_WRISTS = {'right_hand': Pose.RIGHT_WRIST, 'left_hand': Pose.LEFT_WRIST}

PersonSkeleton = collections.namedtuple('PersonSkeleton', ['points', 'visible', 'root', 'rotation', 'depth_m'])
PersonSkeleton.__doc__ = """One person placed in the camera frame.

Attributes:
    points: dict part -> float64 array (n, 3), metres, in the camera frame's convention.
    visible: dict part -> bool array (n,): the joints worth drawing.
    root: (3,) midway between the hips, or None without a pose (hands only).
    rotation: 3x3 rotation whose columns are the person's x (facing), y (left), z (up) in
        the camera frame, or None without a pose.
    depth_m: the fitted distance of the root (or the first hand) along the optical axis.
"""


class SkeletonError(ConfigurationError):
    """A skeleton setting that cannot work; the message names the parameter."""


def resolve_convention(convention: str, frame_id: str) -> str:
    """'body' or 'optical' for a frame (see the module docstring for ``auto``).

    Raises:
        SkeletonError: on a convention not in :data:`CONVENTIONS`.
    """
    if convention not in CONVENTIONS:
        raise SkeletonError('parameter camera_convention must be one of %s, got %r'
                            % (', '.join(CONVENTIONS), convention))
    if convention != 'auto':
        return convention
    return 'optical' if frame_id.endswith('_optical_frame') or frame_id.endswith('_optical') else 'body'


def pinhole_camera(width: int, height: int, horizontal_fov_deg: float) -> CameraModel:
    """The ideal pinhole CameraModel of a ``width`` x ``height`` image spanning ``horizontal_fov_deg``."""
    return CameraModel.from_fov(width, height, horizontal_fov_deg)


def fit_translation(world_xyz: np.ndarray, pixels: np.ndarray, weights: np.ndarray,
                    camera: CameraModel) -> Optional[np.ndarray]:
    """The translation (optical frame, metres) that projects ``world_xyz`` onto ``pixels``.

    Args:
        world_xyz: (n, 3) points in metres, axes as the optical frame's.
        pixels: (n, 2) their pixels (u right, v down).
        weights: (n,) non-negative weights; rows with weight 0 do not count.
        camera: a CameraModel (its fx, fy, cx, cy; the pixels are taken as undistorted).

    Returns:
        (3,) array T, or None when fewer than 2 points count, the fit is degenerate or
        T lies nearer than :data:`MIN_DEPTH_M` (behind the camera included).
    """
    world_xyz = np.asarray(world_xyz, np.float64)
    pixels = np.asarray(pixels, np.float64)
    w = np.sqrt(np.clip(np.asarray(weights, np.float64), 0.0, None))
    use = (w > 0) & np.isfinite(world_xyz).all(axis=1) & np.isfinite(pixels).all(axis=1)
    if use.sum() < 2:
        return None
    x, y, z = world_xyz[use].T
    du, dv = pixels[use, 0] - camera.cx, pixels[use, 1] - camera.cy
    w = w[use]
    n = len(du)
    a = np.zeros((2 * n, 3))
    b = np.empty(2 * n)
    # (u - cx)(Z + Tz) = f (X + Tx)  ->  f Tx - (u - cx) Tz = (u - cx) Z - f X; likewise for v.
    a[:n, 0] = camera.fx
    a[:n, 2] = -du
    b[:n] = du * z - camera.fx * x
    a[n:, 1] = camera.fy
    a[n:, 2] = -dv
    b[n:] = dv * z - camera.fy * y
    ww = np.concatenate([w, w])
    solution, _, rank, _ = np.linalg.lstsq(a * ww[:, None], b * ww, rcond=None)
    if rank < 3 or not np.isfinite(solution).all() or solution[2] < MIN_DEPTH_M:
        return None
    return solution


def body_rotation(pose_world: np.ndarray) -> np.ndarray:
    """The person's axes (columns x facing, y left, z up) in optical coordinates.

    From the world pose: y along right hip -> left hip, z along hips -> shoulders made
    perpendicular to y, x = y cross z. Facing a camera, x points at it. Falls back to
    "upright, facing the camera" when hips or torso are degenerate.
    """
    hip_l, hip_r = pose_world[Pose.LEFT_HIP, :3], pose_world[Pose.RIGHT_HIP, :3]
    shoulders = (pose_world[Pose.LEFT_SHOULDER, :3] + pose_world[Pose.RIGHT_SHOULDER, :3]) / 2.0
    y = hip_l - hip_r
    up = shoulders - (hip_l + hip_r) / 2.0
    facing_camera = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
    if np.linalg.norm(y) < 1e-6 or np.linalg.norm(up) < 1e-6:
        return facing_camera
    y = y / np.linalg.norm(y)
    z = up - np.dot(up, y) * y
    if np.linalg.norm(z) < 1e-6:
        return facing_camera
    z = z / np.linalg.norm(z)
    x = np.cross(y, z)
    return np.column_stack([x, y, z])


def quaternion_xyzw(rotation: np.ndarray) -> np.ndarray:
    """A unit quaternion (x, y, z, w) for a 3x3 rotation matrix."""
    m = np.asarray(rotation, np.float64)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4.0]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [s / 4.0, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, s / 4.0, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4.0, (m[1, 0] - m[0, 1]) / s]
    unit = np.array(q)
    return unit / np.linalg.norm(unit)


class SkeletonBuilder:
    """Turns a Detection into a :class:`PersonSkeleton` in the camera frame.

    Args:
        horizontal_fov_deg: the horizontal field of view of the detection's image, degrees in
            (0, 180), used when :meth:`build` is given no camera model.
        convention: 'body' or 'optical' (resolve 'auto' first, see :func:`resolve_convention`).
        mirrored: the images are mirrored selfie views (the skeleton is unmirrored).
        min_visibility: pose joints below this visibility are neither fitted nor drawn.

    Raises:
        SkeletonError: on a convention other than 'body' or 'optical'.
        sk_tracking.perception.camera_model.CameraModelError: on a bad field of view.
    """

    def __init__(self, horizontal_fov_deg: float = 60.0, convention: str = 'body', mirrored: bool = False,
                 min_visibility: float = MIN_VISIBILITY) -> None:
        if convention not in ('body', 'optical'):
            raise SkeletonError("convention must be 'body' or 'optical', got %r" % (convention,))
        CameraModel.from_fov(640, 480, horizontal_fov_deg)  # refuses a bad field of view now
        self.horizontal_fov_deg = horizontal_fov_deg
        self.convention = convention
        self.mirrored = bool(mirrored)
        self.min_visibility = min_visibility

    def build(self, detection: Detection, camera: Optional[CameraModel] = None) -> Optional[PersonSkeleton]:
        """The person of ``detection`` in the camera frame, or None when nobody can be placed.

        Parts without world landmarks and not attachable to a pose (a hand without a pose
        and without world landmarks) are left out.

        Args:
            detection: a landmark_detector.Detection.
            camera: the CameraModel of the detection's image (its crop's, see
                ``camera_model.FrameIntrinsics``); None: the field of view on this image.
        """
        world = detection.world_landmarks or {}
        if camera is None:
            camera = pinhole_camera(detection.width, detection.height, self.horizontal_fov_deg)
        size = np.array([detection.width, detection.height], np.float64)
        points, visible = {}, {}
        root = rotation = depth = None
        pose, pose_world = detection.landmarks.get('pose'), world.get('pose')
        if pose is not None and pose_world is not None:
            pixels, shape = self._unmirror(pose, pose_world, size, camera)
            vis = pose[:, 3] >= self.min_visibility
            if vis.sum() >= MIN_FIT_JOINTS:
                t = fit_translation(shape, pixels, np.where(vis, pose[:, 3], 0.0), camera)
                if t is not None:
                    points['pose'] = shape + t
                    visible['pose'] = vis
                    root, rotation, depth = t, body_rotation(shape), float(t[2])
        for side in ('right_hand', 'left_hand'):
            hand = detection.landmarks.get(side)
            if hand is None:
                continue
            if world.get(side) is not None:
                pixels, shape = self._unmirror(hand, world[side], size, camera)
                t = fit_translation(shape, pixels, np.ones(len(hand)), camera)
                if t is None:
                    continue
                placed = shape + t
            elif 'pose' in points:
                placed = self._hang_from_wrist(hand, points['pose'][HAND_WRISTS[side]], camera, size)
            else:
                continue
            points[side] = placed
            visible[side] = np.ones(len(hand), bool)
            if depth is None:
                depth = float(placed[Hand.WRIST, 2])
        if not points:
            return None
        if self.convention == 'body':
            points = {part: pts @ OPTICAL_TO_BODY.T for part, pts in points.items()}
            if root is not None:
                root, rotation = OPTICAL_TO_BODY @ root, OPTICAL_TO_BODY @ rotation
        return PersonSkeleton(points, visible, root, rotation, depth)

    def _unmirror(self, image_lms, world_lms, size, camera):
        """(undistorted pixels (n, 2), world xyz (n, 3)) with a mirrored view turned back."""
        pixels = image_lms[:, :2] * size
        shape = np.array(world_lms[:, :3], np.float64)
        if self.mirrored:
            pixels[:, 0] = size[0] - pixels[:, 0]
            shape[:, 0] = -shape[:, 0]
        return camera.undistort(pixels), shape

    def _hang_from_wrist(self, hand, wrist_xyz, camera, size):
        """A Holistic hand back-projected at its wrist's depth, its wrist moved onto ``wrist_xyz``."""
        pixels = hand[:, :2] * size
        if self.mirrored:
            pixels[:, 0] = size[0] - pixels[:, 0]
        u, v = camera.undistort(pixels).T
        # Hand z: depth relative to the wrist, in units of the image width (as x); to metres at the wrist.
        depth = wrist_xyz[2] + (hand[:, 2] - hand[Hand.WRIST, 2]) * size[0] * wrist_xyz[2] / camera.fx
        depth = np.maximum(depth, MIN_DEPTH_M)
        placed = np.column_stack([(u - camera.cx) * depth / camera.fx, (v - camera.cy) * depth / camera.fy, depth])
        return placed - placed[Hand.WRIST] + wrist_xyz
