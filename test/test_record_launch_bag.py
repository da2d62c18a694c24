"""record.launch bag:=true (issue #17): the bag goes under the data directory, and a project
name that would put it outside is refused before anything is written."""

import glob
import os

import pytest
from test_launch_files import DEADLINE_S, ROOT, master, run  # noqa: F401  (master is a fixture)


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


@pytest.fixture(scope='module')
def video():
    path = os.path.join(os.environ.get('SK_TRACKING_MEDIA', os.path.join(ROOT, '.cache', 'media')), 'sports2d_demo.mp4')
    if not os.path.exists(path):
        pytest.skip('registry media absent (make setup fetches sports2d_demo.mp4)')
    return path


def record(master, video, data, project):  # noqa: F811
    return run(['roslaunch', 'sk_tracking', 'record.launch', 'source:=' + video, 'classes:=A',
                'samples_per_class:=5', 'countdown:=0.3', 'project:=' + project, 'bag:=true',
                'data_dir:=%s' % data], master, DEADLINE_S)


def test_the_bag_is_written_under_the_data_directory(master, video, tmp_path):  # noqa: F811
    data = tmp_path / 'data'
    out = record(master, video, data, 'p')
    assert out.returncode == 0, (out.stdout + out.stderr)[-3000:]
    assert len(glob.glob(str(data / 'p_*.bag'))) == 1, os.listdir(str(data))


def test_a_project_that_leaves_the_data_directory_writes_no_bag_anywhere(master, video, tmp_path):  # noqa: F811
    data = tmp_path / 'data'
    data.mkdir()
    out = record(master, video, data, '../leak')
    text = out.stdout + out.stderr
    assert 'project' in text and 'bag_recorder' in text, text[-3000:]
    leaked = glob.glob(str(tmp_path / 'leak*')) + glob.glob(str(data / '**' / '*.bag*'), recursive=True)
    assert leaked == [], leaked
