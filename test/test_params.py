"""Publisher parameters: the report's names and values, validation that names the parameter."""

import pytest

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import MISSING, ParameterError, Params, parse_enable, parse_float
from sk_tracking.perception.publisher_config import publisher_config


def lookup_from(private=None, global_=None):
    private, global_ = private or {}, global_ or {}

    def lookup(name):
        if name in private:
            return private[name]
        return global_.get(name, MISSING)
    return lookup


@pytest.mark.parametrize('value, expected', [
    ('enable', True), ('disable', False), ('Enable', True), (True, True), (False, False),
    ('true', True), ('false', False), (1, True), (0, False),
])
def test_enable_accepts_the_reports_words_and_booleans(value, expected):
    assert parse_enable(value, 'enable_pose') is expected


@pytest.mark.parametrize('value', ['enabled please', 2, None, 'maybe'])
def test_enable_refuses_anything_else_naming_the_parameter(value):
    with pytest.raises(ParameterError, match='enable_pose'):
        parse_enable(value, 'enable_pose')


def test_defaults_are_the_reports_launch_file():
    cfg = publisher_config(lookup_from())
    assert cfg.source == 0
    assert cfg.parts == ('right_hand', 'left_hand', 'pose')
    assert cfg.topic == 'H_Topic'
    assert cfg.solution == 'holistic'
    assert cfg.display is False


def test_global_parameters_are_honoured():
    cfg = publisher_config(lookup_from(global_={'webcam': 2, 'enable_left_hand': 'disable',
                                                'enable_face_mesh': 'enable'}))
    assert cfg.source == 2
    assert cfg.parts == ('right_hand', 'pose', 'face')


def test_private_parameters_win_over_global_ones():
    cfg = publisher_config(lookup_from(private={'enable_pose': False},
                                       global_={'enable_pose': 'enable'}))
    assert 'pose' not in cfg.parts


def test_source_overrides_webcam():
    cfg = publisher_config(lookup_from(private={'source': '/tmp/x.mp4', 'webcam': 1}))
    assert cfg.source == '/tmp/x.mp4'


def test_webcam_device_path_is_kept():
    assert publisher_config(lookup_from(global_={'webcam': '/dev/video2'})).source == '/dev/video2'


def test_parts_parameter_overrides_the_enables():
    cfg = publisher_config(lookup_from(private={'parts': 'pose,left_hand'}))
    assert cfg.parts == ('pose', 'left_hand')


def test_hands_solution_keeps_only_the_hands():
    cfg = publisher_config(lookup_from(private={'solution': 'hands'}))
    assert cfg.parts == ('right_hand', 'left_hand')


@pytest.mark.parametrize('private, name', [
    ({'solution': 'face'}, 'solution'),
    ({'parts': 'pose,tail'}, 'parts'),
    ({'solution': 'pose', 'parts': 'right_hand'}, 'parts'),
    ({'enable_pose': 'yes please'}, 'enable_pose'),
    ({'rate_hz': -1}, 'rate_hz'),
    ({'rate_hz': 'fast'}, 'rate_hz'),
    ({'min_detection_confidence': 1.5}, 'min_detection_confidence'),
    ({'roi': '1,2,3'}, 'roi'),
    ({'topic': ''}, 'topic'),
    # issue #26: 1e-300 Hz slept 1e300 s per frame (an OverflowError traceback); topic: with
    # no name subscribed to '' (a ValueError traceback)
    ({'rate_hz': 1e-300}, 'rate_hz must be 0 .unpaced. or >= 0.01'),
    ({'source': 'topic:'}, 'parameter source: topic: must be followed by an image topic name'),
    ({'source': 'topic:  '}, 'parameter source'),
])
def test_bad_values_name_their_parameter(private, name):
    with pytest.raises(ParameterError, match=name):
        publisher_config(lookup_from(private=private))


def test_disabling_every_part_is_refused():
    off = {k: 'disable' for k in ('enable_right_hand', 'enable_left_hand', 'enable_pose')}
    with pytest.raises(ParameterError, match='disabled'):
        publisher_config(lookup_from(private=off))


def test_parse_float_bounds():
    assert parse_float('2.5', 'x', 0, 3) == 2.5
    with pytest.raises(ParameterError, match='x must be <= 3'):
        parse_float(4, 'x', 0, 3)
    with pytest.raises(ParameterError, match='x must be a number'):
        parse_float(True, 'x')


@pytest.mark.parametrize('value, shown', [(float('inf'), 'inf'), (float('-inf'), '-inf'), ('inf', 'inf'),
                                          ('-Infinity', '-inf'), (1e309, 'inf')])
def test_parse_float_refuses_infinity_by_default_naming_the_parameter(value, shown):
    with pytest.raises(ParameterError) as info:
        parse_float(value, 'timeout_s', minimum=0.05)
    assert str(info.value) == 'parameter timeout_s must be a finite number, got %s' % shown


def test_infinity_is_refused_even_without_bounds():
    with pytest.raises(ParameterError, match='parameter gain must be a finite number, got -inf'):
        parse_float(float('-inf'), 'gain')


def test_allow_inf_lets_infinity_through_within_the_bounds():
    assert parse_float(float('inf'), 'max_duration_s', minimum=1.0, allow_inf=True) == float('inf')
    assert parse_float('.5', 'x', allow_inf=True) == 0.5
    with pytest.raises(ParameterError, match='parameter x must be <= 3, got inf'):
        parse_float(float('inf'), 'x', 0, 3, allow_inf=True)
    with pytest.raises(ParameterError, match='parameter x must be >= 0, got -inf'):
        parse_float(float('-inf'), 'x', 0, allow_inf=True)
    with pytest.raises(ParameterError, match='NaN'):
        parse_float(float('nan'), 'x', allow_inf=True)


def test_params_number_and_positive_refuse_infinity_unless_allowed():
    params = Params(lookup_from(private={'timeout_s': float('inf'), 'offset': float('-inf')}))
    with pytest.raises(ParameterError, match='parameter timeout_s must be a finite number, got inf'):
        params.positive('timeout_s', 1.0)
    with pytest.raises(ParameterError, match='parameter offset must be a finite number, got -inf'):
        params.number('offset', 0.0)
    with pytest.raises(ParameterError, match='parameter timeout_s must be a finite number'):
        params.number('timeout_s', 1.0, minimum=0.0)
    assert params.positive('timeout_s', 1.0, allow_inf=True) == float('inf')
    assert params.number('offset', 0.0, allow_inf=True) == float('-inf')
    with pytest.raises(ParameterError, match='parameter offset must be >= 0'):
        params.positive('offset', 1.0, allow_inf=True)


@pytest.mark.parametrize('name', ['frame_timeout_s', 'rate_hz'])
def test_the_publisher_refuses_an_infinite_timeout_or_rate(name):
    with pytest.raises(ParameterError, match='parameter %s must be a finite number, got inf' % name):
        publisher_config(lookup_from(private={name: float('inf')}))


def test_parameter_errors_are_configuration_errors_and_value_errors():
    assert issubclass(ParameterError, ConfigurationError)
    assert issubclass(ConfigurationError, ValueError)
