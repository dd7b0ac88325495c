"""Screen geometry of the minigames and the observation reductions of :class:`MinigameEnv`.

Every minigame locks the camera at (33, 25), 24 world units wide, and plays in the region
(22, 20)-(44, 36) (FACTS section 2). A world point maps to the screen pixel
``px = floor((x - cam_x) * S / 24 + S / 2)``, ``py = floor((cam_y - y) * S / 24 + S / 2)``.
A pixel belongs to the playable area when its centre lies inside the region: at S = 64 these are
x 3..60 and y 3..44 (58 x 42 pixels). Observations crop the feature screen to that rectangle and
resize it to the network input; actions never target a pixel outside it.

Observation parts turn one pysc2 observation into a ``uint8`` array ``(C, H, W)``:

- :class:`UnitLayer`: the report's single layer of unit positions, ``player_relative``
  (0 none, 1 self, 2 ally, 3 neutral, 4 enemy).
- :class:`UnitChannels`: one-hot ``player_relative`` (self, ally, neutral, enemy), ``selected``
  and the HP ratio quantised to ``0..hp_levels``; all values stay small so that no channel
  dominates the raw float input of the networks.
- :class:`Egocentric`: 0/1 channels (self, neutral, enemy, ... ) in a window centred on the army,
  ``span`` times the playable area, so that the army is always at the centre pixel and a unit's
  pixel encodes its offset from the army (what a compass move has to act on).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from gymnasium import spaces
from pysc2.lib.features import SCREEN_FEATURES

from sc2hrl.engine.camera import CAMERA_CENTER, CAMERA_WIDTH, PLAYABLE  # noqa: F401 - the minigames' camera, re-exported
from sc2hrl.engine.units import ALLY, ENEMY, NEUTRAL, SELF  # noqa: F401 - pysc2's PlayerRelative, re-exported

# feature_screen layer indices (pysc2 4.0.0, FACTS section 3)
PLAYER_RELATIVE, SELECTED = SCREEN_FEATURES.player_relative.index, SCREEN_FEATURES.selected.index
HP, HP_RATIO = SCREEN_FEATURES.unit_hit_points.index, SCREEN_FEATURES.unit_hit_points_ratio.index
UNIT_TYPE = SCREEN_FEATURES.unit_type.index


@dataclass(frozen=True)
class ScreenGeometry:
    """Pixels of the playable area on an ``size`` x ``size`` feature screen.

    ``x_min..x_max`` and ``y_min..y_max`` (inclusive) are the pixels whose centres lie inside
    the playable region; ``x0, x1, y0, y1`` its continuous edges in screen pixels.
    The derived properties are cached: a frozen geometry never changes, and the batched env
    asks for them once per world and step.
    """

    size: int = 64
    playable: tuple[float, float, float, float] = PLAYABLE
    camera: tuple[float, float] = CAMERA_CENTER
    width: float = CAMERA_WIDTH

    def to_screen(self, x, y):
        """Continuous screen coordinates of world points (not floored)."""
        s = self.size / self.width
        return ((np.asarray(x, float) - self.camera[0]) * s + self.size / 2,
                (self.camera[1] - np.asarray(y, float)) * s + self.size / 2)

    def to_pixel(self, x, y):
        """The integer pixel of world points (FACTS section 3's formula)."""
        sx, sy = self.to_screen(x, y)
        return np.floor(sx).astype(np.int64), np.floor(sy).astype(np.int64)

    @cached_property
    def edges(self) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1): the playable region's edges in continuous screen pixels."""
        wx0, wy0, wx1, wy1 = self.playable
        x0, y1 = self.to_screen(wx0, wy0)
        x1, y0 = self.to_screen(wx1, wy1)
        return float(x0), float(y0), float(x1), float(y1)

    @cached_property
    def pixel_box(self) -> tuple[int, int, int, int]:
        """(x_min, y_min, x_max, y_max): inclusive range of pixels whose centre is playable."""
        x0, y0, x1, y1 = self.edges
        return (math.ceil(x0 - 0.5), math.ceil(y0 - 0.5), math.floor(x1 - 0.5), math.floor(y1 - 0.5))

    @cached_property
    def shape(self) -> tuple[int, int]:
        """(height, width) of the playable pixel rectangle."""
        x_min, y_min, x_max, y_max = self.pixel_box
        return y_max - y_min + 1, x_max - x_min + 1

    @cached_property
    def diagonal(self) -> float:
        """Length of the playable rectangle's diagonal in pixels (the distance normaliser)."""
        h, w = self.shape
        return math.hypot(h, w)

    def clamp(self, x, y) -> tuple[int, int]:
        """Round a continuous screen point to the nearest playable pixel."""
        x_min, y_min, x_max, y_max = self.pixel_box
        return (min(max(math.floor(x), x_min), x_max), min(max(math.floor(y), y_min), y_max))

    def contains(self, x, y) -> bool:
        """True when pixel (x, y) is a playable pixel."""
        x_min, y_min, x_max, y_max = self.pixel_box
        return x_min <= x <= x_max and y_min <= y <= y_max

    def crop(self, layer: np.ndarray) -> np.ndarray:
        """The playable rectangle of a (..., S, S) array indexed (y, x)."""
        x_min, y_min, x_max, y_max = self.pixel_box
        return layer[..., y_min:y_max + 1, x_min:x_max + 1]


