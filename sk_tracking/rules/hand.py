"""Rule-based hand gestures from the 21 hand landmarks (no learning, no rospy).

Two rule sets, both chosen so that the answer depends on the hand's shape, not on how it
is turned to the camera:

- :class:`AngleRules` (the ROS 2 robot manual's finger-angle rules, ``--rules hand``):
  per finger, the angle between two vectors of that finger (:func:`finger_angles`). The
  manual took it in 2-D, on the image; here it is taken in 3-D (:func:`to_points`: x, y
  and MediaPipe's depth z in one scale), because a 2-D angle changes when the hand turns
  out of the image plane: a thumb lying along a fist seen side-on projects as straight,
  and the fist was read as the thumb-straight ``hand_heart``. The angle between two 3-D
  vectors does not change when both rotate together, in the image plane or out of it.
  On a hand facing the camera the depths differ little, so the manual's thresholds keep
  their meaning (measured on the shared photos: straight fingers and thumbs within 4
  degrees of the 2-D angles; curled fingers up to ~30 degrees less bent, still far past
  the bent threshold).
- :class:`ExtensionRules` (the drone report's "tip beyond PIP, thumb tip beyond MCP"
  rules, ``--rules drone``): the report compared image y coordinates, which gave false
  gestures on a rotated hand. Here every point is first expressed in a hand frame built
  in 3-D whose "up" axis runs from the wrist to the middle-finger MCP and whose "side"
  axis runs across the knuckles towards the index (:func:`hand_frame`), so "above" means
  "further along the hand", whatever the hand's tilt or turn (in 2-D the thumb of an open
  hand turned 70 degrees side-on no longer reached past its MCP).

Inputs are (21, k>=2) arrays of normalised x, y (MediaPipe's) and, from k >= 3, z; the
image size turns them into pixels so that a non-square image does not distort angles.
A (21, 2) array has no depth: its angles and hand frame are the 2-D ones.

Why the image landmarks' z and not the Hands solution's world landmarks (metres): Holistic
messages carry only the former, and on the shared open-palm photo the world landmarks bend
every straight finger by 35-60 degrees.
"""

import collections

import numpy as np

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.perception.landmarks import FINGERS, Hand

#: Finger names in the order angles and states are reported.
FINGER_NAMES = ('thumb', 'index', 'middle', 'ring', 'pinky')

#: Gesture name for "no rule matched".
NO_GESTURE = 'none'

HandGesture = collections.namedtuple('HandGesture', ['gesture', 'angles_deg', 'confidence'])
HandGesture.__doc__ = """Result of classifying one hand.

Attributes:
    gesture: gesture name, or :data:`NO_GESTURE`.
    angles_deg: five finger bend angles in degrees (thumb..pinky), see :func:`finger_angles`.
    confidence: 1.0 when a rule matched, 0.0 otherwise (rules are not probabilistic).
"""


class HandRuleError(ConfigurationError):
    """Raised on landmarks of the wrong shape or a bad rule parameter."""


