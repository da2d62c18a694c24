"""The people-in-RViz parameters of a perception node: skeleton markers, TF, the camera model.

The geometry they drive is :mod:`sk_tracking.perception.skeleton`.
"""

import collections
import re

from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.perception.calibration import PARAMETER as CALIBRATION_PARAMETER
from sk_tracking.perception.calibration import load_calibration
from sk_tracking.perception.skeleton import CONVENTIONS

_BODY_ID = re.compile(r'^[A-Za-z0-9_]+$')

SkeletonConfig = collections.namedtuple('SkeletonConfig', [
    'publish_markers', 'marker_topic', 'publish_tf', 'body_id', 'horizontal_fov_deg',
    'camera_convention', 'marker_lifetime_s', 'calibration', 'camera_info_topic'],
    defaults=(None, ''))


def _body_id_problem(value: str) -> str:
    return '' if _BODY_ID.match(value) else \
        'must be letters, digits and _ (it names the frame body_<id>), got %r' % value


#: The people-in-RViz parameters of a perception node (markers, TF, the camera model).
SKELETON_PARAMETERS = Declaration('skeleton', [
    Parameter('publish_markers', 'flag', True, 'the skeleton MarkerArray'),
    Parameter('marker_topic', 'topic', 'skeleton',
              'its topic (relative: /skeleton at the root, as in demo.launch)'),
    Parameter('publish_tf', 'flag', True, 'TF <frame_id> -> body_<body_id> while the person is seen'),
    Parameter('body_id', 'text', 'b1', "the person's id: TF frame and marker namespace body_<id>",
              check=_body_id_problem),
    Parameter('horizontal_fov_deg', 'number', 60.0,
              'horizontal field of view of the full input image (before roi), used without a calibration',
              minimum=0.0, maximum=180.0, above=True, below=True, unit='deg'),
    Parameter(CALIBRATION_PARAMETER, 'value', '',
              'a calibration YAML of the full input image (camera_calibration format; a path, file:///path or '
              'package://PKG/path)'),
    Parameter('camera_info_topic', 'topic', '',
              'a CameraInfo topic of the input images ("": the one beside a topic: source)', optional=True),
    Parameter('camera_convention', 'text', 'auto', 'axes of frame_id: REP 103 body, optical, or auto by name',
              choices=CONVENTIONS),
    Parameter('marker_lifetime_s', 'number', 1.0, 'seconds a skeleton stays in RViz without an update (0: forever)',
              minimum=0.0, unit='s'),
])


def skeleton_config(lookup: Lookup) -> SkeletonConfig:
    """The people-in-RViz parameters of a perception node (markers and TF).

    Args:
        lookup: callable name -> value or MISSING.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    v = SKELETON_PARAMETERS.read(lookup)
    url = v[CALIBRATION_PARAMETER]
    return SkeletonConfig(
        publish_markers=v.publish_markers, marker_topic=v.marker_topic, publish_tf=v.publish_tf,
        body_id=v.body_id, horizontal_fov_deg=v.horizontal_fov_deg, camera_convention=v.camera_convention,
        marker_lifetime_s=v.marker_lifetime_s,
        # A file (camera_calibration's YAML) wins over any CameraInfo topic.
        calibration=load_calibration(url) if url not in ('', None) else None,
        camera_info_topic=v.camera_info_topic)
