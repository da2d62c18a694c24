"""The fixed H_Key layout: sizes, zero fill, CSV column names, width inference."""

import numpy as np
import pytest

from sk_tracking.perception.layout import Layout, LayoutError, candidate_layouts, parse_parts


def test_default_layout_is_the_reports_right_left_pose():
    layout = Layout()
    assert layout.parts == ('right_hand', 'left_hand', 'pose')
    assert layout.n_landmarks == 21 + 21 + 33
    assert layout.n_values == 4 * 75


@pytest.mark.parametrize('parts, n_landmarks', [
    ('right_hand', 21), ('left_hand', 21), ('pose', 33), ('face', 468),
    ('right_hand,left_hand', 42), ('right_hand,left_hand,pose,face', 543),
])
def test_sizes_follow_the_parts(parts, n_landmarks):
    assert Layout(parts).n_values == 4 * n_landmarks


def test_csv_header_is_class_then_xyzv_per_landmark():
    header = Layout('right_hand').csv_header()
    assert header[:9] == ['class', 'x1', 'y1', 'z1', 'v1', 'x2', 'y2', 'z2', 'v2']
    assert header[-4:] == ['x21', 'y21', 'z21', 'v21']
    assert len(header) == 1 + 84


def test_missing_part_is_zero_filled_and_flagged():
    layout = Layout('right_hand,left_hand,pose')
    pose = np.random.default_rng(0).random((33, 4))
    h_key, present = layout.pack({'right_hand': None, 'pose': pose})
    assert present == [False, False, True]
    assert not h_key[:168].any()
    np.testing.assert_array_equal(h_key[168:], pose.ravel())


def test_pack_then_unpack_round_trips():
    layout = Layout('left_hand,pose')
    rng = np.random.default_rng(1)
    parts = {'left_hand': rng.random((21, 4)), 'pose': rng.random((33, 4))}
    h_key, present = layout.pack(parts)
    out = layout.unpack(h_key, present)
    for name in parts:
        np.testing.assert_array_equal(out[name], parts[name])


def test_unpack_returns_none_for_absent_parts():
    layout = Layout('right_hand,pose')
    h_key, present = layout.pack({'pose': np.ones((33, 4))})
    assert layout.unpack(h_key, present)['right_hand'] is None


def test_wrong_shape_is_refused_with_the_part_name():
    with pytest.raises(LayoutError, match='right_hand needs shape'):
        Layout('right_hand').pack({'right_hand': np.zeros((20, 4))})


def test_wrong_length_is_refused_naming_both_lengths():
    with pytest.raises(LayoutError, match='H_Key has 10 values, layout pose needs 132'):
        Layout('pose').unpack([0.0] * 10)


def test_non_finite_values_are_refused_with_their_index():
    values = [0.0] * 132
    values[7] = float('nan')
    with pytest.raises(LayoutError, match='value 7'):
        Layout('pose').unpack(values)


def test_presence_flags_must_match_the_parts():
    with pytest.raises(LayoutError, match='present has 1 flags for 2 parts'):
        Layout('right_hand,pose').unpack([0.0] * 216, [True])


def test_unknown_and_repeated_parts_are_refused():
    with pytest.raises(LayoutError, match="unknown part 'elbow'"):
        parse_parts('pose,elbow')
    with pytest.raises(LayoutError, match='twice'):
        parse_parts(['pose', 'pose'])
    with pytest.raises(LayoutError, match='no parts'):
        parse_parts('')


def test_width_of_the_reports_full_layout_is_inferred():
    assert Layout.from_width(300).parts == ('right_hand', 'left_hand', 'pose')
    assert Layout.from_width(132).parts == ('pose',)


def test_width_of_one_hand_is_ambiguous_unless_parts_given():
    with pytest.raises(LayoutError, match='several layouts'):
        Layout.from_width(84)
    assert Layout.from_width(84, parts='left_hand').parts == ('left_hand',)


def test_width_that_fits_nothing_is_refused():
    with pytest.raises(LayoutError, match='fit no combination'):
        Layout.from_width(100)
    with pytest.raises(LayoutError, match='need 132'):
        Layout.from_width(84, parts='pose')


def test_there_are_fifteen_ordered_layouts():
    layouts = candidate_layouts()
    assert len(layouts) == 15
    assert len(set(layouts)) == 15
