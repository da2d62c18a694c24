"""The operator's parameters (sk_tracking.people.operator_config): declared defaults and
bounds, the gestures chosen by parameter or by the action map's operator: block
(sk_tracking.people.gesture_map), each bad value refused naming its parameter."""

import math

import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.people.operator_config import OPERATOR_PARAMETERS, operator_config


def lookup_of(**values):
    return lambda name: values.get(name, MISSING)


def test_operator_config_defaults():
    config = operator_config(lookup_of())
    assert (config.claim_gesture, config.claim_duration_s, config.lost_timeout_s, config.max_people) == \
        ('both_hands_up', 1.0, 2.0, 3)


@pytest.mark.parametrize('values, name', [
    (dict(max_people=0), 'max_people'),
    (dict(max_people=-2), 'max_people'),
    (dict(max_people=1.5), 'max_people'),
    (dict(claim_duration_s=float('nan')), 'claim_duration_s'),
    (dict(claim_duration_s='nan'), 'claim_duration_s'),
    (dict(claim_duration_s=0), 'claim_duration_s'),
    (dict(lost_timeout_s=math.inf), 'lost_timeout_s'),
    (dict(claim_gesture='nod'), 'claim_gesture'),
    (dict(release_gesture='both_hands_up'), 'release_gesture'),
    (dict(min_face_confidence=2), 'min_face_confidence'),
])
def test_bad_operator_parameters_name_themselves(values, name):
    with pytest.raises(ParameterError, match=name):
        operator_config(lookup_of(**values))


def write(tmp_path, text):
    path = tmp_path / 'actions.yaml'
    path.write_text(text)
    return str(path)


MAP = 'mapping:\n  GO: {action: GO, min_probability: 0.7}\n'


def test_the_action_map_names_the_gestures_and_the_detector_still_reads_it(tmp_path):
    from sk_tracking.core.actions import ActionMap
    path = write(tmp_path, MAP + 'operator:\n  claim: right_hand_up\n  release: left_hand_up\n')
    config = operator_config(lookup_of(actions=path))
    assert (config.claim_gesture, config.release_gesture) == ('right_hand_up', 'left_hand_up')
    assert list(ActionMap.from_yaml(path).classes) == ['GO']


def test_parameters_win_over_the_action_map_and_empty_ones_do_not(tmp_path):
    path = write(tmp_path, MAP + 'operator:\n  claim: right_hand_up\n')
    config = operator_config(lookup_of(actions=path, claim_gesture='left_hand_up', release_gesture=''))
    assert (config.claim_gesture, config.release_gesture) == ('left_hand_up', 'one_hand_up')
    assert operator_config(lookup_of(actions=write(tmp_path, MAP))).claim_gesture == 'both_hands_up'


@pytest.mark.parametrize('block, text', [
    ('operator:\n  claim: nod\n', 'operator.claim'),
    ('operator:\n  release: [one_hand_up]\n', 'operator.release'),
    ('operator:\n  grab: both_hands_up\n', 'unknown key grab'),
    ('operator: both_hands_up\n', '"operator" must be a dict'),
])
def test_bad_operator_block_names_the_file_and_key(tmp_path, block, text):
    path = write(tmp_path, MAP + block)
    with pytest.raises(ParameterError, match='actions') as err:
        operator_config(lookup_of(actions=path))
    assert path in str(err.value) and text in str(err.value)


def test_missing_action_map_is_a_parameter_error(tmp_path):
    with pytest.raises(ParameterError, match='actions'):
        operator_config(lookup_of(actions=str(tmp_path / 'nope.yaml')))


@pytest.mark.parametrize('values, name', [
    (dict(people_topic='two words'), 'people_topic'),
    (dict(people_topic=''), 'people_topic'),
    (dict(operator_topic='a//b'), 'operator_topic'),
    (dict(body_cue='maybe'), 'body_cue'),
    (dict(actions=3), 'actions'),
])
def test_bad_topics_and_flags_name_themselves(values, name):
    with pytest.raises(ParameterError, match='parameter %s' % name):
        operator_config(lookup_of(**values))


def test_the_defaults_are_the_declared_ones():
    config = operator_config(lookup_of())
    for name in ('claim_duration_s', 'release_duration_s', 'lost_timeout_s', 'max_people', 'min_face_confidence',
                 'people_topic', 'operator_topic', 'body_cue', 'min_body_confidence'):
        assert getattr(config, name) == OPERATOR_PARAMETERS.default(name), name


def recording(values=None):
    """A lookup that answers from ``values`` and notes every name asked."""
    asked = []

    def lookup(name):
        asked.append(name)
        return (values or {}).get(name, MISSING)
    return lookup, asked


def test_the_operator_publisher_reads_exactly_its_declaration():
    from sk_tracking.nodes import DECLARATIONS
    from sk_tracking.people.operator_config import operator_node_config
    lookup, asked = recording()
    config = operator_node_config(lookup)
    declared = set(DECLARATIONS['operator_publisher.py'].names())
    assert set(asked) == declared  # video time too: its group is in the declaration
    assert not {'display', 'workers'} & set(asked)
    assert (config.publisher.display, config.publisher.workers) == (False, 1)
    assert config.operator.people_topic == 'tracked_people' and config.hri.bodies_ns == 'humans/bodies'


def test_the_operator_publisher_needs_pose_landmarks():
    from sk_tracking.people.operator_config import operator_node_config
    with pytest.raises(ParameterError, match='parameter parts .*pose'):
        operator_node_config(lookup_of(solution='hands'))
    with pytest.raises(ParameterError, match='parameter claim_gesture'):
        operator_node_config(lookup_of(claim_gesture='nod'))
