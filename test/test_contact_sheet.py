"""learning/contact_sheet: one tile per misread frame, in a grid; a tile without pixels draws the landmarks."""

import numpy as np
import pytest

from sk_tracking.learning import contact_sheet
from sk_tracking.learning.evaluation import Observation, Outcome
from sk_tracking.perception.layout import Layout

POSE = Layout(('pose',))
TILE_W, TILE_H = contact_sheet.TILE_SIZE


@pytest.mark.parametrize('n', [1, 4, 5, 6, 12])
def test_contact_sheet_has_one_tile_per_misread_frame(n):
    tiles = [np.full((TILE_H, TILE_W, 3), 100 + i, np.uint8) for i in range(n)]
    sheet = contact_sheet.contact_sheet(tiles)
    rows, cols = contact_sheet.sheet_grid(n)
    assert (rows, cols) == ((n + 4) // 5, min(n, 5))
    assert sheet.shape[1::-1] == contact_sheet.sheet_size(n)
    for cell in range(rows * cols):
        x, y = contact_sheet.tile_origin(cell, cols)
        patch = sheet[y:y + TILE_H, x:x + TILE_W]
        if cell < n:
            assert (patch == 100 + cell).all()
        else:
            assert (patch == contact_sheet.SHEET_BACKGROUND).all()


def test_a_tile_without_pixels_draws_the_landmarks_on_grey():
    outcome = Outcome(3, 0.3, 'GO', '', '')
    pose = np.zeros((33, 4))
    pose[:, 0], pose[:, 1], pose[:, 3] = np.linspace(0.2, 0.8, 33), 0.5, 1.0
    tile = contact_sheet.misread_tile(outcome, Observation(POSE, {'pose': pose}, 640, 480, None))
    assert tile.shape == (TILE_H, TILE_W, 3)
    assert len(np.unique(tile.reshape(-1, 3), axis=0)) > 10  # text, landmarks, grey
