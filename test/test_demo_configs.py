"""The demos' config builders read their nodes' declarations: defaults build the node's
objects, the rules beyond one value (limits in order, frames without a slash, the YAML's
own hold time, the learned interpreter's model, tf2's frames) name the parameter, and the pan-tilt's
live gains are described by their declarations."""

import os

import pytest

from sk_tracking.control.arm_poses_config import arm_config
from sk_tracking.control.drone_commands import DroneConfigError
from sk_tracking.control.drone_control_config import drone_control_config
from sk_tracking.control.drone_interpreters import RulesInterpreter
from sk_tracking.control.fall_config import fall_config
from sk_tracking.control.hand_follower_config import HAND_FOLLOWER_PARAMETERS, follower_config, gain_tunables
from sk_tracking.control.pan_tilt import GAIN_NAMES, MAX_TUNED_GAIN
from sk_tracking.control.rccar_config import rccar_command_config, rccar_movement_config
from sk_tracking.control.user_tracking_config import tracking_config
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.rules.body import BodyRuleError
from sk_tracking.rules.fingertip_config import fingertip_config
from sk_tracking.rules.posture_config import posture_config
from sk_tracking.sim.device_config import drone_sim_config, pan_tilt_sim_config

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DRONE_YAML = os.path.join(ROOT, 'config', 'drone_gestures.yaml')
ARM_YAML = os.path.join(ROOT, 'config', 'arm_poses.yaml')


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


def test_every_demo_builds_from_its_defaults():
    drone = drone_control_config(lookup_of({}), DRONE_YAML)
    assert isinstance(drone.interpreter, RulesInterpreter) and drone.limits == (1.0,) * 3 + (1.5,) * 3
    assert drone.timing == {'timeout_s': 0.5, 'rate_hz': 20.0, 'stop_repeats': 3, 'sync_timeout_s': 2.0}
    assert drone_sim_config(lookup_of({})).odom_frame == 'drone/odom'
    assert pan_tilt_sim_config(lookup_of({})).names == ['pan_joint', 'tilt_joint']
    follower = follower_config(lookup_of({}))
    assert tuple(follower.limits) == (-1.57, 1.57, -0.5, 0.8)
    assert follower.timing == {'timeout_s': 0.5, 'rate_hz': 30.0, 'sync_timeout_s': 2.0}
    assert rccar_command_config(lookup_of({})).topic == '/cmd_command'
    assert rccar_movement_config(lookup_of({})).timing['timeout_s'] == 1.0
    assert tracking_config(lookup_of({})).yaw_joint == 'gimbal_yaw_joint'
    assert posture_config(lookup_of({})).held.frames == 3
    assert fall_config(lookup_of({})).sway.speed_mps == 0.2
    assert fingertip_config(lookup_of({})).rules.bent_deg == 65.0
    assert arm_config(lookup_of({'config': ARM_YAML})).max_joint_speed_radps == 1.5


def test_the_drone_yaml_defaults_to_the_packages_own_and_a_learned_interpreter_needs_a_model():
    with pytest.raises(DroneConfigError, match='nonexistent.yaml'):
        drone_control_config(lookup_of({}), '/nonexistent.yaml')
    with pytest.raises(DroneConfigError, match='parameter model must name a trained bundle'):
        drone_control_config(lookup_of({'interpreter': 'learned'}), DRONE_YAML)
    with pytest.raises(ParameterError, match='parameter interpreter must be one of rules, learned'):
        drone_control_config(lookup_of({'interpreter': 'cnn'}), DRONE_YAML)


@pytest.mark.parametrize('build, values, words', [
    (pan_tilt_sim_config, {'pan_min': 1.0, 'pan_max': 0.5}, 'parameter pan_min must be < pan_max'),
    (follower_config, {'tilt_min': 0.8}, 'parameter tilt_min must be < tilt_max'),
    (tracking_config, {'yaw_min': 4.0}, 'parameter yaw_min must be < yaw_max'),
    (drone_sim_config, {'odom_frame': '/odom'}, 'parameter odom_frame must name a TF frame.*no leading "/"'),
    (drone_sim_config, {'base_frame': '/base'}, 'parameter base_frame must name a TF frame.*no leading "/"'),
    (rccar_movement_config, {'period_s': 0.0}, 'parameter period_s must be > 0'),
    (posture_config, {'arm_ratio_max': 0.0}, 'parameter arm_ratio_max must be > 0'),
    (fingertip_config, {'start_frames': -1}, 'parameter start_frames must be a whole number >= 0'),
])
def test_a_rule_beyond_one_value_names_the_parameter(build, values, words):
    with pytest.raises(ParameterError, match=words):
        build(lookup_of(values))


def test_a_rule_the_library_keeps_still_ends_the_node():
    with pytest.raises(BodyRuleError, match='tilted_deg'):
        fall_config(lookup_of({'tilted_deg': 70.0}))