def _checked(hand):
    arr = np.asarray(hand, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[0] != len(Hand) or arr.shape[1] < 2:
        raise HandRuleError('a hand needs shape (21, >=2), got %s' % (arr.shape,))
    if not np.isfinite(arr[:, :min(3, arr.shape[1])]).all():
        raise HandRuleError('hand landmarks contain non-finite values')
    return arr


def to_pixels(hand, width=1, height=1):
    """The hand's x, y in pixels (the image's view; :func:`to_points` adds the depth).

    Args:
        hand: array-like (21, k>=2) of normalised x, y (further columns ignored).
        width, height: image size in pixels (1, 1 keeps normalised units).

    Raises:
        HandRuleError: if ``hand`` is not (21, k>=2) or not finite.
    """
    return _checked(hand)[:, :2] * np.array([float(width), float(height)])


def to_points(hand, width=1, height=1):
    """The hand in 3-D, every axis in pixels: x * width, y * height, z * width.

    MediaPipe's hand z is the depth relative to the wrist (smaller is nearer the camera)
    "in roughly the same scale as x" (its Hands documentation), and x is normalised by
    the image width: z * width is therefore in the pixels of x.

    Args:
        hand: array-like (21, k>=2) of normalised x, y and, when k >= 3, z (further
            columns ignored). Without a z column every depth is 0.
        width, height: image size in pixels (1, 1 keeps normalised units).

    Returns:
        (21, 3) float array.

    Raises:
        HandRuleError: if ``hand`` is not (21, k>=2) or not finite.
    """
    arr = _checked(hand)
    points = np.zeros((len(Hand), 3))
    points[:, :2] = arr[:, :2] * np.array([float(width), float(height)])
    if arr.shape[1] >= 3:
        points[:, 2] = arr[:, 2] * float(width)
    return points


def vector_angle_deg(v1, v2):
    """Unsigned angle between two vectors (2-D or 3-D), degrees in [0, 180]; 180 for a zero vector."""
    n1, n2 = np.linalg.norm(v1), np.linalg.norm(v2)
    if n1 == 0.0 or n2 == 0.0:
        return 180.0  # degenerate: treat as fully bent, so no "straight" rule fires
    cos = float(np.dot(v1, v2) / (n1 * n2))
    return float(np.degrees(np.arccos(min(1.0, max(-1.0, cos)))))


def finger_angles(hand, width=1, height=1):
    """The manual's per-finger bend angles (its ``hand_angle``) in 3-D, degrees, thumb..pinky.

    For each long finger: the angle between the vector PIP -> wrist and the vector
    tip -> DIP. On a straight finger both point back towards the wrist, so the angle is
    near 0; curling the finger turns the second vector round, towards 180. For the
    thumb: the vector tip -> IP against the vector MCP -> wrist. The manual's vectors,
    taken between the 3-D points of :func:`to_points` instead of their image projection.

    View-independent: both vectors of a finger rotate together with the hand, in the
    image plane or out of it.

    Args:
        hand: (21, k>=2) normalised landmarks (x, y and, from k >= 3, z).
        width, height: image size in pixels.

    Returns:
        list of five floats, degrees in [0, 180].
    """
    p = to_points(hand, width, height)
    _, thumb_mcp, thumb_ip, thumb_tip = FINGERS['thumb']
    angles = [vector_angle_deg(p[thumb_ip] - p[thumb_tip], p[Hand.WRIST] - p[thumb_mcp])]
    for name in FINGER_NAMES[1:]:
        _, pip, dip, tip = FINGERS[name]
        angles.append(vector_angle_deg(p[Hand.WRIST] - p[pip], p[dip] - p[tip]))
    return angles


# Finger states in the gesture tables: S straight, B bent, * either.
_ANGLE_TABLE = (
    # name,          thumb..pinky   (first match wins, as in the manual)
    ('fist',         'BBBBB'),
    ('hand_heart',   'SSBBB'),
    ('nico-nico-ni', 'SSBBS'),
    ('hand_heart',   'SBBBB'),
    ('one',          '*SBBB'),
    ('two',          'BSSBB'),
    ('three',        'BSSSB'),
    ('OK',           'BBSSS'),
    ('four',         'BSSSS'),
    ('five',         'SSSSS'),
    ('six',          'SBBBS'),
)

#: Gesture names the angle rules can return (besides :data:`NO_GESTURE`).
ANGLE_GESTURES = tuple(dict.fromkeys(name for name, _ in _ANGLE_TABLE))


class AngleRules:
    """The manual's gestures from 3-D finger bend angles (view-independent, see module doc).

    A finger is "bent" above ``bent_deg`` (the thumb above ``thumb_bent_deg``) and
    "straight" below ``straight_deg``; in between it is neither, so a half-bent finger
    matches no rule rather than a wrong one. The manual's "one" also asks the thumb
    angle to exceed ``one_thumb_min_deg``.

    Args:
        bent_deg: bend threshold of the four fingers, degrees (manual: 65).
        thumb_bent_deg: bend threshold of the thumb, degrees (manual: 53).
        straight_deg: straight threshold of every finger, degrees (manual: 49).
        one_thumb_min_deg: minimum thumb angle for "one", degrees (manual: 5).

    Raises:
        HandRuleError: if a threshold is outside [0, 180] or straight_deg exceeds a
            bent threshold.
    """

    def __init__(self, bent_deg=65.0, thumb_bent_deg=53.0, straight_deg=49.0, one_thumb_min_deg=5.0):
        for name, value in (('bent_deg', bent_deg), ('thumb_bent_deg', thumb_bent_deg),
                            ('straight_deg', straight_deg), ('one_thumb_min_deg', one_thumb_min_deg)):
            if not 0.0 <= float(value) <= 180.0:
                raise HandRuleError('%s must be within [0, 180] degrees, got %r' % (name, value))
        if straight_deg > min(bent_deg, thumb_bent_deg):
            raise HandRuleError('straight_deg (%g) must not exceed bent_deg (%g) or thumb_bent_deg (%g)'
                                % (straight_deg, bent_deg, thumb_bent_deg))
        self.bent_deg = float(bent_deg)
        self.thumb_bent_deg = float(thumb_bent_deg)
        self.straight_deg = float(straight_deg)
        self.one_thumb_min_deg = float(one_thumb_min_deg)

    def _matches(self, state, angle, bent):
        if state == 'S':
            return angle < self.straight_deg
        if state == 'B':
            return angle > bent
        return True

    def classify_angles(self, angles_deg):
        """The gesture name for five finger angles (degrees, thumb..pinky)."""
        if len(angles_deg) != 5:
            raise HandRuleError('need five finger angles, got %d' % len(angles_deg))
        for name, pattern in _ANGLE_TABLE:
            if name == 'one' and not angles_deg[0] > self.one_thumb_min_deg:
                continue
            if all(self._matches(state, angle, self.thumb_bent_deg if i == 0 else self.bent_deg)
                   for i, (state, angle) in enumerate(zip(pattern, angles_deg))):
                return name
        return NO_GESTURE

    def classify(self, hand, width=1, height=1):
        """Classifies one hand.

        Args:
            hand: (21, k>=2) normalised landmarks.
            width, height: image size in pixels.

        Returns:
            :class:`HandGesture`.
        """
        angles = finger_angles(hand, width, height)
        gesture = self.classify_angles(angles)
        return HandGesture(gesture, angles, 0.0 if gesture == NO_GESTURE else 1.0)


def hand_frame(points):
    """Origin and axes of the hand frame: up = wrist -> middle MCP, side = towards the index.

    ``side`` is the part of the pinky-MCP -> index-MCP vector at right angles to ``up``,
    so it lies across the knuckles in the palm's plane and points to the index (and the
    thumb) for either hand, palm or back to the camera. In 3-D the frame turns with the
    hand; in 2-D it is the image-plane frame.

    Args:
        points: (21, 2) pixel coordinates or (21, 3) points of :func:`to_points`.

    Returns:
        (origin, up, side, palm_px): the wrist, two orthonormal axes, and the
        wrist-to-middle-MCP length in pixels (the scale for margins).

    Raises:
        HandRuleError: if the wrist and the middle MCP coincide, or the knuckles lie
            along the wrist -> middle MCP line.
    """
    origin = points[Hand.WRIST]
    up = points[Hand.MIDDLE_FINGER_MCP] - origin
    palm_px = float(np.linalg.norm(up))
    if palm_px == 0.0:
        raise HandRuleError('degenerate hand: wrist and middle-finger MCP coincide')
    up = up / palm_px
    across = points[Hand.INDEX_FINGER_MCP] - points[Hand.PINKY_MCP]
    side = across - np.dot(across, up) * up
    width_px = float(np.linalg.norm(side))
    if width_px <= 1e-9 * palm_px:
        raise HandRuleError('degenerate hand: the knuckles lie along the wrist-to-middle-MCP line')
    return origin, up, side / width_px, palm_px


def in_hand_frame(hand, width=1, height=1):
    """The 3-D landmarks in the hand frame, in palm lengths: column 0 side, column 1 up."""
    p = to_points(hand, width, height)
    origin, up, side, palm_px = hand_frame(p)
    rel = p - origin
    return np.column_stack((rel @ side, rel @ up)) / palm_px


# Extended fingers (thumb..pinky, 1 extended) -> the drone rule set's gesture names.
_EXTENSION_TABLE = {
    '00000': 'fist',
    '01000': 'one',
    '01100': 'two',
    '01110': 'three',
    '01111': 'four',
    '11111': 'five',
    '10000': 'thumb',
    '00001': 'pinky',
    '01001': 'rock',
    '10001': 'call',
    '11000': 'L',
    '11001': 'love',
}

#: Gesture names the extension rules can return (besides :data:`NO_GESTURE`).
EXTENSION_GESTURES = tuple(_EXTENSION_TABLE.values())


class ExtensionRules:
    """The drone report's rules, evaluated in the 3-D hand frame (see :func:`hand_frame`).

    A long finger is extended when its tip lies further along the hand's up axis than
    its PIP joint by more than ``finger_margin`` palm lengths; the thumb is extended
    when its tip lies further out to the thumb side than its MCP joint by more than
    ``thumb_margin`` palm lengths. The extended set names the gesture
    (:data:`EXTENSION_GESTURES`).

    Args:
        finger_margin: palm lengths, >= 0. The default 0.2 ignores a half-curled finger
            whose tip is level with its PIP (measured in 3-D on the labelled ASL video:
            curled at most 0.12, open 0.43-0.51; the open palms' 0.43-0.65).
        thumb_margin: palm lengths, >= 0.

    Raises:
        HandRuleError: on a negative margin.
    """

    def __init__(self, finger_margin=0.2, thumb_margin=0.1):
        for name, value in (('finger_margin', finger_margin), ('thumb_margin', thumb_margin)):
            if not float(value) >= 0.0:
                raise HandRuleError('%s must be >= 0 palm lengths, got %r' % (name, value))
        self.finger_margin = float(finger_margin)
        self.thumb_margin = float(thumb_margin)

    def extended(self, hand, width=1, height=1):
        """Five booleans, thumb..pinky: which fingers are extended."""
        q = in_hand_frame(hand, width, height)
        _, thumb_mcp, _, thumb_tip = FINGERS['thumb']
        # The thumb sits beyond the index, on the frame's +side: out there means open.
        states = [bool(q[thumb_tip, 0] - q[thumb_mcp, 0] > self.thumb_margin)]
        for name in FINGER_NAMES[1:]:
            _, pip, _, tip = FINGERS[name]
            states.append(bool(q[tip, 1] - q[pip, 1] > self.finger_margin))
        return states

    def classify(self, hand, width=1, height=1):
        """Classifies one hand; angles are the manual's, reported for information.

        Returns:
            :class:`HandGesture`.
        """
        key = ''.join('1' if s else '0' for s in self.extended(hand, width, height))
        gesture = _EXTENSION_TABLE.get(key, NO_GESTURE)
        return HandGesture(gesture, finger_angles(hand, width, height),
                           0.0 if gesture == NO_GESTURE else 1.0)


#: Values of a ``hand`` parameter: a side, or whichever hand is present (right first).
HAND_CHOICES = ('right_hand', 'left_hand', 'any')


def select_hand(landmarks, choice='any'):
    """The hand a demo follows.

    Args:
        landmarks: dict part -> (21, 4) array or None (a HolisticReader result).
        choice: 'right_hand', 'left_hand' or 'any' (the right hand when both are seen).

    Returns:
        (side, array), or (None, None) when that hand is not present.

    Raises:
        HandRuleError: on an unknown choice.
    """
    if choice not in HAND_CHOICES:
        raise HandRuleError('hand must be one of %s, got %r' % (', '.join(HAND_CHOICES), choice))
    sides = ('right_hand', 'left_hand') if choice == 'any' else (choice,)
    for side in sides:
        hand = landmarks.get(side)
        if hand is not None:
            return side, hand
    return None, None