def resize_max(a: np.ndarray, height: int, width: int) -> np.ndarray:
    """Resize the last two axes of ``a``: block maximum when shrinking, nearest when growing.

    The maximum keeps a one-pixel unit visible on a coarse input (a shard must not vanish at
    20 x 20); for ``player_relative`` it shows the highest code of a block (enemy > neutral > self).
    """
    h, w = a.shape[-2:]
    out = _block_max(a, height, h, -2) if height < h else a[..., (np.arange(height) * h) // height, :]
    return _block_max(out, width, w, -1) if width < w else out[..., (np.arange(width) * w) // width]


def _block_max(a: np.ndarray, n: int, size: int, axis: int) -> np.ndarray:
    """Maximum over the ``n`` blocks ``[i * size // n, (i + 1) * size // n)`` of ``axis``: the
    elementwise maximum of one gather per offset in a block (2-3 gathers from 42 or 58 pixels to
    20), ~9x faster than ``np.maximum.reduceat`` on a batch of 64 screens."""
    starts = (np.arange(n) * size) // n
    ends = np.append(starts[1:], size)
    out = np.take(a, starts, axis=axis)
    for offset in range(1, int((ends - starts).max())):
        np.maximum(out, np.take(a, np.minimum(starts + offset, ends - 1), axis=axis), out=out)
    return out


class Observation:
    """Base of the observation parts: ``bind`` to a screen, then ``__call__(obs) -> uint8 array``."""

    channels = 1
    own_channel: int | None = None  # the channel that shows the own units 0/1, where there is one
    objective_channel: int | None = None  # the channel that shows one objective's units 0/1, where there is one

    def __init__(self, height: int = 64, width: int = 64):
        if height < 1 or width < 1:
            raise ValueError(f"observation: height and width must be >= 1, got {height}x{width}")
        self.height, self.width = int(height), int(width)
        self.geometry = ScreenGeometry()

    def bind(self, geometry: ScreenGeometry) -> Observation:
        """Use the playable area of this screen geometry."""
        self.geometry = geometry
        return self

    @property
    def space(self) -> spaces.Box:
        """Box uint8 (C, H, W); values are bounded by :attr:`high`."""
        return spaces.Box(0, self.high, (self.channels, self.height, self.width), np.uint8)

    high = 4

    def layers(self, screen: np.ndarray) -> np.ndarray:
        """(..., C, S, S) uint8 layers from (..., 27, S, S) feature screens."""
        raise NotImplementedError

    def resized(self, out: np.ndarray) -> np.ndarray:
        """(..., C', H, W) from the cropped and resized layers (..., C, H, W): channels computed at
        the observation's own size go here (default: none)."""
        return out

    def __call__(self, obs) -> np.ndarray:
        screen = np.asarray(obs["feature_screen"])
        layers = self.geometry.crop(self.layers(screen))
        return np.ascontiguousarray(self.resized(resize_max(layers, self.height, self.width)), dtype=np.uint8)

    def batch(self, screens: np.ndarray) -> np.ndarray:
        """(N, C, H, W) observations of N feature screens (N, 27, S, S): what ``__call__`` gives
        each, computed in one pass where the part reduces by :meth:`layers` (and :meth:`resized`) alone."""
        if type(self).__call__ is not Observation.__call__:  # a part with its own __call__
            return np.stack([self({"feature_screen": s}) for s in screens])
        layers = self.geometry.crop(self.layers(np.asarray(screens)))
        return np.ascontiguousarray(self.resized(resize_max(layers, self.height, self.width)), dtype=np.uint8)


class UnitLayer(Observation):
    """The report's observation: one layer of unit positions (``player_relative``, 0..4)."""

    channels = 1

    def layers(self, screen):
        return np.clip(screen[..., PLAYER_RELATIVE, :, :], 0, 4).astype(np.uint8)[..., None, :, :]


class UnitChannels(Observation):
    """Six 0/1-ish channels: self, ally, neutral, enemy, selected, HP ratio in ``0..hp_levels``."""

    channels = 6
    own_channel = 0

    def __init__(self, height: int = 64, width: int = 64, hp_levels: int = 4):
        super().__init__(height, width)
        if hp_levels < 1:
            raise ValueError(f"observation.hp_levels must be >= 1, got {hp_levels}")
        self.hp_levels = int(hp_levels)

    @property
    def high(self) -> int:
        return max(1, self.hp_levels)

    def layers(self, screen):
        pr = screen[..., PLAYER_RELATIVE, :, :]
        hot = [(pr == k) for k in (SELF, ALLY, NEUTRAL, ENEMY)]
        hp = np.rint(np.clip(screen[..., HP_RATIO, :, :], 0, 255) * self.hp_levels / 255.0)
        return np.stack([*hot, screen[..., SELECTED, :, :] > 0, hp], axis=-3).astype(np.uint8)


class Egocentric(Observation):
    """0/1 channels of the units around the army, in a window centred on the army's centre.

    The window is ``span`` times the playable rectangle (2: every playable pixel stays inside it
    wherever the army stands), divided into ``height x width`` cells; a screen pixel whose centre
    is ``(dx, dy)`` pixels from the army's centre lands in cell
    ``(floor(dy / cell_h + height / 2), floor(dx / cell_w + width / 2))``, so with odd sizes the
    army's centre is always the centre cell and offsets are kept up to the cell size
    (``cell_h = span * 42 / height`` px at S 64; the defaults 21 x 29 give 4 x 4 px cells). A cell
    is 1 when any pixel of its kind falls in it. Channels, in the given order: ``self``, ``ally``,
    ``neutral``, ``enemy``, ``selected``, ``playable`` (the playable pixels: where the walls
    are) and ``hp`` (the highest HP ratio in the cell as ``round(ratio * hp_levels)``, as in
    :class:`UnitChannels`). Without an own unit on screen the window is centred on the playable
    area's centre.

    Q(s, a) of a compass move is then almost a linear function of where the target's pixel is in
    this frame, whereas on the absolute screen a net must learn "beacon minus marine".
    """

    CHANNELS = ("self", "ally", "neutral", "enemy", "selected", "playable", "hp")

    def __init__(self, height: int = 21, width: int = 29, channels=("self", "neutral", "enemy"),
                 span: float = 2.0, hp_levels: int = 4):
        super().__init__(height, width)
        channels = tuple(str(c) for c in channels)
        unknown = [c for c in channels if c not in self.CHANNELS]
        if unknown or not channels:
            raise ValueError(f"observation.channels: unknown {unknown or channels}, choose from {self.CHANNELS}")
        if span <= 0:
            raise ValueError(f"observation.span must be > 0, got {span}")
        if hp_levels < 1:
            raise ValueError(f"observation.hp_levels must be >= 1, got {hp_levels}")
        self.kinds, self.span, self.hp_levels = channels, float(span), int(hp_levels)
        self.channels = len(channels)

    @property
    def high(self) -> int:
        return self.hp_levels if "hp" in self.kinds else 1

    def _layer(self, screen: np.ndarray, kind: str) -> np.ndarray:
        """(S, S) uint8 values of one channel (0/1, or the HP level)."""
        pr = screen[PLAYER_RELATIVE]
        if kind == "selected":
            return (screen[SELECTED] > 0).astype(np.uint8)
        if kind == "playable":
            layer = np.zeros(pr.shape, np.uint8)
            self.geometry.crop(layer)[...] = 1
            return layer
        if kind == "hp":
            return np.rint(np.clip(screen[HP_RATIO], 0, 255) * self.hp_levels / 255.0).astype(np.uint8)
        return (pr == {"self": SELF, "ally": ALLY, "neutral": NEUTRAL, "enemy": ENEMY}[kind]).astype(np.uint8)

    def __call__(self, obs) -> np.ndarray:
        screen = np.asarray(obs["feature_screen"])
        h, w = self.geometry.shape
        x_min, y_min, _, _ = self.geometry.pixel_box
        centre = army_position(screen)
        cx, cy = (x_min + w / 2, y_min + h / 2) if centre is None else centre
        cell_w, cell_h = self.span * w / self.width, self.span * h / self.height
        out = np.zeros((self.channels, self.height, self.width), np.uint8)
        for c, kind in enumerate(self.kinds):
            layer = self.geometry.crop(self._layer(screen, kind))
            ys, xs = np.nonzero(layer)
            if not len(xs):
                continue
            cols = np.floor((xs + 0.5 + x_min - cx) / cell_w + self.width / 2).astype(np.int64)
            rows = np.floor((ys + 0.5 + y_min - cy) / cell_h + self.height / 2).astype(np.int64)
            keep = (rows >= 0) & (rows < self.height) & (cols >= 0) & (cols < self.width)
            np.maximum.at(out[c], (rows[keep], cols[keep]), layer[ys[keep], xs[keep]])
        return out


# -- positions read from the feature screen (for rewards, experts and compass moves) ------------
def _pixels(mask: np.ndarray) -> np.ndarray:
    """(n, 2) pixel centres (x + 0.5, y + 0.5) of a boolean (S, S) mask."""
    ys, xs = np.nonzero(mask)
    return np.stack([xs + 0.5, ys + 0.5], axis=1) if len(xs) else np.zeros((0, 2))


def _centroid(mask):
    pts = _pixels(mask)
    return pts.mean(axis=0) if len(pts) else None


def _nearest_blob(mask, origin, radius: float = 2.0):
    """Centre of the pixels within ``radius`` of the pixel nearest to ``origin`` (None: to the
    centroid): about the nearest unit's centre (a shard is 5-6 pixels at screen 64)."""
    pts = _pixels(mask)
    if not len(pts):
        return None
    origin = pts.mean(axis=0) if origin is None else np.asarray(origin, float)
    near = pts[np.argmin(np.linalg.norm(pts - origin, axis=1))]
    return pts[np.linalg.norm(pts - near, axis=1) <= radius].mean(axis=0)


def target_centroid_neutral(screen, origin):
    """Centre of all neutral pixels (the beacon)."""
    return _centroid(screen[PLAYER_RELATIVE] == NEUTRAL)


def target_nearest_neutral(screen, origin):
    """Centre of the neutral unit nearest to the army (the nearest mineral shard)."""
    return _nearest_blob(screen[PLAYER_RELATIVE] == NEUTRAL, origin)


def target_unclaimed_neutral(screen, origin):
    """The nearest neutral unit that no other own unit is nearer to (per-unit control: the marine
    in turn at ``origin`` leaves a shard to the marine that is closer to it); the nearest one when
    every shard is nearer to another unit. Other own units: the own pixels over 2 pixels away."""
    pr = screen[PLAYER_RELATIVE]
    pts = _pixels(pr == NEUTRAL)
    if not len(pts) or origin is None:
        return _nearest_blob(pr == NEUTRAL, origin)
    origin = np.asarray(origin, float)
    mine = np.linalg.norm(pts - origin, axis=1)
    own = _pixels(pr == SELF)
    others = own[np.linalg.norm(own - origin, axis=1) > 2.0]
    if len(others):
        theirs = np.linalg.norm(pts[:, None] - others[None], axis=2).min(axis=1)
        free = mine <= theirs
        if free.any():
            mine = np.where(free, mine, np.inf)
    near = pts[np.argmin(mine)]
    return pts[np.linalg.norm(pts - near, axis=1) <= 2.0].mean(axis=0)


def target_weakest_enemy(screen, origin):
    """The enemy with the fewest hit points, nearest among equals: focus fire's target."""
    mask = screen[PLAYER_RELATIVE] == ENEMY
    if not mask.any():
        return None
    hp = screen[HP]
    return _nearest_blob(mask & (hp == hp[mask].min()), origin)


def target_nearest_other(screen, origin):
    """Centre of the nearest neutral or enemy unit (the complex domain's nearest objective)."""
    pr = screen[PLAYER_RELATIVE]
    return _nearest_blob((pr == NEUTRAL) | (pr == ENEMY), origin)


TARGETS = {"centroid_neutral": target_centroid_neutral, "nearest_neutral": target_nearest_neutral,
           "unclaimed_neutral": target_unclaimed_neutral,
           "weakest_enemy": target_weakest_enemy, "nearest_other": target_nearest_other}


def army_position(screen: np.ndarray) -> np.ndarray | None:
    """Centre (continuous screen pixels) of the own units' pixels, None when none is visible."""
    return _centroid(screen[PLAYER_RELATIVE] == SELF)


def enemy_position(screen: np.ndarray) -> np.ndarray | None:
    """Centre (continuous screen pixels) of the enemies' pixels, None when none is visible (what a
    grid's retreat steps away from)."""
    return _centroid(screen[PLAYER_RELATIVE] == ENEMY)
