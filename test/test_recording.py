"""The class-by-class recording schedule, its declared defaults in ``record``, and the LABELS.csv spans (no ROS)."""

import pytest

from sk_tracking import cli
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.data.recording_schedule import (DONE, RECORDING, SCHEDULE_PARAMETERS, RecordingSchedule, parse_classes,
                                                 schedule_from_params)
from sk_tracking.data.span_labels import LabelsError, Span, SpanLabels


def run(schedule, times):
    return [schedule.label(t) for t in times]


def test_schedule_counts_down_then_labels_n_samples_per_class_then_is_done():
    log = []
    s = RecordingSchedule(['GO', 'STOP'], samples_per_class=3, countdown_s=2.0, log=log.append)
    # 10 frames/s: 2 s countdown (20 frames unlabelled), 3 GO, 2 s countdown, 3 STOP.
    labels = run(s, [i * 0.1 for i in range(60)])
    first_go = labels.index('GO')
    assert labels[:first_go] == [''] * 20
    assert labels[first_go:first_go + 3] == ['GO'] * 3
    first_stop = labels.index('STOP')
    last_go = first_go + 2
    assert labels[last_go + 1:first_stop] == [''] * (first_stop - last_go - 1)
    # The next countdown starts with the frame that completed GO and lasts 2 s.
    assert first_stop * 0.1 - last_go * 0.1 == pytest.approx(2.0)
    assert labels[first_stop:first_stop + 3] == ['STOP'] * 3
    assert all(x == '' for x in labels[first_stop + 3:])
    assert s.done and s.counts == {'GO': 3, 'STOP': 3}
    assert any(line.startswith('recording GO') for line in log)
    assert log[-1] == 'done: GO 3, STOP 3'


def test_schedule_without_countdown_labels_from_the_first_frame():
    s = RecordingSchedule('A,B', 2, 0)
    assert run(s, [0, 0.01, 0.02, 0.03, 0.04]) == ['A', 'A', 'B', 'B', '']
    assert s.done


def test_a_frame_holding_nobody_is_not_labelled_and_not_counted():
    s = RecordingSchedule('A,B', 2, 0)
    labels = [s.label(0.0, usable=False), s.label(0.1), s.label(0.2, usable=False), s.label(0.3),
              s.label(0.4), s.label(0.5, usable=False), s.label(0.6)]
    assert labels == ['', 'A', '', 'A', 'B', '', 'B']
    assert s.done and s.counts == {'A': 2, 'B': 2}


def test_recording_at_says_when_a_frame_would_be_labelled():
    s = RecordingSchedule(['A'], 1, 1.0)
    assert not s.recording_at(0.0)  # not started
    s.label(0.0)
    assert not s.recording_at(0.5) and s.recording_at(1.0)
    s.label(1.0)
    assert s.done and not s.recording_at(2.0)


def test_countdown_is_driven_by_time_not_by_frame_count():
    s = RecordingSchedule(['A'], 1, 1.5)
    assert run(s, [10.0, 10.5, 11.4]) == ['', '', '']
    assert s.progress().remaining_s == pytest.approx(0.1)
    assert s.label(11.5) == 'A'


def test_progress_and_status_lines_follow_the_state():
    s = RecordingSchedule(['GO', 'STOP'], 2, 1.0)
    s.label(0.0)
    assert s.status_lines() == ['class 1/2: GO', 'get ready: 1.0 s']
    s.label(1.0)
    p = s.progress()
    assert (p.state, p.class_name, p.samples) == (RECORDING, 'GO', 1)
    assert s.status_lines() == ['class 1/2: GO', 'recording 1/2']
    run(s, [1.1, 2.2, 2.3])
    assert s.progress().state == DONE
    assert s.status_lines() == ['recording done: GO 2, STOP 2']


@pytest.mark.parametrize('classes, samples, countdown, name', [
    ('', 1, 0, 'classes'), ('A,A', 1, 0, 'classes'), ('A,"B', 1, 0, 'classes'),
    ('A', 0, 0, 'samples_per_class'), ('A', 'many', 0, 'samples_per_class'), ('A', 2.5, 0, 'samples_per_class'),
    ('A', 1, -1, 'countdown'), ('A', 1, 'soon', 'countdown')])
