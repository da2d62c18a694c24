"""``python -m sk_tracking evaluate`` on real media, against frames counted by hand.

Every figure asserted here was counted by looking at the frames (see the comments):

- an image folder of real photos (../shared/media and the registry's astronaut), image i
  at i s, judged by the arm rules: what each photo shows, and what the rules say of it;
- the registry's jumping-jack video (Sports2D, the demo's crop), its labelled spans
  (config/demo_labels.csv) renamed to the arm rules' classes;
- bags: the folder's photos as sensor_msgs/Image and CompressedImage (MediaPipe runs),
  and their landmarks as sk_tracking/Holistic messages (no MediaPipe), plus one
  malformed message.

MediaPipe runs once per input (module fixtures); the argument checks stop before it.
"""

import json
import os
import shutil

import cv2
import media
import pytest

from sk_tracking import cli
from sk_tracking.learning import contact_sheet

DEMO_LABELS = os.path.join(media.ROOT, 'config', 'demo_labels.csv')

#: The folder, in name order (image i at i s with --fps 1): photo, what the person does,
#: what the arm rules say (looked at: tfjs and Sports2D stills, the wave, the astronaut).
PHOTOS = (
    ('body/arms_down__tfjs_pose1_f10.jpg', 'NORMAL', 'NORMAL'),
    ('body/arms_up__tfjs_pose1_f60.jpg', 'ALL_HANDS_UP', 'ALL_HANDS_UP'),
    ('body/arms_out_full_body__tfjs.jpg', 'nothing', ''),       # arms straight out: no arm pose
    # his left arm up; MediaPipe's one pose lands mostly on the seated man (the sheet shows it)
    ('body/one_arm_up_wave__tfjs.jpg', 'LEFT_UP', ''),
    ('hands/fist__tfjs_asl_f250.jpg', 'NORMAL', None),          # a hand only: nobody (no pose)
    ('hands/open_palm_two_hands__tfjs.jpg', 'ALL_HANDS_UP', None),  # two hands, no body: nobody
    ('hands/index_up__tfjs_asl_f150.jpg', '', None),            # outside every span: never judged
    ('registry:astronaut.png', 'nothing', ''),                  # arms out of view: no pose of the arms
    ('body/arms_down__sports2d_f0.jpg', 'NORMAL', 'NORMAL'),
    ('body/arms_up__sports2d_f54.jpg', 'ALL_HANDS_UP', 'ALL_HANDS_UP'),
    ('body/arms_out__sports2d_f15.jpg', 'nothing', ''),
)

#: Counted from PHOTOS: labelled, nobody, right, wrong per class (first appearance order).
FOLDER_CLASSES = {
    'NORMAL': {'labelled': 3, 'nobody': 1, 'scored': 2, 'right': 2, 'wrong': 0, 'accuracy': 1.0},
    'ALL_HANDS_UP': {'labelled': 3, 'nobody': 1, 'scored': 2, 'right': 2, 'wrong': 0, 'accuracy': 1.0},
    'nothing': {'labelled': 3, 'nobody': 0, 'scored': 3, 'right': 3, 'wrong': 0, 'accuracy': 1.0},
    'LEFT_UP': {'labelled': 1, 'nobody': 0, 'scored': 1, 'right': 0, 'wrong': 1, 'accuracy': 0.0},
}
FOLDER_CONFUSION = {'rows': ['NORMAL', 'ALL_HANDS_UP', 'nothing', 'LEFT_UP'],
                    'columns': ['NORMAL', 'ALL_HANDS_UP', 'LEFT_UP', 'nothing'],
                    'counts': [[2, 0, 0, 0], [0, 2, 0, 0], [0, 0, 0, 3], [0, 0, 0, 1]]}


def photo_path(rel):
    if rel.startswith('registry:'):
        return media.registry(rel.split(':', 1)[1])
    return media.shared(rel)


def write_labels(path, labels, duration_s=1.0):
    """One span per labelled image (image i: i .. i + duration_s)."""
    rows = ['start_s,end_s,class'] + ['%g,%g,%s' % (i * duration_s, (i + 1) * duration_s, c)
                                      for i, c in enumerate(labels) if c]
    path.write_text('\n'.join(rows) + '\n')
    return str(path)


