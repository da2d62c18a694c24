#!/usr/bin/env python3
"""Makes docs/rviz.png, the README's "In RViz" picture, from registry media only.

Records and trains the demo's model from the Sports2D video that make setup fetched
(.cache/media), then runs ``roslaunch sk_tracking demo.launch rviz:=true`` (the whole
performance, in video time) under Xvfb with Mesa's software OpenGL, grabs the screen
every half second, and keeps the last shot that shows everything the config draws (the
robot, its path, the skeleton and the annotated image: test/rviz_view.py): the base's
whole path before the person leaves. Everything else goes to a temporary folder.

    source env.sh && python tools/rviz_picture.py [--out docs/rviz.png] [--keep DIR]
"""

import argparse
import os
import shutil
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'test'))
import rviz_view  # noqa: E402  (test/: Xvfb, screen grabs, what a shot shows)
from media import REGISTRY_MEDIA  # noqa: E402

DEADLINE_S = 900


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--out', default=os.path.join(ROOT, 'docs', 'rviz.png'), help='the PNG to write')
    parser.add_argument('--keep', help='keep the run (model, logs, demo results, last shot) in this folder')
    args = parser.parse_args(argv)
    problem = rviz_view.available()
    if problem:
        parser.error(problem)
    video = os.path.join(REGISTRY_MEDIA, 'sports2d_demo.mp4')
    if not os.path.isfile(video):
        parser.error('%s missing: run make setup, which fetches it from a package registry' % video)
    work = args.keep or tempfile.mkdtemp(prefix='sk_tracking_rviz_picture_')
    os.makedirs(work, exist_ok=True)
    try:
        data = os.path.join(work, 'data')
        print('recording and training the demo model in %s' % data)
        rviz_view.train_demo_model(video, data)
        log = os.path.join(work, 'roslaunch.log')
        with rviz_view.Xvfb() as screen:
            env = screen.env()
            env.update(ROS_HOME=os.path.join(work, 'ros_home'), GLOG_minloglevel='2', MPLBACKEND='Agg')
            print('demo.launch rviz:=true on display %s (log: %s)' % (screen.display, log))
            proc = rviz_view.start_launch(
                ['roslaunch', '-p', str(rviz_view.free_port()), 'sk_tracking', 'demo.launch', 'rviz:=true',
                 'model:=demo', 'data_dir:=' + data, 'out_dir:=' + os.path.join(work, 'demo')], env, log)
            try:
                seen = rviz_view.watch(screen, proc, DEADLINE_S, until_end=True)
            finally:
                code = rviz_view.stop(proc)
        if seen.window is not None:
            rviz_view.save_png(seen.window, os.path.join(work, 'last_shot.png'))
        if code != 0 or seen.drawn is None:
            print('no picture: roslaunch exit %s, %d shots, the last with RViz on screen showed %s\n%s'
                  % (code, seen.shots, seen.window_found, rviz_view.tail(log)), file=sys.stderr)
            return 1
        rviz_view.save_png(seen.drawn, args.out)
        print('%s: %s (%d shots, first full one after %.0f s)' % (args.out, seen.drawn_found, seen.shots,
                                                                   seen.first_drawn_s))
        return 0
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == '__main__':
    sys.exit(main())
