"""One way a node starts: every configuration error is a ConfigurationError, and
build_or_exit turns any of them into one line naming the node and exit code 2."""

import pytest
import rospy

from sk_tracking.commands import CommandError
from sk_tracking.control.drone_commands import DroneConfigError
from sk_tracking.control.pan_tilt import PanTiltError
from sk_tracking.control.pid import PIDError
from sk_tracking.control.robot_config import RobotConfigError
from sk_tracking.core.actions import ActionMapError
from sk_tracking.core.config_files import ConfigSyntaxError
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import ParameterError
from sk_tracking.core.tuning import TuningError
from sk_tracking.data.bags import BagTopicError
from sk_tracking.people.boxes import PeopleError
from sk_tracking.people.gestures import OperatorError
from sk_tracking.perception.image_geometry import ImageGeometryError
from sk_tracking.perception.landmark_detector import PerceptionError
from sk_tracking.perception.skeleton import SkeletonError
from sk_tracking.perception.source_registry import SourceParameterError
from sk_tracking.ros import params as ros_params
from sk_tracking.ros.diagnostics import DiagnosticsError
from sk_tracking.rules.arm_poses import ArmConfigError
from sk_tracking.rules.body import BodyRuleError
from sk_tracking.rules.fingertip import FingertipConfigError
from sk_tracking.rules.hand import HandRuleError
from sk_tracking.sim.description import DescriptionError

CONFIGURATION_ERRORS = [ParameterError, RobotConfigError, BodyRuleError, HandRuleError, PIDError, PanTiltError,
                        DroneConfigError, ArmConfigError, ImageGeometryError, SkeletonError, ActionMapError,
                        FingertipConfigError, OperatorError, PeopleError, PerceptionError, DescriptionError,
                        # configuration errors since the families (#25): core/errors
                        TuningError, DiagnosticsError, ConfigSyntaxError, BagTopicError, SourceParameterError,
                        CommandError]


@pytest.mark.parametrize('error', CONFIGURATION_ERRORS, ids=lambda e: e.__name__)
def test_every_configuration_error_is_one_and_still_a_value_error(error):
    assert issubclass(error, ConfigurationError)
    assert issubclass(error, ValueError)


@pytest.fixture
def node(monkeypatch):
    """build_or_exit as in a node named /some_node; its fatal lines are collected."""
    lines = []
    monkeypatch.setattr(rospy.core, 'is_initialized', lambda: True)
    monkeypatch.setattr(rospy, 'get_name', lambda: '/some_node')
    monkeypatch.setattr(rospy, 'logfatal', lambda text, *args: lines.append(text % args))
    return lines


def fail_with(exc):
    def build():
        raise exc
    return build


@pytest.mark.parametrize('error', CONFIGURATION_ERRORS, ids=lambda e: e.__name__)
def test_build_or_exit_ends_a_node_with_exit_2_and_one_line_on_any_configuration_error(node, error):
    with pytest.raises(SystemExit) as info:
        ros_params.build_or_exit(fail_with(error('parameter hold_s must be > 0,\n got -1')))
    assert info.value.code == 2
    assert node == ['/some_node: bad parameter: parameter hold_s must be > 0, got -1']


def test_build_or_exit_returns_what_build_returns(node):
    assert ros_params.build_or_exit(lambda: 42) == 42
    assert node == []


def test_other_errors_are_not_taken_for_configuration(node):
    with pytest.raises(ValueError, match='a message with bad landmarks'):
        ros_params.build_or_exit(fail_with(ValueError('a message with bad landmarks')))
    with pytest.raises(OSError):
        ros_params.build_or_exit(fail_with(OSError('disk full')))
    assert node == []


def test_the_errors_argument_still_chooses_what_is_caught(node):
    with pytest.raises(SystemExit):
        ros_params.build_or_exit(fail_with(KeyError('model')), errors=(KeyError,))
    with pytest.raises(BodyRuleError):
        ros_params.build_or_exit(fail_with(BodyRuleError('x')), errors=(PIDError,))
    assert len(node) == 1


def test_a_program_that_is_not_a_node_says_it_on_stderr(monkeypatch, capsys):
    monkeypatch.setattr(rospy.core, 'is_initialized', lambda: False)
    monkeypatch.setattr('sys.argv', ['/somewhere/bag_recorder.py', 'data', '../x'])
    with pytest.raises(SystemExit) as info:
        ros_params.build_or_exit(fail_with(ParameterError('parameter project: not a plain file name')))
    assert info.value.code == 2
    assert capsys.readouterr().err == 'bag_recorder.py: bad parameter: parameter project: not a plain file name\n'


def test_lookup_with_globals_reads_the_global_only_for_the_names_given(monkeypatch):
    server = {'/webcam': 2, '/project': 'global', '~solution': 'pose'}
    monkeypatch.setattr(rospy, 'has_param', lambda key: key in server)
    monkeypatch.setattr(rospy, 'get_param', lambda key: server[key])
    get = ros_params.lookup_with_globals(('webcam',))
    assert get('webcam') == 2
    assert get('solution') == 'pose'
    assert get('project') is ros_params.MISSING  # not an original global: private only
    server['~webcam'] = 4
    assert get('webcam') == 4  # the private one wins


@pytest.mark.parametrize('argv, says', [
    (['node', '_source:=topic:'], "parameter source: 'topic:' reads as YAML with an empty (null) value"),
    (['node', '_x:=[1, ~]'], 'parameter x'),
    (['node', '_rate_hz:=1e-300', '_source:=topic:image_raw', '__name:=a', 'cmd_vel:=b'], ''),
])
def test_command_line_values_a_parameter_cannot_hold_are_named(argv, says):
    # rospy.init_node ended in a TypeError traceback for a null (issue #26)
    problem = ros_params.command_line_problem(argv)
    assert problem.startswith(says) if says else problem == ''


def test_init_node_exits_2_naming_the_parameter_before_rospy_sees_it(capsys, monkeypatch):
    monkeypatch.setattr(rospy, 'init_node', lambda *a, **k: pytest.fail('rospy.init_node was called'))
    with pytest.raises(SystemExit) as info:
        ros_params.init_node('mediapipe', argv=['holistic_publisher.py', '_source:=topic:'])
    assert info.value.code == 2
    assert capsys.readouterr().err.strip().startswith('mediapipe: bad parameter: parameter source:')