def run_cli(capsys, *argv):
    code = cli.main(['evaluate'] + [str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope='module')
def folder(tmp_path_factory):
    """The photo folder and its labels."""
    root = tmp_path_factory.mktemp('photos')
    images = root / 'images'
    images.mkdir()
    for i, (rel, _, _) in enumerate(PHOTOS):
        src = photo_path(rel)
        shutil.copy(src, str(images / ('%02d_%s' % (i, os.path.basename(src)))))
    labels = write_labels(root / 'labels.csv', [label for _, label, _ in PHOTOS])
    return str(images), labels, root


@pytest.fixture(scope='module')
def folder_run(folder):
    images, labels, root = folder
    data = root / 'data'
    code = cli.main(['evaluate', images, '--labels', labels, '--rules', 'arm', '--data-dir', str(data),
                     '--json', 'folder.json', '--contact-sheet', 'folder.png'])
    return code, json.loads((data / 'folder.json').read_text()), str(data / 'folder.png')


def test_folder_figures_are_the_hand_counted_ones(folder_run):
    code, summary, _ = folder_run
    assert code == 0
    assert summary['classes'] == FOLDER_CLASSES
    assert summary['confusion'] == FOLDER_CONFUSION
    assert (summary['frames_read'], summary['unlabelled'], summary['labelled'], summary['nobody'],
            summary['scored'], summary['right'], summary['wrong']) == (11, 1, 10, 2, 8, 7, 1)
    assert summary['accuracy'] == 0.875
    assert summary['nobody_reasons'] == {'missing pose': 2}
    assert [(m['frame'], m['expected'], m['found']) for m in summary['misread']] == [(3, 'LEFT_UP', 'nothing')]
    assert summary['judged_by'] == 'rules arm'


def sheet_tiles(png, n_expected):
    """Opens a contact sheet and counts its filled cells; checks its size for ``n_expected`` tiles."""
    sheet = cv2.imread(png)
    assert sheet is not None, png
    assert sheet.shape[1::-1] == contact_sheet.sheet_size(n_expected)
    rows, cols = contact_sheet.sheet_grid(n_expected)
    filled = 0
    for cell in range(rows * cols):
        x, y = contact_sheet.tile_origin(cell, cols)
        patch = sheet[y:y + contact_sheet.TILE_SIZE[1], x:x + contact_sheet.TILE_SIZE[0]]
        filled += not (patch == contact_sheet.SHEET_BACKGROUND).all()
        # the expected/found box (red) is drawn on every tile
        if cell < n_expected:
            assert ((patch[..., 2] > 120) & (patch[..., 0] < 60)).sum() > 200, cell
    return filled


def test_folder_contact_sheet_has_one_tile_per_misread_frame(folder_run):
    assert sheet_tiles(folder_run[2], 1) == 1


def test_folder_prints_the_table(capsys, folder):
    """Printed figures (no outputs, so nothing is written): the table and the nobody line."""
    images, labels, root = folder
    code, out, err = run_cli(capsys, images, '--labels', labels, '--rules', 'arm', '--data-dir', root / 'd2')
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0] == 'rules arm on %s' % images
    assert lines[1].split() == ['class', 'labelled', 'nobody', 'right', 'wrong', 'accuracy']
    assert ['overall', '10', '2', '7', '1', '0.875'] in [line.split() for line in lines]
    assert 'nobody found in 2 labelled frames, not scored (missing pose 2): the robot would stop there' in out
    assert not (root / 'd2').exists()


# --- the video -----------------------------------------------------------------------------

#: config/demo_labels.csv's classes as the arm rules name them (OUT: arms out, no arm pose).
ARM_NAMES = {'DOWN': 'NORMAL', 'UP': 'ALL_HANDS_UP', 'OUT': 'nothing'}


@pytest.fixture(scope='module')
def video_run(tmp_path_factory):
    video = media.registry('sports2d_demo.mp4')
    root = tmp_path_factory.mktemp('video')
    with open(DEMO_LABELS) as f:
        text = f.read()
    for old, new in ARM_NAMES.items():
        text = text.replace(',' + old + '\n', ',' + new + '\n')
    (root / 'labels.csv').write_text(text)
    data = root / 'data'
    code = cli.main(['evaluate', video, '--roi', '350,0,650,500', '--labels', str(root / 'labels.csv'),
                     '--rules', 'arm', '--data-dir', str(data), '--json', 'video.json', '--contact-sheet', 'video.png'])
    return code, json.loads((data / 'video.json').read_text()), str(data / 'video.png'), str(root / 'labels.csv')


