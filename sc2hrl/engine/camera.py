"""World <-> feature-layer coordinates, with each world's camera.

The map scripts pan the camera to the playable region's centre moved 3 units down ((33, 25) on the
22 x 16 region of the first minigames) and most lock it; pysc2's camera is 24 world units wide. A
world's camera (``BatchedWorld.camera``) starts there (``MinigameMap.camera_start``) and moves where a
map leaves it free (``move_camera``); every function takes the camera centre ``cam`` (default: the
first minigames'). The view is 24 x 24 world units (pysc2 scales each screen axis by its own
size / 24). Sizes are an int (square) or (width, height); feature arrays are indexed (y, x),
action points are (x, y).
"""

from __future__ import annotations

import numpy as np

MAP_SIZE = 64
PLAYABLE = (22.0, 20.0, 44.0, 36.0)  # x0, y0, x1, y1 (world units)
CAMERA_CENTER = (33.0, 25.0)
CAMERA_WIDTH = 24.0


def wh(size):
    """(width, height) of a layer size given as an int (square) or a (width, height) pair."""
    if isinstance(size, (tuple, list)):
        return int(size[0]), int(size[1])
    return int(size), int(size)


def world_to_screen(x, y, size, cam=CAMERA_CENTER, width=CAMERA_WIDTH):
    """Continuous screen coordinates (pixel units, not floored) of world points.

    As in pysc2, each axis is scaled by its own size / 24, so a non-square screen stretches.
    """
    w, h = wh(size)
    return ((np.asarray(x) - cam[0]) * (w / width) + w / 2,
            (cam[1] - np.asarray(y)) * (h / width) + h / 2)


def world_to_screen_px(x, y, size, cam=CAMERA_CENTER, width=CAMERA_WIDTH):
    """Integer pixel of world points: ``floor((x - cam_x) * S / 24 + S / 2)`` and likewise y."""
    sx, sy = world_to_screen(x, y, size, cam, width)
    return np.floor(sx).astype(np.int64), np.floor(sy).astype(np.int64)


def screen_to_world(px, py, size, cam=CAMERA_CENTER, width=CAMERA_WIDTH):
    """World point at the centre of screen pixel (px, py)."""
    w, h = wh(size)
    return (cam[0] + (np.asarray(px) + 0.5 - w / 2) * (width / w),
            cam[1] - (np.asarray(py) + 0.5 - h / 2) * (width / h))


def click_tolerance(size):
    """Half a screen pixel's diagonal in world units: a click on a unit's centre pixel finds it
    (the tolerance of every "unit under the cursor" lookup, façade and batched core alike)."""
    return 0.75 * CAMERA_WIDTH / min(wh(size))


def world_to_minimap(x, y, size):
    """Continuous minimap coordinates: the minimap shows the whole 64 x 64 map."""
    w, h = wh(size)
    return np.asarray(x) * (w / MAP_SIZE), (MAP_SIZE - np.asarray(y)) * (h / MAP_SIZE)


def minimap_to_world(px, py, size):
    """World point at the centre of minimap pixel (px, py)."""
    w, h = wh(size)
    return (np.asarray(px) + 0.5) * (MAP_SIZE / w), MAP_SIZE - (np.asarray(py) + 0.5) * (MAP_SIZE / h)


def clamp_to_playable(pos, radius, box=PLAYABLE):
    """Clip positions (..., 2) so that units of ``radius`` (...) stay inside the playable region ``box``."""
    x0, y0, x1, y1 = box
    pos[..., 0] = np.clip(pos[..., 0], x0 + radius, x1 - radius)
    pos[..., 1] = np.clip(pos[..., 1], y0 + radius, y1 - radius)
    return pos


def camera_box(cam, width=CAMERA_WIDTH):
    """(x0, y0, x1, y1) of the world area the camera centred at ``cam`` shows."""
    h = width / 2
    return cam[0] - h, cam[1] - h, cam[0] + h, cam[1] + h


def clamp_camera(cam, box, width=CAMERA_WIDTH):
    """The camera centre ``cam`` moved as little as needed to keep it within the playable ``box`` (a
    view at the region's edge still shows it whole; the region is at least as large as the view or the
    camera is locked, so the centre stays in the region)."""
    x0, y0, x1, y1 = box
    return (float(np.clip(cam[0], x0, x1)), float(np.clip(cam[1], y0, y1)))
