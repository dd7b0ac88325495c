"""RGB frames of a world (units as coloured discs, beacon, shards, HP bars) and GIFs with Pillow."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from sc2hrl.engine import camera, fog, units

COLORS = {units.MARINE: (60, 140, 255), units.ROACH: (220, 50, 40), units.ZERGLING: (230, 90, 60),
          units.BANELING: (150, 230, 60), units.BEACON: (80, 220, 120), units.SHARD: (120, 230, 250),
          units.SCV: (200, 200, 90), units.COMMAND_CENTER: (90, 110, 160), units.SUPPLY_DEPOT: (110, 120, 150),
          units.BARRACKS: (100, 100, 140), units.REFINERY: (60, 160, 90), units.MINERAL_FIELD: (70, 170, 255),
          units.VESPENE_GEYSER: (40, 180, 80)}
UNDERLAY = (units.BEACON, units.SHARD, units.MINERAL_FIELD, units.VESPENE_GEYSER)
SELECTED = (255, 255, 255)
BACKGROUND, PLAYABLE = (15, 15, 20), (45, 45, 50)


def render_frame(world, w=0, size=256):
    """An RGB frame (size, size, 3) uint8 of world ``w`` through the screen camera."""
    img = Image.new("RGB", (size, size), BACKGROUND)
    d = ImageDraw.Draw(img)
    cam = world.camera[w]
    x0, y0, x1, y1 = world.box
    (ax, ay), (bx, by) = [camera.world_to_screen(x, y, size, cam) for x, y in ((x0, y1), (x1, y0))]
    d.rectangle([float(ax), float(ay), float(bx), float(by)], fill=PLAYABLE)
    scale = size / camera.CAMERA_WIDTH
    order = np.argsort([0 if k in UNDERLAY else 1 for k in world.kind[w]], kind="stable")
    seen = fog.seen(world, w, np.arange(world.alive.shape[1]))
    for s in order:
        if not world.alive[w, s] or not seen[s]:
            continue
        k = int(world.kind[w, s])
        cx, cy = (float(v) for v in camera.world_to_screen(*world.pos[w, s], size, cam))
        r = units.RADIUS[k] * scale
        box = [cx - r, cy - r, cx + r, cy + r]
        if k == units.BEACON:
            d.ellipse(box, outline=COLORS[k], width=max(1, size // 128))
        else:
            d.ellipse(box, fill=COLORS[k], outline=SELECTED if world.selected[w, s] else None)
        if units.HP_MAX[k] > 0:  # HP bar above the unit
            frac = world.hp[w, s] / units.HP_MAX[k]
            top = cy - r - max(2, size // 128) - 1
            d.rectangle([cx - r, top, cx + r, top + max(1, size // 128)], fill=(60, 0, 0))
            d.rectangle([cx - r, top, cx - r + 2 * r * frac, top + max(1, size // 128)], fill=(0, 230, 0))
    d.text((4, 2), f"score {int(world.score[w])}  loop {int(world.game_loop[w])}", fill=(230, 230, 230))
    return np.asarray(img, dtype=np.uint8)


def save_gif(frames, path, fps=8):
    """Write RGB frames (list of (H, W, 3) uint8) as an animated GIF; returns the path."""
    path = Path(path)
    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
