"""``record`` on real videos with a labels file, and on bags of Holistic messages."""

import csv
import json
import os

import pytest
from media import registry, shared

from sk_tracking import cli
from sk_tracking.data.span_labels import SpanLabels
from sk_tracking.perception.landmarks import Pose
from sk_tracking.perception.layout import NOBODY, Layout
from sk_tracking.perception.source_registry import open_source

ARMS = 'video/arms_up_down_4s__tfjs_pose_1.mp4'


def write_labels(path, rows):
    with open(path, 'w') as f:
        f.write('start_s,end_s,class\n')
        for row in rows:
            f.write('%s,%s,%s\n' % row)
    return str(path)


def expected_labels(video, labels_path):
    """The class of every frame by its video time, read independently of the recorder."""
    spans = SpanLabels.from_csv(labels_path)
    with open_source(video) as source:
        return [spans.label_at(frame.source_time_s) for frame in source]


def read_rows(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def record(*argv):
    return cli.main(['record'] + list(argv))


def test_video_with_labels_writes_only_labelled_spans_in_the_right_classes(tmp_path, capsys):
    video = shared(ARMS)
    # In this clip the arms hang down for the first second and are raised from 1.4 s to 2.3 s.
    labels = write_labels(tmp_path / 'labels.csv', [(0.0, 0.883, 'DOWN'), (1.41, 2.29, 'UP')])
    assert record('--source', video, '--labels', labels, '--project', 'arms', '--data-dir', str(tmp_path),
                  '--solution', 'pose', '--json') == 0
    summary = json.loads(capsys.readouterr().out)
    want = [label for label in expected_labels(video, labels) if label]
    header, rows = read_rows(tmp_path / 'arms.csv')
    assert header == Layout(['pose']).csv_header()
    assert [r[0] for r in rows] == want  # every labelled frame, in order, and nothing else
    assert summary['classes'] == {'DOWN': want.count('DOWN'), 'UP': want.count('UP')}
    # The rows hold the person's real pose: wrists below the shoulders when DOWN, above when UP.
    for row in rows:
        y = [float(v) for v in row[2::4]]  # y of every landmark (y is the 2nd of 4 values)
        wrist_minus_shoulder = y[Pose.LEFT_WRIST] - y[Pose.LEFT_SHOULDER]
        assert (wrist_minus_shoulder > 0) == (row[0] == 'DOWN'), row[0]
    meta = json.load(open(tmp_path / 'arms.json'))
    assert meta['sources'] == [{'name': os.path.basename(video), 'first_row': 0, 'n_rows': len(want),
                                'classes': summary['classes']}]


@pytest.mark.slow
def test_several_videos_append_to_one_project_with_their_sources(tmp_path, capsys):
    arms = shared(ARMS)
    demo = registry('sports2d_demo.mp4')
    labels_a = write_labels(tmp_path / 'a.csv', [(0.2, 0.5, 'STILL')])
    labels_b = write_labels(tmp_path / 'b.csv', [(0.2, 0.8, 'MOVING')])
    written = []
    for video, labels in ((arms, labels_a), (demo, labels_b)):
        assert record('--source', video, '--labels', labels, '--project', 'p', '--data-dir', str(tmp_path),
                      '--solution', 'pose', '--json') == 0
        summary = json.loads(capsys.readouterr().out)
        # every labelled frame is a row, or skipped because MediaPipe found nobody in it
        labelled = sum(1 for x in expected_labels(video, labels) if x)
        assert summary['rows_written'] + summary['skipped'].get(NOBODY, 0) == labelled
        assert summary['rows_written'] >= labelled // 2
        written.append(summary['rows_written'])
    n_a, n_b = written
    meta = json.load(open(tmp_path / 'p.json'))
    assert [(s['name'], s['first_row'], s['n_rows']) for s in meta['sources']] == [
        (os.path.basename(arms), 0, n_a), ('sports2d_demo.mp4', n_a, n_b)]
    _, rows = read_rows(tmp_path / 'p.csv')
    assert [r[0] for r in rows] == ['STILL'] * n_a + ['MOVING'] * n_b
    assert cli.main(['dataset', 'validate', str(tmp_path / 'p.csv')]) == 0


def test_registry_video_with_labels_and_required_parts(tmp_path, capsys):
    """A fresh clone's test: real people in the registry video, holistic, pose required."""
    video = registry('sports2d_demo.mp4')
    labels = write_labels(tmp_path / 'labels.csv', [(0.3, 0.6, 'A'), (1.0, 1.2, 'B')])
    assert record('--source', video, '--labels', labels, '--project', 'demo', '--data-dir', str(tmp_path),
                  '--required-parts', 'pose', '--json') == 0
    summary = json.loads(capsys.readouterr().out)
    want = [x for x in expected_labels(video, labels) if x]
    written = summary['rows_written']
    skipped = summary['skipped'].get('missing pose', 0)
    assert written + skipped == len(want) and written > 0
    header, rows = read_rows(tmp_path / 'demo.csv')
    assert len(header) == 1 + 300 and len(rows) == written
    pose = Layout(['right_hand', 'left_hand', 'pose']).slice_of('pose')
    for row in rows:  # pose was required: no row has an all-zero pose
        assert any(float(v) != 0.0 for v in row[1:][pose])


def test_video_without_labels_or_classes_is_refused(tmp_path, capsys):
    video = registry('sports2d_demo.mp4')
    assert record('--source', video, '--project', 'x', '--data-dir', str(tmp_path)) == 2
    assert 'needs --labels or --classes' in capsys.readouterr().err
    assert not (tmp_path / 'x.csv').exists()


def test_schedule_mode_on_a_video_labels_class_by_class(tmp_path, capsys):
    video = registry('sports2d_demo.mp4')
    assert record('--source', video, '--classes', 'A,B', '--samples-per-class', '3', '--countdown', '0.2',
                  '--project', 's', '--data-dir', str(tmp_path), '--solution', 'pose', '--json') == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    # A frame in which MediaPipe found nobody (it starts cold after each countdown and
    # misses the person at first) gets no label and is not counted: each class still
    # ends with its 3 samples.
    classes = summary['classes']
    assert classes == {'A': 3, 'B': 3}
    assert 'recording A' in captured.err and 'done: A 3, B 3' in captured.err
    _, rows = read_rows(tmp_path / 's.csv')
    assert [r[0] for r in rows] == ['A'] * classes['A'] + ['B'] * classes['B']


# --- bags --------------------------------------------------------------------------

rosbag = pytest.importorskip('rosbag')


def holistic(index, name, layout, t_s, present=None, n_values=None):
    import rospy
    from sk_tracking.msg import Holistic
    msg = Holistic()
    msg.header.stamp = rospy.Time.from_sec(t_s)
    msg.parts = list(layout.parts)
    msg.present = list(present or [True] * len(layout.parts))
    msg.H_Key = [index + k / 1024.0 for k in range(n_values or layout.n_values)]
    msg.Name = name
    return msg


def write_bag(path, messages, topic='/H_Topic'):
    import rospy
    with rosbag.Bag(str(path), 'w') as bag:
        for msg in messages:
            bag.write(topic, msg, msg.header.stamp or rospy.Time.from_sec(1))
    return str(path)


def test_bag_rows_keep_their_recorded_classes(tmp_path, capsys):
    layout = Layout(['right_hand', 'pose'])
    t0 = 1000.0
    msgs = [holistic(i, ('GO', '', 'STOP')[i % 3], layout, t0 + i / 30.0) for i in range(30)]
    msgs.insert(5, holistic(99, 'GO', layout, t0 + 0.17, n_values=10))  # malformed: dropped
    bag = write_bag(tmp_path / 's.bag', msgs, topic='H_Topic')  # rosbag record keeps relative names
    assert record('--source', bag, '--project', 'b', '--data-dir', str(tmp_path), '--json',
                  '--topic', '/H_Topic') == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['classes'] == {'GO': 10, 'STOP': 10}
    assert summary['skipped'] == {'malformed': 1, 'unlabelled': 10}
    header, rows = read_rows(tmp_path / 'b.csv')
    assert header == layout.csv_header()
    assert [float(r[1]) for r in rows] == [float(i) for i in range(30) if i % 3 != 1]
    assert [float(v) for v in rows[-1][1:]] == list(msgs[-1].H_Key)
    assert json.load(open(tmp_path / 'b.json'))['sources'][0]['name'] == 's.bag'


def test_bag_is_relabelled_by_a_labels_file_on_time_since_first_message(tmp_path, capsys):
    layout = Layout(['pose'])
    t0 = 5000.0
    msgs = [holistic(i, 'OLD', layout, t0 + i * 0.1) for i in range(20)]   # 0.0 .. 1.9 s
    bag = write_bag(tmp_path / 's.bag', msgs)
    labels = write_labels(tmp_path / 'l.csv', [(0.25, 0.55, 'UP'), (1.05, 1.25, 'DOWN')])
    assert record('--source', bag, '--labels', labels, '--project', 'r', '--data-dir', str(tmp_path)) == 0
    _, rows = read_rows(tmp_path / 'r.csv')
    # 0.3, 0.4, 0.5 s -> UP; 1.1, 1.2 s -> DOWN.
    assert [(r[0], float(r[1])) for r in rows] == [('UP', 3.0), ('UP', 4.0), ('UP', 5.0),
                                                   ('DOWN', 11.0), ('DOWN', 12.0)]
    assert 'OLD' not in open(tmp_path / 'r.csv').read()


def test_bag_topic_must_exist(tmp_path, capsys):
    bag = write_bag(tmp_path / 's.bag', [holistic(0, 'A', Layout(['pose']), 1.0)], topic='/other')
    assert record('--source', bag, '--project', 'x', '--data-dir', str(tmp_path), '--topic', '/H_Topic') == 2
    assert 'no sk_tracking/Holistic topic /H_Topic (it has: /other)' in capsys.readouterr().err
