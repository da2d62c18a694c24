"""The operator publisher's parameters: who may take control and how, and what it shares
with the holistic publisher.

Declared once (:data:`OPERATOR_PARAMETERS`, and :data:`SHARED_PUBLISHER_PARAMETERS`: the
holistic publisher's source, solution and MediaPipe parameters the operator publisher
reads); :func:`operator_config` and :func:`operator_node_config` read them through the
declarations and build only what needs several values at once (the gestures, chosen by
parameter or by the action map; the arbiter).

``claim_gesture`` / ``release_gesture``: set and non-empty, they win; otherwise the
``operator:`` block of the action map named by ``actions`` (the detector's file,
:mod:`sk_tracking.people.gesture_map`) decides; otherwise both_hands_up / one_hand_up.
"""

import collections
import os
from typing import Any, Callable

from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.people.arbiter import OperatorArbiter
from sk_tracking.people.gesture_map import gestures_from_action_map
from sk_tracking.people.gestures import (DEFAULT_CLAIM_GESTURE, DEFAULT_RELEASE_GESTURE, GESTURES, OperatorError,
                                         known_gestures)
from sk_tracking.people.hri import HriConfig, hri_config
from sk_tracking.perception.publisher_config import PUBLISHER_PARAMETERS, PublisherConfig, publisher_config
from sk_tracking.perception.skeleton_config import SkeletonConfig, skeleton_config
from sk_tracking.perception.video_time import VideoTimeConfig, video_time_config

Lookup = Callable[[str], Any]


def _gesture_problem(name: str) -> str:
    # "" (the launch file's default) leaves the choice to the action map.
    return '' if name == '' or name in GESTURES else 'must be one of %s, got %r' % (known_gestures(), name)


#: The operator's own parameters: the gestures, their times, the people finder, the topics.
OPERATOR_PARAMETERS = Declaration('operator', [
    Parameter('actions', 'text', '',
              "the detector's action map YAML: its operator: block names the gestures (\"\": none)"),
    Parameter('claim_gesture', 'text', '',
              'the gesture that claims control (%s); "": the action map\'s, else %s'
              % (known_gestures(), DEFAULT_CLAIM_GESTURE), check=_gesture_problem),
    Parameter('release_gesture', 'text', '',
              'the gesture that releases control; "": the action map\'s, else %s' % DEFAULT_RELEASE_GESTURE,
              check=_gesture_problem),
    Parameter('claim_duration_s', 'number', 1.0, 'the claim gesture must hold this long',
              minimum=0.0, maximum=60.0, above=True, unit='s'),
    Parameter('release_duration_s', 'number', 1.0, 'the release gesture must hold this long',
              minimum=0.0, maximum=60.0, above=True, unit='s'),
    Parameter('lost_timeout_s', 'number', 2.0, 'the operator out of view this long loses control',
              minimum=0.0, maximum=600.0, above=True, unit='s'),
    Parameter('max_people', 'integer', 3, 'people tracked at a time (the nearest first)', minimum=1),
    Parameter('min_face_confidence', 'number', 0.5, "the face detector's threshold", minimum=0.0, maximum=1.0),
    Parameter('people_topic', 'topic', 'tracked_people', 'TrackedPeople out: boxes, who holds control'),
    Parameter('operator_topic', 'topic', 'operator', 'the operator\'s id out, latched ("": nobody)'),
    Parameter('body_cue', 'flag', True, 'find people by their bodies too (in profile, from behind)'),
    Parameter('min_body_confidence', 'number', 0.5, "the body detector's threshold", minimum=0.0, maximum=1.0),
])

#: What the operator publisher reads of the holistic publisher's parameters: all but the
#: OpenCV window and the MediaPipe worker processes (one MediaPipe crop a frame, in-process).
SHARED_PUBLISHER_PARAMETERS = PUBLISHER_PARAMETERS.without(('display', 'workers'), 'operator publisher')

OperatorConfig = collections.namedtuple('OperatorConfig', [
    'claim_gesture', 'release_gesture', 'claim_duration_s', 'release_duration_s', 'lost_timeout_s',
    'max_people', 'min_face_confidence', 'people_topic', 'operator_topic', 'body_cue', 'min_body_confidence'],
    defaults=(True, 0.5))
