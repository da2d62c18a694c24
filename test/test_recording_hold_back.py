"""SpanLabels.hold_back and record --hold-back: the last part of each class's time, held back."""

import pytest

from sk_tracking import cli
from sk_tracking.data.span_labels import LabelsError, Span, SpanLabels


def test_the_last_fraction_of_each_class_is_held_back_cutting_one_span():
    labels = SpanLabels([Span(0, 1, 'A'), Span(1, 2, 'B'), Span(2, 4, 'A'), Span(4, 5, 'B')])
    kept, held = labels.hold_back(0.5)
    # A: 3 s labelled, the last 1.5 s held (3 s apart: 2.5-4); B: 2 s, the last 1 s (4-5)
    assert kept.spans == [Span(0, 1, 'A'), Span(1, 2, 'B'), Span(2, 2.5, 'A')]
    assert held.spans == [Span(2.5, 4, 'A'), Span(4, 5, 'B')]


def test_held_back_labels_round_trip_through_the_one_reader(tmp_path):
    labels = SpanLabels([Span(0.0, 0.25, 'DOWN'), Span(0.383, 0.517, 'OUT')])
    path = tmp_path / 'held.csv'
    path.write_text(labels.hold_back(0.3)[1].to_csv_text())
    assert SpanLabels.from_csv(str(path)).spans == labels.hold_back(0.3)[1].spans


@pytest.mark.parametrize('fraction', [0.0, 1.0, -0.1, float('nan')])
def test_a_fraction_outside_zero_one_is_refused(fraction):
    with pytest.raises(LabelsError, match='within'):
        SpanLabels([Span(0, 1, 'A')]).hold_back(fraction)


def test_record_refuses_held_back_labels_over_its_labels_file(tmp_path, capsys):
    labels = tmp_path / 'labels.csv'
    labels.write_text('0,1,A\n')
    before = labels.read_text()
    code = cli.main(['record', '--source', 'nothing.mp4', '--project', 'p', '--data-dir', str(tmp_path),
                     '--labels', str(labels), '--hold-back', '0.3', '--held-back-labels', str(labels)])
    err = capsys.readouterr().err
    assert code == 2 and 'would overwrite the --labels file' in err
    assert labels.read_text() == before


def test_record_hold_back_needs_both_options(tmp_path, capsys):
    code = cli.main(['record', '--source', 'x.mp4', '--project', 'p', '--data-dir', str(tmp_path),
                     '--classes', 'A', '--hold-back', '0.3'])
    assert code == 2 and 'go together' in capsys.readouterr().err