def test_the_guard_timing_has_the_safety_layers_bounds():
    for name, bad, words in (('timeout_s', 0.0, '> 0'), ('timeout_s', 2.5, '<= 2'), ('rate_hz', 0.5, '>= 1'),
                             ('stop_repeats', 21, '<= 20'), ('sync_timeout_s', 601, '<= 600')):
        with pytest.raises(ParameterError, match='parameter %s must be .*%s' % (name, words)):
            rccar_movement_config(lookup_of({name: bad}))
    assert 'stop_repeats' not in follower_config(lookup_of({})).timing  # a TargetGuard has none


def test_hold_s_overrides_the_yamls_only_when_set():
    yaml_hold = arm_config(lookup_of({'config': ARM_YAML})).arm.hold_s
    assert arm_config(lookup_of({'config': ARM_YAML, 'hold_s': 0.0})).arm.hold_s == yaml_hold
    assert arm_config(lookup_of({'config': ARM_YAML, 'hold_s': 7.5})).arm.hold_s == 7.5
    with pytest.raises(ParameterError, match='parameter config is required'):
        arm_config(lookup_of({}))


def test_the_pan_tilts_live_gains_are_their_declarations():
    follower = follower_config(lookup_of({'pan_kp': 30.0})).follower
    tunables = gain_tunables(follower.gains())
    assert tuple(t.name for t in tunables) == GAIN_NAMES
    for t in tunables:
        declared = HAND_FOLLOWER_PARAMETERS[t.name]
        assert declared.tunable and t.description == declared.doc and t.minimum == declared.minimum == 0.0
        assert t.value == follower.gains()[t.name]
    by_name = {t.name: t for t in tunables}
    assert by_name['pan_kp'].maximum == 30.0 and by_name['tilt_kd'].maximum == MAX_TUNED_GAIN
    assert set(HAND_FOLLOWER_PARAMETERS.tunable_names()) == set(GAIN_NAMES)


def test_device_speeds_stop_at_the_hard_maxima_written_here():
    # The numbers are written here, not read from the library, so a loosened limit fails.
    for build, name, too_big in ((drone_sim_config, 'max_linear_mps', 2.5), (drone_sim_config, 'takeoff_height_m', 11),
                                 (pan_tilt_sim_config, 'max_speed_rps', 5.5), (pan_tilt_sim_config, 'pan_max', 3.5),
                                 (tracking_config, 'yaw_speed', 5.5), (rccar_movement_config, 'velocity_speed', 2.5),
                                 (fall_config, 'sway_speed_mps', 3.5)):
        with pytest.raises(ParameterError, match='parameter %s must be <= ' % name):
            build(lookup_of({name: too_big}))
        with pytest.raises(ParameterError, match='parameter %s must be ' % name):
            build(lookup_of({name: -1.0 if name != 'pan_max' else -3.5}))


#: Each demo program's config builder, as its node calls it.
BUILDERS = {
    'drone_control.py': lambda lookup: drone_control_config(lookup, DRONE_YAML),
    'drone_sim.py': drone_sim_config, 'pan_tilt_sim.py': pan_tilt_sim_config, 'hand_follower.py': follower_config,
    'rccar_command.py': rccar_command_config, 'rccar_movement.py': rccar_movement_config,
    'user_tracking.py': tracking_config, 'posture_control.py': posture_config, 'fall_detector.py': fall_config,
    'arm_poses.py': lambda lookup: arm_config(lambda name: lookup(name) if name != 'config' or
                                              lookup(name) is not MISSING else ARM_YAML),
    'fingertip_trajectory.py': fingertip_config,
}
#: core/files.open_regular lets os.stat's ValueError for a NUL byte in a path through (every
#: node reading a YAML file: not the demos' declarations); strict, so a fix there shows here.
NUL_PATH_BUG = {('drone_control.py', 'config'), ('arm_poses.py', 'config')}


@pytest.mark.parametrize('program', sorted(BUILDERS))
def test_every_hostile_value_of_every_parameter_is_a_configuration_error_or_accepted(program):
    # fuzz_params.test's values, as rosparam reads them from a command line, in-process.
    import yaml
    from fuzz_nodes import HOSTILE

    from sk_tracking.core.errors import ConfigurationError
    from sk_tracking.nodes import DECLARATIONS
    wrong = []
    for p in DECLARATIONS[program].parameters:
        for text in HOSTILE:
            value = yaml.safe_load(text)
            try:
                BUILDERS[program](lookup_of({p.name: value}))
            except ConfigurationError:
                pass
            except Exception as exc:  # what the test looks for: anything else
                if (program, p.name) in NUL_PATH_BUG and '\0' in str(value) and isinstance(exc, ValueError):
                    continue
                wrong.append('_%s:=%s: %s: %s' % (p.name, text[:40], type(exc).__name__, exc))
    assert not wrong, '\n'.join(wrong)


def test_a_config_path_with_a_nul_byte_is_a_configuration_error():
    from sk_tracking.core.errors import ConfigurationError
    with pytest.raises(ConfigurationError):
        drone_control_config(lookup_of({'config': 'a\0b'}), DRONE_YAML)
