"""Seeded, time-bounded fuzz of HolisticReader (issue #17): every Holistic a publisher can
put on the wire is either read with every present value inside its documented range, or
refused with LayoutError (which consumers log and drop). Nothing else escapes."""

import io
import math
import time

import numpy as np
import pytest

from sk_tracking.perception.layout import PART_ORDER, PART_SIZES, VISIBILITY_RANGE, XY_RANGE, Z_ABS_MAX, LayoutError

SEED = 17
CASES = 3000
BUDGET_S = 20.0
VALUES = (0.0, -0.0, 0.5, 1.0, -0.5, 1.5, 1.5000001, -7.0, 8.0, 8.0000001, 5.0, -5.0000001, 1e308, -1e308,
          5e-324, math.nan, math.inf, -math.inf, 1000.0, -5.0)
JUNK_PARTS = ('', 'tail', 'Pose', 'pose ', 'right_hand\x00', 'ü', 'pose,face')


def valid_message(rng, Holistic):
    parts = [p for p in PART_ORDER if rng.random() < 0.6] or ['pose']
    present, h_key = [], []
    for part in parts:
        here = bool(rng.random() < 0.7)
        present.append(here)
        n = PART_SIZES[part]
        if here:
            lo, hi = XY_RANGE[part]
            rows = np.column_stack([rng.uniform(max(lo, 0.0), min(hi, 1.0), (n, 2)),
                                    rng.uniform(-0.5, 0.5, n) * Z_ABS_MAX[part],
                                    rng.uniform(*VISIBILITY_RANGE, n)])
        else:
            rows = np.zeros((n, 4))
        h_key.extend(rows.ravel().tolist())
    return Holistic(parts=parts, present=present, H_Key=h_key, width=640, height=480)


def mutate(rng, msg):
    kind = int(rng.integers(0, 8))
    key = list(msg.H_Key)
    if kind == 0 and key:                     # one value replaced by a hostile one
        key[int(rng.integers(0, len(key)))] = VALUES[int(rng.integers(0, len(VALUES)))]
    elif kind == 1:                           # every value the same number
        key = [VALUES[int(rng.integers(0, len(VALUES)))]] * len(key)
        msg.present = [True] * len(msg.parts)
    elif kind == 2:                           # H_Key cut or grown
        key = key[:int(rng.integers(0, len(key) + 1))] + [0.5] * int(rng.integers(0, 9))
    elif kind == 3:                           # presence flags of another length, or flipped
        msg.present = [bool(b) for b in rng.integers(0, 2, int(rng.integers(0, len(msg.parts) + 3)))]
    elif kind == 4:                           # unknown, repeated or empty part names
        parts = list(msg.parts)
        parts[int(rng.integers(0, len(parts)))] = (JUNK_PARTS + tuple(PART_ORDER))[
            int(rng.integers(0, len(JUNK_PARTS) + len(PART_ORDER)))]
        msg.parts = parts
    elif kind == 5:                           # nothing at all
        msg.parts, msg.present, key = [], [], []
    elif kind == 6 and key:                   # a whole landmark row out of range
        row = int(rng.integers(0, len(key) // 4))
        key[4 * row:4 * row + 4] = [VALUES[int(rng.integers(0, len(VALUES)))] for _ in range(4)]
    msg.H_Key = key                           # kind 7: the valid message itself
    return msg


def over_the_wire(msg, Holistic):
    """The message as a subscriber gets it: serialised and read back by genpy."""
    buf = io.BytesIO()
    msg.serialize(buf)
    out = Holistic()
    out.deserialize(buf.getvalue())
    return out


def assert_in_range(layout, landmarks):
    for part in layout.parts:
        values = landmarks[part]
        if values is None:
            continue
        assert values.shape == (PART_SIZES[part], 4)
        assert np.isfinite(values).all()
        lo, hi = XY_RANGE[part]
        assert ((values[:, :2] >= lo) & (values[:, :2] <= hi)).all()
        assert (np.abs(values[:, 2]) <= Z_ABS_MAX[part]).all()
        assert ((values[:, 3] >= VISIBILITY_RANGE[0]) & (values[:, 3] <= VISIBILITY_RANGE[1])).all()
        assert values[:, :2].any(), 'a zero-filled part flagged present was read as a detection'


def test_every_wire_message_reads_in_range_or_is_refused_with_layout_error():
    msg_module = pytest.importorskip('sk_tracking.msg', reason='messages not built (make setup)')
    from sk_tracking.ros.convert import HolisticReader
    Holistic = msg_module.Holistic
    rng = np.random.default_rng(SEED)
    reader, refused, read, t_end = HolisticReader(), 0, 0, time.monotonic() + BUDGET_S
    for case in range(CASES):
        if time.monotonic() > t_end:
            break
        msg = over_the_wire(mutate(rng, valid_message(rng, Holistic)), Holistic)
        try:
            layout, landmarks = reader.read(msg)
        except LayoutError as exc:
            assert str(exc), 'a refusal must say why'
            refused += 1
            continue
        except Exception as exc:  # the property under test: nothing else escapes
            pytest.fail('case %d (seed %d): %s: %s' % (case, SEED, type(exc).__name__, exc))
        assert_in_range(layout, landmarks)
        read += 1
    # Both outcomes were exercised, or the fuzzer tested nothing.
    assert read > 50 and refused > 50, (read, refused)
