"""The operator tracker with its real models, from the node's settings.

Faces by MediaPipe's face detector, bodies by the wheel's pose detector (with the body
cue), tracks with ids unique across runs (REP 155), the arbiter, and two MediaPipe
landmark detectors: the operator's crop in tracking mode, the candidates' in static
image mode.
"""

from typing import Callable

from sk_tracking.people.body_detector import PoseBodyDetector
from sk_tracking.people.finder import FacePeopleDetector, PeopleFinder
from sk_tracking.people.hri import BodyIds
from sk_tracking.people.operator_config import OperatorConfig, config_arbiter
from sk_tracking.people.operator_tracking import OperatorTracker
from sk_tracking.people.tracker import PeopleTracker
from sk_tracking.perception.landmark_detector import LandmarkDetector
from sk_tracking.perception.publisher_config import PublisherConfig


def build_operator_tracker(operator_config: OperatorConfig, publisher_config: PublisherConfig,
                           clock: Callable[[], float]) -> OperatorTracker:
    """An :class:`OperatorTracker` with real MediaPipe models from the two configs.

    Args:
        operator_config: :class:`sk_tracking.people.operator_config.OperatorConfig`.
        publisher_config: :class:`sk_tracking.perception.publisher_config.PublisherConfig` (solution, parts,
            confidences, mirrored).
        clock: callable -> seconds.
    """
    pc = publisher_config

    def operator_detector() -> LandmarkDetector:
        return LandmarkDetector(pc.solution, pc.parts, static_image_mode=pc.static_image_mode,
                                min_detection_confidence=pc.min_detection_confidence,
                                min_tracking_confidence=pc.min_tracking_confidence, mirrored=pc.mirrored)

    candidate = LandmarkDetector('pose', ('pose',), static_image_mode=True,
                                 min_detection_confidence=pc.min_detection_confidence, mirrored=pc.mirrored)
    # A coasting track lives as long as the operator may be away and still keep control.
    # Ids unique across runs (REP 155): a random prefix per tracker, then a counter.
    tracker = PeopleTracker(operator_config.max_people, track_timeout_s=operator_config.lost_timeout_s,
                            new_id=BodyIds())
    return OperatorTracker(people_finder(operator_config), tracker, config_arbiter(operator_config),
                           operator_detector, candidate, clock)


def people_finder(operator_config: OperatorConfig) -> PeopleFinder:
    """The :class:`sk_tracking.people.finder.PeopleFinder` an :class:`OperatorConfig` asks for:
    faces, and bodies too unless ``body_cue`` is off."""
    body = None
    if operator_config.body_cue:
        body = PoseBodyDetector(operator_config.min_body_confidence)
    return PeopleFinder(FacePeopleDetector(operator_config.min_face_confidence), body)