@pytest.mark.slow
def test_video_figures_are_the_hand_counted_ones(video_run):
    """30 frames/s: DOWN 0-0.25 s is frames 0-7, 1.217-1.517 s frames 37-45, 2.45-3.417 s
    frames 74-102 (46); UP 0.583-1.0 frames 18-29 and 1.733-2.183 frames 52-65 (26); OUT
    frames 12-15, 31-34, 49-51, 66-69 (15). Looked at: every frame shows the person; the
    rules give nothing on the first frame of two spans, where the arms are still moving:
    frame 18 (arms rising, just above the shoulders) and frame 37 (arms half down)."""
    code, summary = video_run[:2]
    assert code == 0
    assert summary['classes'] == {
        'NORMAL': {'labelled': 46, 'nobody': 0, 'scored': 46, 'right': 45, 'wrong': 1, 'accuracy': 0.9783},
        'nothing': {'labelled': 15, 'nobody': 0, 'scored': 15, 'right': 15, 'wrong': 0, 'accuracy': 1.0},
        'ALL_HANDS_UP': {'labelled': 26, 'nobody': 0, 'scored': 26, 'right': 25, 'wrong': 1, 'accuracy': 0.9615},
    }
    assert summary['confusion']['columns'] == ['NORMAL', 'ALL_HANDS_UP', 'nothing']
    assert summary['confusion']['counts'] == [[45, 0, 1], [0, 0, 15], [0, 25, 1]]
    assert [(m['frame'], m['expected']) for m in summary['misread']] == [(18, 'ALL_HANDS_UP'), (37, 'NORMAL')]
    assert (summary['frames_read'], summary['unlabelled'], summary['nobody']) == (103, 16, 0)


def test_video_contact_sheet_has_one_tile_per_misread_frame(video_run):
    assert sheet_tiles(video_run[2], 2) == 2


# --- bags ----------------------------------------------------------------------------------

def write_bag(path, messages):
    """``messages``: (topic, msg, t_s); header stamps set to t_s + 100 (a bag starts anywhere)."""
    import rosbag
    import rospy
    with rosbag.Bag(str(path), 'w') as bag:
        for topic, msg, t_s in messages:
            msg.header.stamp = rospy.Time.from_sec(100.0 + t_s)
            bag.write(topic, msg, t=rospy.Time.from_sec(200.0 + t_s))
    return str(path)


def image_message(image, compressed):
    from sensor_msgs.msg import CompressedImage, Image
    if compressed:
        msg = CompressedImage(format='png')
        msg.data = cv2.imencode('.png', image)[1].tobytes()
        return msg
    rgb = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
    msg = Image(height=rgb.shape[0], width=rgb.shape[1], encoding='rgb8', step=rgb.shape[1] * 3)
    msg.data = rgb.tobytes()
    return msg


@pytest.fixture(scope='module')
def video_labels(video_run):
    return video_run[3]


@pytest.mark.parametrize('compressed', [False, True], ids=['Image', 'CompressedImage'])
def test_bag_of_images_gives_the_videos_figures(video_labels, tmp_path, capsys, compressed):
    """The video's first 30 frames (the demo's crop) as Image (rgb8) or CompressedImage
    (PNG) messages 1/30 s apart: MediaPipe sees what it saw in the video, so the counts of
    frames 0-29 are the video's (DOWN 0-7, OUT 12-15, UP 18-29 with frame 18 misread)."""
    cap = cv2.VideoCapture(media.registry('sports2d_demo.mp4'))
    messages = []
    for i in range(30):
        ok, image = cap.read()
        assert ok
        messages.append(('/camera/image_raw', image_message(image[0:500, 350:1000], compressed), i / 30.0))
    cap.release()
    bag = write_bag(tmp_path / 'images.bag', messages)
    code, out, err = run_cli(capsys, bag, '--labels', video_labels, '--rules', 'arm', '--data-dir', tmp_path,
                             '--json', 'bag.json')
    assert code == 0, err
    summary = json.loads((tmp_path / 'bag.json').read_text())
    assert summary['classes'] == {
        'NORMAL': {'labelled': 8, 'nobody': 0, 'scored': 8, 'right': 8, 'wrong': 0, 'accuracy': 1.0},
        'nothing': {'labelled': 4, 'nobody': 0, 'scored': 4, 'right': 4, 'wrong': 0, 'accuracy': 1.0},
        'ALL_HANDS_UP': {'labelled': 12, 'nobody': 0, 'scored': 12, 'right': 11, 'wrong': 1, 'accuracy': 0.9167},
    }
    assert [(m['frame'], m['expected'], m['found']) for m in summary['misread']] == [(18, 'ALL_HANDS_UP', 'nothing')]
    assert (summary['frames_read'], summary['unlabelled']) == (30, 6)


