"""The 2019 report's "fault states", counted: test episodes where the army sticks to a map edge,
stands still or oscillates between two places.

The report saw its minigame agents "stuck at map edges or oscillating between two positions" and
never found why. :func:`classify` reads one episode's track of the army's screen position (the
``army_xy`` of a :class:`~sc2hrl.envs.minigame.MinigameEnv` info) and the game's score per step;
:func:`count_fault_states` plays greedy test episodes of a trained run and counts each kind.

- ``edge``: the army's centre within ``edge`` pixels of the playable rectangle's border for
  ``min_run`` consecutive steps;
- ``stuck``: away from the edge, the army moves less than ``tol`` pixels a step, scoring nothing,
  for ``min_run`` consecutive steps;
- ``oscillation``: for ``min_run`` consecutive steps the army moves (more than ``tol``) but comes
  back to within ``tol`` of where it was two steps before (A, B, A, B, ...).

In per-unit mode (``action_space.per_unit``) ``army_xy`` is the unit in turn, so the track alternates
between the units: it is split into one track per unit (every ``n``-th step, ``n`` own units, each
step's score summed over the unit's turn) and an episode shows a fault when one unit's track does.

Beside the counts, ``top_action_share``: the mean over episodes of the share of steps taking that
episode's most frequent greedy action (1.0: one action whatever the state, a policy that ignores
its input; 1 / n for a uniform spread over n actions) and ``distinct_actions``, their mean number.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import gymnasium as gym
import numpy as np

from sc2hrl.config.run_config import load_run_config
from sc2hrl.loops.rollout import rollout
from sc2hrl.wiring.agents import load_acting_agent
from sc2hrl.wiring.envs import build_env

KINDS = ("edge", "stuck", "oscillation")


def classify(track: Sequence[tuple[float, float] | None], scores: Sequence[float],
             box: tuple[float, float, float, float], edge: float = 2.0, min_run: int = 10,
             tol: float = 1.0) -> set[str]:
    """The fault states one episode shows (see the module docstring). ``track[t]`` is the army's
    centre after step t (None: no army on screen), ``scores[t]`` the game's score of step t, ``box``
    the playable rectangle's continuous edges (x0, y0, x1, y1) in screen pixels."""
    x0, y0, x1, y1 = box
    found: set[str] = set()
    runs = dict.fromkeys(KINDS, 0)
    for t, p in enumerate(track):
        if p is None:
            runs = dict.fromkeys(KINDS, 0)
            continue
        prev = track[t - 1] if t >= 1 else None
        prev2 = track[t - 2] if t >= 2 else None
        at_edge = min(p[0] - x0, x1 - p[0], p[1] - y0, y1 - p[1]) <= edge
        moved = prev is not None and math.dist(p, prev) > tol
        still = prev is not None and not moved and scores[t] == 0
        back = moved and prev2 is not None and math.dist(p, prev2) <= tol
        for kind, holds in (("edge", at_edge), ("stuck", still and not at_edge), ("oscillation", back)):
            runs[kind] = runs[kind] + 1 if holds else 0
            if runs[kind] >= min_run:
                found.add(kind)
    return found


def classify_units(track: Sequence[tuple[float, float] | None], scores: Sequence[float], units: Sequence[int],
                   box: tuple[float, float, float, float], **thresholds) -> set[str]:
    """:func:`classify` for a per-unit episode: ``track[t]`` is the unit in turn after step t and
    ``units[t]`` the number of own units then. With a constant ``n > 1`` the track is split into ``n``
    tracks, one per unit (every ``n``-th step; a unit's score is that of the ``n`` steps up to its
    turn), and the faults are those of any of them; otherwise the track is classified whole."""
    n = units[0] if units else 1
    if n <= 1 or any(u != n for u in units):
        return classify(track, scores, box, **thresholds)
    window = np.convolve(np.asarray(scores, float), np.ones(n))[:len(scores)]  # the n steps up to each
    found: set[str] = set()
    for k in range(n):
        found |= classify(track[k::n], list(window[k::n]), box, **thresholds)
    return found


class _Tracks(gym.Wrapper):
    """Records the army's position (per unit: the unit in turn, and the number of own units) and the
    score of every step; finished episodes go to ``done``."""

    def __init__(self, env: gym.Env, done: list):
        super().__init__(env)
        self.done, self.track, self.scores, self.actions, self.units = done, [], [], [], []

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.track, self.scores, self.actions, self.units = [], [], [], []
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.track.append(info.get("army_xy"))
        self.scores.append(float(info.get("score", 0.0)))
        self.actions.append(int(action))
        self.units.append(1 + len(info["others_xy"]) if "others_xy" in info and info.get("army_xy") else 1)
        if terminated or truncated:
            self.done.append((self.track, self.scores, self.actions, self.units))
        return obs, reward, terminated, truncated, info


def action_concentration(actions: Sequence[int]) -> tuple[float, int]:
    """(share of the most frequent action, number of distinct actions) of one episode."""
    if not actions:
        return float("nan"), 0
    _, counts = np.unique(np.asarray(actions), return_counts=True)
    return float(counts.max() / counts.sum()), int(len(counts))


def count_fault_states(run: str | Path, episodes: int = 50, checkpoint: str = "best", seed: int = 20_000,
                       num_envs: int = 8, **thresholds) -> dict:
    """Greedy test episodes of a minigame run: how many show each fault state (and any of them)."""
    run_dir, cfg = load_run_config(run)
    if "map_name" not in cfg.env:
        raise ValueError(f"{run_dir}: fault states are counted on minigame runs (army positions on screen)")
    finished: list = []
    probe = build_env(cfg)
    box = probe.unwrapped.geometry.edges
    agent, _ = load_acting_agent(run_dir, cfg, probe, checkpoint)
    probe.close()
    rollout(agent, lambda: _Tracks(build_env(cfg), finished), episodes, num_envs=num_envs, seed=seed)
    kinds = [classify_units(track, scores, units, box, **thresholds) for track, scores, _, units in finished[:episodes]]
    counts: dict = {k: sum(k in found for found in kinds) for k in KINDS}
    counts["any"] = sum(bool(found) for found in kinds)
    counts["episodes"] = len(kinds)
    spread = [action_concentration(actions) for _, _, actions, _ in finished[:episodes]]
    counts["top_action_share"] = float(np.mean([s for s, _ in spread]))
    counts["distinct_actions"] = float(np.mean([n for _, n in spread]))
    return counts
