"""The main job's run summary: distances, headings, gestures, and the files it writes."""

import json
import math

import pytest

from sk_tracking.demo.report import RunLog, unwrap_angles, yaw_from_quaternion


def drive_square_log():
    """1 m forward along x, a quarter turn left, 1 m along y."""
    log = RunLog()
    t = 0.0
    for i in range(11):
        log.add_pose(t, i * 0.1, 0.0, 0.0)
        log.add_gesture(t, 'UP', 'GO', 0.9)
        t += 0.1
    for i in range(1, 11):
        log.add_pose(t, 1.0, 0.0, math.pi / 2 * i / 10)
        log.add_gesture(t, 'OUT', 'LEFT', 0.8)
        t += 0.1
    for i in range(1, 11):
        log.add_pose(t, 1.0, i * 0.1, math.pi / 2)
        log.add_gesture(t, 'UP', 'GO', 0.9)
        t += 0.1
    log.add_gesture(t, 'DOWN', 'STOP', 0.95)
    for i in range(30):
        log.add_frame(i / 10.0, i < 25)
    return log


def test_distance_displacement_and_heading():
    s = drive_square_log().summary()
    assert s['distance_m'] == pytest.approx(2.0, abs=1e-6)
    assert s['displacement_m'] == [1.0, 1.0]
    assert s['heading_change_deg'] == pytest.approx(90.0, abs=0.1)


def test_gestures_and_action_episodes_are_counted():
    s = drive_square_log().summary()
    assert s['gestures_seen'] == {'UP': 21, 'OUT': 10, 'DOWN': 1}
    assert s['action_episodes'] == {'GO': 2, 'LEFT': 1, 'STOP': 1}


def test_frames_and_rate():
    s = drive_square_log().summary()
    assert s['frames'] == 30
    assert s['frames_with_person'] == 25
    assert s['frames_per_s'] == pytest.approx(10.0, abs=0.1)


def test_heading_unwraps_across_pi():
    yaws = [3.0, -3.0, -2.5]  # crossing +pi counter-clockwise
    out = unwrap_angles(yaws)
    assert out[1] == pytest.approx(2 * math.pi - 3.0)
    assert all(b > a for a, b in zip(out, out[1:]))


def test_yaw_from_quaternion():
    half = math.pi / 4
    assert yaw_from_quaternion(0, 0, math.sin(half), math.cos(half)) == pytest.approx(math.pi / 2)


def test_action_at_follows_the_newest_gesture():
    log = drive_square_log()
    assert log.action_at(-1.0) == ''
    assert log.action_at(1.5) == 'LEFT'
    assert log.action_at(99) == 'STOP'


def test_write_produces_summary_files_and_a_png(tmp_path):
    text = drive_square_log().write(str(tmp_path), extra_lines=['demo on a test log'])
    assert text.splitlines()[0] == 'demo on a test log'
    assert 'heading changed +90 deg' in text
    assert json.loads((tmp_path / 'summary.json').read_text())['distance_m'] == pytest.approx(2.0)
    png = (tmp_path / 'path.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 10000


def test_empty_log_summarises_to_zeros(tmp_path):
    s = RunLog().summary()
    assert s['frames'] == 0 and s['distance_m'] == 0.0 and s['gestures_seen'] == {}
    RunLog().write(str(tmp_path))
    assert (tmp_path / 'path.png').exists()


def square_plan():
    from sk_tracking.control.planned_path import PlannedSegment
    return [PlannedSegment('go', 'UP', 'GO', 0.0, 1.1, 1.0, 0.0, (1.0, 0.0, 0.0)),
            PlannedSegment('turn', 'OUT', 'LEFT', 1.1, 2.1, 0.0, 90.0, (1.0, 0.0, math.pi / 2)),
            PlannedSegment('go', 'UP', 'GO', 2.1, 3.1, 1.0, 0.0, (1.0, 1.0, math.pi / 2))]


def test_driven_segments_sit_beside_the_planned_ones():
    log = drive_square_log()
    log.plan = square_plan()
    segments = log.summary()['segments']
    assert [s['name'] for s in segments] == ['go', 'turn', 'go']
    assert [s['planned_distance_m'] for s in segments] == [1.0, 0.0, 1.0]
    assert [s['distance_m'] for s in segments] == pytest.approx([1.0, 0.0, 1.0], abs=0.11)
    assert [s['heading_deg'] for s in segments] == pytest.approx([0.0, 90.0, 0.0], abs=10.0)
    text = log.summary_text()
    assert 'planned' in text and 'drove m' in text and 'turn' in text


def test_without_a_plan_there_are_no_segments_and_the_old_keys_stay():
    s = drive_square_log().summary()
    assert s['segments'] == []
    assert {'frames', 'distance_m', 'heading_change_deg', 'gestures_seen'} <= set(s)


def test_write_keeps_every_event_to_compare_runs(tmp_path):
    log = drive_square_log()
    log.plan = square_plan()
    log.write(str(tmp_path))
    events = json.loads((tmp_path / 'run_log.json').read_text())
    assert len(events['poses']) == 31 and len(events['frames']) == 30 and len(events['gestures']) == 32
    assert log.planned_polyline() == [(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 1.0)]


TRAIN_REPORT = {'algorithms': {'lr': {'accuracy': 1.0}, 'rf': {'accuracy': 0.9}}, 'chosen': 'lr',
                'classes': ['DOWN', 'OUT', 'UP'], 'n_train': 42, 'n_test': 18}
HELD_BACK = {'accuracy': 0.8148, 'scored': 27, 'right': 22, 'nobody': 0, 'labelled': 27}


def test_model_figures_sit_beside_the_existing_keys(tmp_path):
    from sk_tracking.demo.report import model_figures
    plain = drive_square_log().summary()
    log = drive_square_log()
    log.model = model_figures(TRAIN_REPORT, HELD_BACK)
    s = log.summary()
    assert {k: s[k] for k in plain} == plain  # every existing key unchanged
    assert {k: s[k] for k in set(s) - set(plain)} == {
        'training_accuracy': 1.0, 'training_test_frames': 18, 'held_back_accuracy': 0.8148,
        'held_back_frames': 27, 'held_back_right': 22, 'held_back_nobody': 0}
    text = log.write(str(tmp_path))
    assert 'model: accuracy 1.000 on 18 test frames split at random from its recording' in text
    assert 'accuracy 0.815 on those 27 held-back frames it never saw (22 right; 0 without' in text
    assert json.loads((tmp_path / 'summary.json').read_text())['held_back_accuracy'] == 0.8148


def test_no_model_figures_no_model_lines():
    from sk_tracking.demo.report import model_figures
    assert model_figures() == {}
    assert 'model:' not in drive_square_log().summary_text()
