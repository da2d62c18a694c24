"""More pose rows from few: copies of recorded rows with the person shifted, scaled and jittered."""

import numpy as np

from sk_tracking.perception.layout import VALUES_PER_LANDMARK


def augment(X, layout, n_copies, rng, jitter=0.005, shift=0.1, scale=0.15):
    """More rows from few: copies with noisy, shifted and scaled landmarks.

    Each copy moves every present part by one random shift (normalised image units,
    uniform in ±``shift``), scales it about the person's centre by a factor uniform in
    1 ± ``scale`` (the person nearer or further) and adds Gaussian jitter of standard
    deviation ``jitter`` to every x and y. Absent parts stay zero; visibility is kept.

    Args:
        X: array (n_rows, layout.n_values).
        layout: the rows' Layout.
        n_copies: copies per row (the originals are not included).
        rng: a numpy Generator.

    Returns:
        array (n_rows * n_copies, layout.n_values), copies of row i first.
    """
    X = np.asarray(X, dtype=np.float64)
    rows = np.repeat(X, n_copies, axis=0).reshape(len(X) * n_copies, -1, VALUES_PER_LANDMARK)
    present_lm = np.any(rows != 0.0, axis=2)
    xy = rows[:, :, :2]
    counts = np.maximum(present_lm.sum(axis=1, keepdims=True), 1)
    centre = (xy * present_lm[:, :, None]).sum(axis=1) / counts
    factor = 1.0 + rng.uniform(-scale, scale, size=(len(rows), 1, 1))
    offset = rng.uniform(-shift, shift, size=(len(rows), 1, 2))
    moved = (xy - centre[:, None, :]) * factor + centre[:, None, :] + offset
    moved += rng.normal(0.0, jitter, size=moved.shape)
    rows[:, :, :2] = np.where(present_lm[:, :, None], moved, 0.0)
    rows[:, :, 2] *= np.where(present_lm, factor[:, :, 0], 0.0)
    del layout  # the landmark grid is the same for every layout
    return rows.reshape(len(rows), -1)
