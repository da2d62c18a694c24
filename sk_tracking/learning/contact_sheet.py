"""The contact sheet of misread frames: a grid of tiles, expected and found drawn on each.

``evaluate --sheet`` fills it with :func:`misread_tile` for every misread frame of an
:class:`sk_tracking.learning.evaluation.Evaluation` (its ``on_misread`` callback) and
writes :func:`contact_sheet` as a PNG (:func:`png_bytes`).

This module never imports rospy.
"""

import math
from typing import Sequence, Tuple

import cv2
import numpy as np

from sk_tracking.learning.evaluation import NOTHING, Observation, Outcome
from sk_tracking.perception.drawing import draw_landmarks, draw_text_box

#: Tile size of the contact sheet, pixels (width, height).
TILE_SIZE = (240, 180)
#: Gap between tiles and around the sheet, pixels.
TILE_GAP = 4
#: Background colour (BGR) of the sheet; tiles are never this flat colour.
SHEET_BACKGROUND = (24, 24, 24)
#: Tiles per row.
SHEET_COLUMNS = 5


def sheet_grid(n_tiles: int, columns: int = SHEET_COLUMNS) -> Tuple[int, int]:
    """(rows, columns) of a sheet of ``n_tiles`` tiles (at least one cell)."""
    n = max(1, int(n_tiles))
    cols = max(1, min(int(columns), n))
    return int(math.ceil(n / float(cols))), cols


def sheet_size(n_tiles: int, columns: int = SHEET_COLUMNS,
               tile_size: Tuple[int, int] = TILE_SIZE) -> Tuple[int, int]:
    """(width, height) in pixels of the sheet of ``n_tiles`` tiles."""
    rows, cols = sheet_grid(n_tiles, columns)
    return (cols * (tile_size[0] + TILE_GAP) + TILE_GAP, rows * (tile_size[1] + TILE_GAP) + TILE_GAP)


def tile_origin(i: int, columns: int = SHEET_COLUMNS,
                tile_size: Tuple[int, int] = TILE_SIZE) -> Tuple[int, int]:
    """(x, y) pixel of the top-left corner of tile ``i`` (row by row)."""
    row, col = divmod(int(i), int(columns))
    return TILE_GAP + col * (tile_size[0] + TILE_GAP), TILE_GAP + row * (tile_size[1] + TILE_GAP)


def misread_tile(outcome: Outcome, observation: Observation,
                 tile_size: Tuple[int, int] = TILE_SIZE) -> np.ndarray:
    """One tile: the frame (or, without pixels, its landmarks on grey) with expected and found on it.

    Args:
        outcome: the frame's :class:`Outcome`.
        observation: its :class:`Observation`.
        tile_size: (width, height) of the tile in pixels.

    Returns:
        BGR uint8 array of ``tile_size``, the frame letterboxed into it.
    """
    tw, th = tile_size
    if observation.image is not None:
        image = observation.image.copy()
    else:
        w, h = max(1, int(observation.width or tw)), max(1, int(observation.height or th))
        image = np.full((h, w, 3), 96, np.uint8)
    draw_landmarks(image, {p: v for p, v in observation.landmarks.items() if v is not None})
    h, w = image.shape[:2]
    scale = min(tw / float(w), th / float(h))
    small = cv2.resize(image, (max(1, int(round(w * scale))), max(1, int(round(h * scale)))),
                       interpolation=cv2.INTER_AREA)
    tile = np.full((th, tw, 3), 64, np.uint8)
    y0, x0 = (th - small.shape[0]) // 2, (tw - small.shape[1]) // 2
    tile[y0:y0 + small.shape[0], x0:x0 + small.shape[1]] = small
    draw_text_box(tile, ['expected %s' % outcome.expected, 'found %s' % (outcome.found or NOTHING)],
                  origin=(2, 2), scale=0.45, bg=(30, 30, 150))
    draw_text_box(tile, ['frame %d  %.2f s' % (outcome.index, outcome.time_s)], origin=(2, th), scale=0.4)
    return tile


def contact_sheet(tiles: Sequence[np.ndarray], columns: int = SHEET_COLUMNS,
                  tile_size: Tuple[int, int] = TILE_SIZE) -> np.ndarray:
    """The tiles in a grid, row by row (:func:`sheet_size`, :func:`tile_origin`).

    Without tiles the sheet is one cell saying that no frame was misread.

    Returns:
        BGR uint8 array.
    """
    width, height = sheet_size(len(tiles), columns, tile_size)
    _, cols = sheet_grid(len(tiles), columns)
    sheet = np.empty((height, width, 3), np.uint8)
    sheet[:] = SHEET_BACKGROUND
    for i, tile in enumerate(tiles):
        x, y = tile_origin(i, cols, tile_size)
        sheet[y:y + tile_size[1], x:x + tile_size[0]] = tile
    if not tiles:
        draw_text_box(sheet, ['no misread frame'], origin=(TILE_GAP + 8, TILE_GAP + 8))
    return sheet


def png_bytes(image: np.ndarray) -> bytes:
    """``image`` (BGR) encoded as PNG bytes."""
    ok, data = cv2.imencode('.png', image)
    if not ok:
        raise ValueError('the contact sheet could not be encoded as PNG')
    return data.tobytes()
