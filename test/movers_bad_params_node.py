#!/usr/bin/env python3
"""rostest node: for every node that moves something, each safety parameter set to
infinity, NaN, a negative value and a value past its hard maximum ends the node with exit
code 2 and one fatal line naming the parameter (the safety layer's bounds,
sk_tracking.control.safety). The values past the maxima are written here as numbers, not
read from the library, so a loosened limit fails this test.
"""

import concurrent.futures
import os
import subprocess
import sys
import unittest

import rospkg
import rospy
import rostest

SCRIPTS = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts')
ARM_CONFIG = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'config', 'arm_poses.yaml')
RUN_TIMEOUT_S = 90  # generous for a busy machine; a refused parameter ends a node in about a second
WORKERS = 3

TIMING = {'timeout_s': '2.5', 'rate_hz': '150', 'stop_repeats': '25', 'sync_timeout_s': '700'}

#: script -> (extra arguments, {safety parameter: a value past its hard maximum}).
MOVERS = {
    'robot_control.py': ([], dict(TIMING, max_linear_mps='3.5', max_angular_radps='4.5', linear_speed_mps='3.5',
                                  angular_speed_radps='4.5', max_linear_accel_mps2='6',
                                  max_angular_accel_radps2='25')),
    'fall_detector.py': ([], dict(TIMING, sway_speed_mps='1e6', sway_half_period_s='11')),
    'rccar_movement.py': ([], dict(TIMING, velocity_speed='2.5', direction_speed='4.5', period_s='2.5')),
    'user_tracking.py': ([], dict(TIMING, yaw_speed='5.5', pitch_speed='5.5')),
    'drone_control.py': ([], dict(TIMING, max_linear_mps='1e9', max_angular_rps='3.5')),
    'hand_follower.py': ([], dict(timeout_s='2.5', rate_hz='150', sync_timeout_s='700', max_speed_rps='5.5',
                                  pan_min='-3.5', pan_max='3.5', tilt_min='-3.5', tilt_max='3.5')),
    'arm_poses.py': (['_config:=' + ARM_CONFIG], dict(max_joint_speed_radps='3.5', hold_s='601')),
    'drone_sim.py': ([], dict(max_linear_mps='2.5', max_angular_rps='3.5', cmd_timeout_s='2.5',
                              takeoff_height_m='11')),
    'pan_tilt_sim.py': ([], dict(max_speed_rps='5.5', pan_min='-3.5', pan_max='3.5', tilt_min='-3.5',
                                 tilt_max='3.5')),
    'cmd_vel_mux.py': ([], dict(rate_hz='150', stop_repeats='25')),
    'simulator.py': (['_arm:=false'], dict(max_linear_mps='3.5', max_angular_radps='4.5', cmd_timeout_s='6')),
}
#: Joint limits may be negative: for them -inf stands in for "a negative value".
NEGATIVE_OK = {'pan_min', 'pan_max', 'tilt_min', 'tilt_max'}


def cases():
    for script, (extra, past_max) in sorted(MOVERS.items()):
        for name, too_big in sorted(past_max.items()):
            values = {'inf': '.inf', 'nan': '.nan', 'past_max': too_big}
            if name not in NEGATIVE_OK:
                values['negative'] = '-1'
            else:
                values['-inf'] = '-.inf'
            for label, value in sorted(values.items()):
                yield script, extra, name, label, value


def run(case_index, script, extra, name, value):
    node = 'bad_%s_%d' % (script[:-3], case_index)
    try:
        proc = subprocess.run([sys.executable, os.path.join(SCRIPTS, script), '__name:=' + node,
                               '_%s:=%s' % (name, value)] + extra, capture_output=True, text=True,
                              timeout=RUN_TIMEOUT_S)
    except subprocess.TimeoutExpired as exc:
        return None, 'still running after %d s:\n%s' % (RUN_TIMEOUT_S, (exc.stderr or b'')[-2000:])
    finally:
        if rospy.has_param('/' + node):
            rospy.delete_param('/' + node)
    return proc.returncode, proc.stderr + proc.stdout


class MoversBadParams(unittest.TestCase):
    def test_every_safety_parameter_out_of_bounds_exits_2_naming_it(self):
        all_cases = list(cases())
        with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
            futures = [pool.submit(run, i, script, extra, name, value)
                       for i, (script, extra, name, _, value) in enumerate(all_cases)]
            results = [f.result() for f in futures]
        failures = []
        for (script, _, name, label, value), (code, output) in zip(all_cases, results):
            fatal = [line for line in output.splitlines() if 'bad parameter' in line or 'parameter %s' % name in line]
            if code != 2 or not any('parameter %s' % name in line for line in fatal) or 'Traceback' in output:
                failures.append('%s _%s:=%s (%s): exit %s\n%s' % (script, name, value, label, code, output[-600:]))
        print('movers_bad_params: %d cases, %d failed' % (len(all_cases), len(failures)))
        self.assertEqual(failures, [], '\n\n'.join(failures))


if __name__ == '__main__':
    rospy.init_node('movers_bad_params_test')
    rostest.rosrun('sk_tracking', 'movers_bad_params', MoversBadParams, sys.argv)