OperatorConfig.__doc__ = """The operator's settings (see :data:`OPERATOR_PARAMETERS`), gestures resolved."""

OperatorNodeConfig = collections.namedtuple('OperatorNodeConfig', [
    'publisher', 'operator', 'hri', 'skeleton', 'video_time'])
OperatorNodeConfig.__doc__ = """Everything the operator publisher reads.

Attributes:
    publisher: :class:`sk_tracking.perception.publisher_config.PublisherConfig` (its
        ``display`` and ``workers`` are not read: False and 1).
    operator: :class:`OperatorConfig`.
    hri: :class:`sk_tracking.people.hri.HriConfig`.
    skeleton: :class:`sk_tracking.perception.skeleton_config.SkeletonConfig`.
    video_time: :class:`sk_tracking.perception.video_time.VideoTimeConfig`.
"""


def operator_config(lookup: Lookup) -> OperatorConfig:
    """Reads the operator parameters (:data:`OPERATOR_PARAMETERS`) and resolves the gestures.

    Raises:
        ParameterError: naming the first bad parameter (``actions`` for a bad action map).
    """
    v = OPERATOR_PARAMETERS.read(lookup)
    from_map = {}
    if v.actions:
        try:
            from_map = gestures_from_action_map(os.path.expanduser(v.actions))
        except OperatorError as exc:
            raise ParameterError('parameter actions: %s' % exc) from None
    defaults = {'claim_gesture': DEFAULT_CLAIM_GESTURE, 'release_gesture': DEFAULT_RELEASE_GESTURE}
    # An empty parameter (the launch file's default) leaves the choice to the action map.
    gesture = {name: v[name] or from_map.get(name, default) for name, default in defaults.items()}
    config = OperatorConfig(
        claim_gesture=gesture['claim_gesture'], release_gesture=gesture['release_gesture'],
        claim_duration_s=v.claim_duration_s, release_duration_s=v.release_duration_s,
        lost_timeout_s=v.lost_timeout_s, max_people=v.max_people, min_face_confidence=v.min_face_confidence,
        people_topic=v.people_topic, operator_topic=v.operator_topic, body_cue=v.body_cue,
        min_body_confidence=v.min_body_confidence)
    try:
        config_arbiter(config)
    except OperatorError as exc:
        raise ParameterError(str(exc)) from None
    return config


def config_arbiter(config: OperatorConfig) -> OperatorArbiter:
    """An :class:`sk_tracking.people.arbiter.OperatorArbiter` built from an :class:`OperatorConfig`.

    Raises:
        OperatorError: naming a bad setting.
    """
    return OperatorArbiter(config.claim_gesture, config.release_gesture, config.claim_duration_s,
                           config.release_duration_s, config.lost_timeout_s)


def operator_perception_config(lookup: Lookup) -> PublisherConfig:
    """The source, solution and MediaPipe settings of the operator publisher
    (:data:`SHARED_PUBLISHER_PARAMETERS`); its gestures need pose landmarks.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    config = publisher_config(lookup, SHARED_PUBLISHER_PARAMETERS)
    if 'pose' not in config.parts:
        raise ParameterError('parameter parts (or solution): the operator publisher needs pose '
                             'landmarks for the claim and release gestures; got %s' % ','.join(config.parts))
    return config


def operator_node_config(lookup: Lookup) -> OperatorNodeConfig:
    """Every setting of the operator publisher, read and checked.

    Args:
        lookup: callable name -> value or MISSING (the node's private parameters, the
            original project's globals too for
            :meth:`~sk_tracking.core.declarations.Declaration.global_names`).

    Raises:
        ParameterError (a ConfigurationError): naming the first bad parameter.
    """
    publisher = operator_perception_config(lookup)
    operator = operator_config(lookup)
    hri: HriConfig = hri_config(lookup)
    skeleton: SkeletonConfig = skeleton_config(lookup)
    video_time: VideoTimeConfig = video_time_config(lookup)
    return OperatorNodeConfig(publisher, operator, hri, skeleton, video_time)