def test_bad_schedule_parameters_name_the_parameter(classes, samples, countdown, name):
    with pytest.raises(ParameterError, match='parameter %s' % name):
        RecordingSchedule(classes, samples, countdown)


def test_schedule_from_params_reads_the_three_parameters():
    params = {'classes': ['GO', 'STOP'], 'samples_per_class': 5, 'countdown': 0.5}
    s = schedule_from_params(lambda n: params.get(n, MISSING))
    assert (s.classes, s.samples_per_class, s.countdown_s) == (('GO', 'STOP'), 5, 0.5)
    assert schedule_from_params(lambda n: MISSING) is None
    with pytest.raises(ParameterError, match='samples_per_class'):
        schedule_from_params(lambda n: {'classes': 'A', 'samples_per_class': -2}.get(n, MISSING))


def test_parse_classes_accepts_strings_and_lists():
    assert parse_classes(' GO , STOP ') == ('GO', 'STOP')
    assert parse_classes(['GO']) == ('GO',)


def test_spans_label_times_inside_half_open_spans_only(tmp_path):
    path = tmp_path / 'labels.csv'
    path.write_text('start_s,end_s,class\n0.5,1.0,UP\n# a comment\n\n2.0,3.0,DOWN\n')
    labels = SpanLabels.from_csv(str(path))
    assert [labels.label_at(t) for t in (0.0, 0.5, 0.99, 1.0, 1.5, 2.0, 2.999, 3.0)] == \
        ['', 'UP', 'UP', '', '', 'DOWN', 'DOWN', '']
    assert labels.classes == ('UP', 'DOWN') and labels.end_s == 3.0


def test_spans_without_header_and_out_of_order(tmp_path):
    path = tmp_path / 'labels.csv'
    path.write_text('2,3,B\n0,1,A\n')
    labels = SpanLabels.from_csv(str(path))
    assert labels.label_at(0.5) == 'A' and labels.label_at(2.5) == 'B'


@pytest.mark.parametrize('text, match', [
    ('0,1\n', 'line 1: expected start_s,end_s,class'),
    ('start_s,end_s,class\n0,x,A\n', 'line 2: start_s and end_s must be seconds'),
    ('0,1,A\n0.5,2,B\n', 'overlap'),
    ('1,1,A\n', 'empty'),
    ('0,1,\n', 'no class'),
    ('start_s,end_s,class\n', 'no start_s,end_s,class rows')])
def test_bad_labels_files_are_refused_with_file_and_line(tmp_path, text, match):
    path = tmp_path / 'labels.csv'
    path.write_text(text)
    with pytest.raises(LabelsError, match=match):
        SpanLabels.from_csv(str(path))


@pytest.mark.parametrize('data, match', [
    (b'0,1,caf\xe9\n', 'line 1: byte 0xe9 is not UTF-8'),
    (b'0,1,A\n1,2,B\x00C\n', "line 2: class .* has a control character"),
    (b'0,inf,A\n', 'line 1: start_s and end_s must be finite seconds'),
    (b'0,1,"A\nB"\n', "line 2: class .* has a control character")])
def test_labels_that_are_not_utf8_or_have_control_characters_are_refused_by_line(tmp_path, data, match):
    path = tmp_path / 'labels.csv'
    path.write_bytes(data)
    with pytest.raises(LabelsError, match=match):
        SpanLabels.from_csv(str(path))


def test_labels_with_a_byte_order_mark_read_like_without(tmp_path):
    path = tmp_path / 'labels.csv'
    path.write_bytes(b'\xef\xbb\xbfstart_s,end_s,class\n0,1,A\n')
    assert SpanLabels.from_csv(str(path)).spans == [Span(0.0, 1.0, 'A')]


@pytest.mark.parametrize('name', ['A\x00B', 'A\tB', 'A\x7f'])
def test_class_names_with_control_characters_are_refused(name):
    with pytest.raises(ParameterError, match='control characters'):
        parse_classes(['GO', name])


def test_span_objects_validate_too():
    with pytest.raises(LabelsError):
        SpanLabels([Span(2.0, 1.0, 'A')])


def test_record_command_defaults_are_the_declared_schedule_defaults():
    args = cli.build_parser().parse_args(['record', '--source', 'video.mp4'])
    assert args.samples_per_class == SCHEDULE_PARAMETERS.default('samples_per_class')
    assert args.countdown == SCHEDULE_PARAMETERS.default('countdown')