def holistic_message(layout, landmarks, width, height):
    from sk_tracking.msg import Holistic
    h_key, present = layout.pack(landmarks)
    return Holistic(H_Key=h_key.tolist(), parts=list(layout.parts), present=list(present), width=width,
                    height=height, Name='')


def test_bag_of_holistic_messages_needs_no_mediapipe(folder, tmp_path, capsys, monkeypatch):
    """The folder's landmarks as H_Topic messages (one a malformed one, counted with nobody)."""
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.layout import Layout
    images, labels, _ = folder
    layout = Layout(('right_hand', 'left_hand', 'pose'))
    messages = []
    with LandmarkDetector('holistic', layout.parts, static_image_mode=True) as mp:
        for i, name in enumerate(sorted(os.listdir(images))):
            det = mp.process(cv2.imread(os.path.join(images, name)))
            messages.append(('H_Topic', holistic_message(layout, det.landmarks, det.width, det.height), float(i)))
    bad = holistic_message(layout, {}, 640, 480)
    bad.H_Key = bad.H_Key[:-4]  # short: malformed
    messages.insert(1, ('H_Topic', bad, 0.5))
    bag = write_bag(tmp_path / 'holistic.bag', messages)
    import sk_tracking.commands.evaluate as command

    def no_mediapipe(*args, **kwargs):
        raise AssertionError('a Holistic bag needs no MediaPipe')
    monkeypatch.setattr(command, 'LandmarkDetector', no_mediapipe)
    code, out, err = run_cli(capsys, bag, '--labels', labels, '--rules', 'arm', '--data-dir', tmp_path,
                             '--json', 'h.json', '--contact-sheet', 'h.png')
    assert code == 0, err
    summary = json.loads((tmp_path / 'h.json').read_text())
    # Holistic's pose on these photos gives the arm rules the Pose solution's answers.
    normal = dict(FOLDER_CLASSES['NORMAL'], labelled=4, nobody=2)  # + the malformed message at 0.5 s
    assert summary['classes'] == dict(FOLDER_CLASSES, NORMAL=normal)
    assert summary['nobody_reasons'] == {
        'malformed: H_Key has 296 values, layout right_hand,left_hand,pose needs 300': 1, 'missing pose': 2}
    assert sheet_tiles(str(tmp_path / 'h.png'), 1) == 1


# --- refusals: one line, exit 2, before any work -------------------------------------------

@pytest.mark.parametrize('argv, message', [
    ([], 'give exactly one of --rules'),
    (['--rules', 'arm', '--model', 'demo'], 'give exactly one of --rules'),
    (['--rules', 'rccar'], "unknown rule set 'rccar'"),
    (['--rules', 'arm', '--labels', '/nonexistent/labels.csv'], '/nonexistent/labels.csv'),
])
def test_bad_arguments_exit_2_with_one_line(folder, capsys, argv, message):
    images, labels, root = folder
    if '--labels' not in argv:
        argv = argv + ['--labels', labels]
    code, out, err = run_cli(capsys, images, '--data-dir', root / 'unused', *argv)
    assert code == 2 and out == ''
    assert len(err.strip().splitlines()) == 1 and message in err, err


def test_missing_labels_exit_2_with_one_line(folder, capsys):
    images, _, root = folder
    code, _, err = run_cli(capsys, images, '--rules', 'arm', '--data-dir', root / 'unused')
    assert code == 2 and err.strip() == 'sk_tracking evaluate: --labels LABELS.csv is required (start_s,end_s,class rows)'


def test_labels_that_match_no_frame_exit_2(folder, tmp_path, capsys):
    images, _, _ = folder
    labels = tmp_path / 'late.csv'
    labels.write_text('start_s,end_s,class\n60,70,NORMAL\n')
    code, _, err = run_cli(capsys, images, '--labels', labels, '--rules', 'arm', '--data-dir', tmp_path,
                           '--json', 'x.json')
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert 'no frame of %s lies inside a labelled span (11 frames read' % images in err
    assert not (tmp_path / 'x.json').exists()


