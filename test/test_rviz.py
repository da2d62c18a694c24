"""RViz shows the demo: ``roslaunch sk_tracking demo.launch rviz:=true`` opens RViz with
rviz/sk_tracking.rviz, and under Xvfb (Mesa's softpipe, rviz_view.SOFTWARE_GL) its screen
shows the robot model, the base's path, the skeleton and the annotated image within a
generous deadline.

The demo replays the registry video in video time with a model trained from it (as make
demo does), its drive segments three times over (arms up, out, up again), so that a
slow RViz start on a busy machine still finds the robot driving with the person in view
(a passing run ends long before). The screen is grabbed every half second until it
shows everything (test/rviz_view.py says how each display is recognised); then the
launch is ended as Ctrl-C would. The shot is saved as docs/rviz.png under the test's tmp folder
(tools/rviz_picture.py makes the README's one).
"""

import json
import os
import subprocess

import pytest

import media
import rviz_view

pytestmark = [pytest.mark.system, pytest.mark.skipif(rviz_view.available() is not None, reason=str(rviz_view.available()))]

#: RViz's start-up under software rendering, MediaPipe's and the replay's first seconds,
#: on a 2-core machine running the suite beside other work.
DRAWN_DEADLINE_S = 240


@pytest.fixture(scope='module')
def model_dir(tmp_path_factory):
    data = tmp_path_factory.mktemp('rviz_model')
    rviz_view.train_demo_model(media.registry('sports2d_demo.mp4'), str(data))
    return data


def long_performance(path):
    """config/demo_performance.yaml with its drive segments three times over, written to ``path``."""
    from sk_tracking.core.config_files import load_yaml
    config = os.path.join(media.ROOT, 'config', 'demo_performance.yaml')
    performance = load_yaml(config, 'performance')
    performance['video'] = media.registry('sports2d_demo.mp4')
    first, drive, rest = performance['segments'][:1], performance['segments'][1:4], performance['segments'][4:]
    performance['segments'] = first + drive * 3 + rest
    path.write_text(json.dumps(performance))  # JSON is YAML
    return str(path)


def nodes(name, *args):
    out = subprocess.run(['roslaunch', '--nodes', 'sk_tracking', name] + list(args), capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return set(out.stdout.split())


def test_rviz_is_off_by_default_and_rviz_true_adds_the_viewer():
    assert not {'/rviz', '/odom_path', '/camera_frame'} & nodes('demo.launch', 'model:=m')
    assert {'/rviz', '/odom_path', '/camera_frame'} <= nodes('demo.launch', 'model:=m', 'rviz:=true')
    assert not {'/rviz', '/odom_path'} & nodes('sim.launch')
    viewer = nodes('sim.launch', 'rviz:=true')
    assert {'/rviz', '/odom_path'} <= viewer and '/camera_frame' not in viewer  # no camera in the simulator alone


def test_rviz_draws_the_robot_path_skeleton_and_image(tmp_path, model_dir):
    log = tmp_path / 'roslaunch.log'
    with rviz_view.Xvfb() as screen:
        env = screen.env()
        env.update(ROS_HOME=str(tmp_path / 'ros_home'), GLOG_minloglevel='2', MPLBACKEND='Agg')
        proc = rviz_view.start_launch(
            ['roslaunch', '-p', str(rviz_view.free_port()), 'sk_tracking', 'demo.launch', 'rviz:=true', 'model:=demo',
             'data_dir:=%s' % model_dir, 'out_dir:=%s' % (tmp_path / 'demo'),
             'performance:=%s' % long_performance(tmp_path / 'performance.yaml')], env, log)
        try:
            seen = rviz_view.watch(screen, proc, DRAWN_DEADLINE_S)
        finally:
            code = rviz_view.stop(proc)
    if seen.window is not None:
        rviz_view.save_png(seen.window, str(tmp_path / 'last_shot.png'))
    assert seen.drawn is not None, ('RViz did not show robot, path, skeleton and image within %d s (%d shots; '
                                    'the last with RViz on screen, in %s/last_shot.png: %s); roslaunch exit %s:\n%s'
                                    % (DRAWN_DEADLINE_S, seen.shots, tmp_path, seen.window_found, proc.returncode,
                                       rviz_view.tail(log)))
    rviz_view.save_png(seen.drawn, str(tmp_path / 'docs' / 'rviz.png'))
    assert code == 0, rviz_view.tail(log)
