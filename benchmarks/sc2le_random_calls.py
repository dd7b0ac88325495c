"""What random calls of each kind score on a map, under the generic agent's action space (``experiment=sc2le``).

    python benchmarks/sc2le_random_calls.py [--map move2beacon] [--episodes 128] [--seed 0]

A policy gradient climbs from where random play already scores. This plays uniform random policies
restricted to one family of pysc2 functions (every argument uniform, as pysc2's ``RandomAgent`` draws
them) on the preset's batched env: when no function of the family is available (nothing selected),
the policy calls ``select_army`` where it can and a uniform available function otherwise. ``all`` is the
unrestricted uniform policy over the available functions, the agent's policy at initialisation. Where
one family scores more than the screen-targeted moves that solve a map, a policy can settle on it
before it finds the targeted moves. Writes
``benchmarks/results/minigame_learning/random_calls_<map>.md``.
"""

from __future__ import annotations  # noqa: I001 - sc2hrl (pysc2 workarounds) before pysc2

import argparse
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from pysc2.lib import actions
from sc2hrl.config.store import register_configs
from sc2hrl.wiring.envs import build_vector_env, interface_of

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "minigame_learning"
F = actions.FUNCTIONS
FAMILIES = {  # name -> function ids (None: every available function)
    "all": None,
    "screen moves (Move, Attack, Smart, Patrol _screen)": [F.Move_screen.id, F.Attack_screen.id, F.Smart_screen.id,
                                                           F.Patrol_screen.id],
    "minimap moves (Move, Attack, Smart, Patrol _minimap)": [F.Move_minimap.id, F.Attack_minimap.id,
                                                             F.Smart_minimap.id, F.Patrol_minimap.id],
    "Move_screen": [F.Move_screen.id],
    "Smart_minimap": [F.Smart_minimap.id],
    "selections (select_point, select_rect, select_army, select_control_group)": [
        F.select_point.id, F.select_rect.id, F.select_army.id, F.select_control_group.id],
    "no_op": [F.no_op.id],
}


def play(env, interface, family, episodes: int, rng: np.random.Generator) -> np.ndarray:
    """Scores of ``episodes`` episodes of the random policy over ``family`` (every world plays until done)."""
    n = env.num_envs
    scores, finished = np.zeros(n), []
    obs, _ = env.reset(seed=int(rng.integers(1 << 31)))
    army = int(F.select_army.id)
    while len(finished) < episodes:
        avail = interface.available(obs)
        calls = np.zeros((n, len(interface.nvec)), np.int64)
        for w in range(n):
            ids = np.flatnonzero(avail[w])
            pick = ids if family is None else np.intersect1d(ids, family)
            if not len(pick):
                pick = [army] if avail[w, army] else ids
            calls[w, 0] = rng.choice(pick)
            calls[w, 1:] = rng.integers(0, interface.nvec[1:])
        obs, reward, term, trunc, _ = env.step(calls)
        scores += reward
        done = term | trunc
        if done.any():
            finished.extend(scores[done].tolist())
            scores[done] = 0
            obs, _ = env.reset(options={"reset_mask": done})
    return np.array(finished[:episodes])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--map", default="move2beacon", help="an env group name (env=...)")
    parser.add_argument("--episodes", type=int, default=128, help="episodes per family")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error("--episodes must be >= 1")
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=["experiment=sc2le", f"env={args.map}"])
    env = build_vector_env(cfg)
    interface = interface_of(env)
    rng = np.random.default_rng(args.seed)
    command = (f"python benchmarks/sc2le_random_calls.py --map {args.map} --episodes {args.episodes} "
               f"--seed {args.seed}")
    lines = [f"# Random calls by family on {args.map}\n", f"`{command}`: `experiment=sc2le env={args.map}` "
             f"({env.num_envs} batched worlds, a {interface.size} x {interface.size} screen), {args.episodes} episodes "
             "per family, every argument uniform; without an available function of the family the policy calls "
             "`select_army` where it can, a uniform available function otherwise.\n",
             "| random calls among | episodes | score (mean +- std) | max |", "|---|---|---|---|"]
    for name, family in FAMILIES.items():
        got = play(env, interface, None if family is None else np.asarray(family, np.int64), args.episodes, rng)
        lines.append(f"| {name} | {len(got)} | {got.mean():.2f} +- {got.std():.2f} | {got.max():.0f} |")
        print(lines[-1], flush=True)
    env.close()
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"random_calls_{args.map}.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