@pytest.mark.parametrize('which', ['labels', 'source', 'folder'])
def test_outputs_never_overwrite_the_inputs(folder, tmp_path, capsys, which):
    images, labels, _ = folder
    labels_copy = tmp_path / 'labels.csv'
    shutil.copy(labels, str(labels_copy))
    video = tmp_path / 'clip.mp4'
    shutil.copy(media.registry('sports2d_demo.mp4'), str(video))
    source, out = {'labels': (images, str(labels_copy)), 'source': (str(video), str(video)),
                   'folder': (images, os.path.join(images, 'sheet.png'))}[which]
    before = {p: open(p, 'rb').read() for p in (str(labels_copy), str(video))}
    flag = '--contact-sheet' if which == 'folder' else '--json'
    code, _, err = run_cli(capsys, source, '--labels', labels_copy, '--rules', 'arm', '--data-dir', '/',
                           flag, out)
    assert code == 2 and 'would overwrite' in err and len(err.strip().splitlines()) == 1, err
    assert {p: open(p, 'rb').read() for p in before} == before
    assert 'sheet.png' not in os.listdir(images)


def test_outputs_stay_inside_the_data_directory(folder, tmp_path, capsys):
    images, labels, _ = folder
    code, _, err = run_cli(capsys, images, '--labels', labels, '--rules', 'arm', '--data-dir', tmp_path / 'data',
                           '--json', str(tmp_path / 'elsewhere.json'))
    assert code == 2 and 'outside the data directory' in err
    assert not (tmp_path / 'elsewhere.json').exists()


def test_json_and_sheet_must_be_two_files(folder, tmp_path, capsys):
    images, labels, _ = folder
    code, _, err = run_cli(capsys, images, '--labels', labels, '--rules', 'arm', '--data-dir', tmp_path,
                           '--json', 'same', '--contact-sheet', 'same')
    assert code == 2 and 'two files' in err


def test_a_model_on_a_holistic_bag(tmp_path, capsys):
    """--model: a bundle trained on synthetic poses, judged on other rows of the same poses
    (1 s each: GO, LEFT, STOP), and one message with nobody in it inside the GO span."""
    import synthetic
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.models_folder import models_dir
    from sk_tracking.learning.training import train
    result = train(synthetic.dataset(), algorithms='lr')
    Bundle.from_training(result).save(os.path.join(models_dir(str(tmp_path)), 'poses'))
    X, y = synthetic.rows(per_class=4, seed=0)  # the training templates, new noise
    layout = synthetic.POSE
    messages, t = [], 0.0
    for row, name in zip(X, y):
        messages.append(('H_Topic', holistic_message(layout, layout.unpack(row), 640, 480), t))
        t += 0.25
    messages.insert(1, ('H_Topic', holistic_message(layout, {'pose': None}, 640, 480), 0.1))
    bag = write_bag(tmp_path / 'poses.bag', messages)
    labels = tmp_path / 'labels.csv'
    labels.write_text('start_s,end_s,class\n0,1,GO\n1,2,LEFT\n2,3,STOP\n')
    code, out, err = run_cli(capsys, bag, '--labels', labels, '--model', 'poses', '--data-dir', tmp_path,
                             '--threshold', '0', '--json', 'm.json')
    assert code == 0, err
    summary = json.loads((tmp_path / 'm.json').read_text())
    assert out.splitlines()[0] == 'model poses.skbundle on %s' % bag
    assert summary['nobody_reasons'] == {'missing pose': 1}
    assert {c: (r['labelled'], r['right']) for c, r in summary['classes'].items()} == {
        'GO': (5, 4), 'LEFT': (4, 4), 'STOP': (4, 4)}
    assert summary['accuracy'] == 1.0


@pytest.mark.parametrize('target', ['proj.csv', 'proj.json', 'models/other.skbundle'])
def test_outputs_never_replace_a_projects_files_or_a_model(folder, tmp_path, capsys, target):
    """The JSON aimed at a project's dataset or metadata, or at another model's bundle:
    refused in one line, the file untouched (data.project.check_outputs)."""
    images, labels, _ = folder
    data = tmp_path / 'data'
    (data / 'models').mkdir(parents=True)
    (data / 'proj.csv').write_text('class,x1,y1,z1,v1\nGO,0.1,0.2,0.0,1.0\n')
    (data / 'proj.json').write_text('{"format": 1}\n')
    (data / 'models' / 'other.skbundle').write_bytes(b'PK\x05\x06' + b'\0' * 18)
    before = {p: p.read_bytes() for p in (data / 'proj.csv', data / 'proj.json', data / 'models' / 'other.skbundle')}
    code, _, err = run_cli(capsys, images, '--labels', labels, '--rules', 'arm', '--data-dir', str(data),
                           '--json', target)
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert {p: p.read_bytes() for p in before} == before
