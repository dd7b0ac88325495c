"""Would choosing skills where they apply pay? The learned HDRLN controllers against a fixed rule.

    python benchmarks/hierarchy_rule.py [--seeds 0,1,2] [--kinds array,distilled,scripted] [--episodes 50] [--tag NAME]

The controllers of ``benchmarks/hierarchy.py`` do not pick a skill more often where its objective
is on screen (``hierarchy.md``, option table). This asks whether they should: each seed's trained
HDRLN run (``runs/hierarchy/s<s>/hdrln_<kind>``, its last checkpoint) plays ``--episodes`` greedy
test episodes on the complex domain (one per world of the batched engine core, seeds 20000+)
with its options chosen by a rule instead of by its controller:

- ``learned``: the controller's own greedy choice (the same test as ``hierarchy.md``'s);
- ``learned, epsilon 0.05``: the controller's choice, epsilon-greedy with the last training
  epsilon (a uniformly random option with probability 0.05), as in its training episodes;
- ``rule``: the skill of an objective on screen, roaches before shards before the beacon (the
  order of their rewards: +10, +1, +1); with none on screen, the controller's best primitive
  move. The skills and the primitive moves are the run's own, so the rule differs from the
  learned controller only in when it starts a skill.

Writes ``benchmarks/results/hierarchy/hierarchy_rule.md`` and ``hierarchy_rule.json`` (runs not repeated are
kept from the JSON, so kinds and seeds can run in separate commands; ``--kinds flat`` gives the
flat DQN's epsilon row, its rule being its own greedy choice). ``--tag NAME`` reads the series of
``hierarchy.py --tag NAME`` (``runs/hierarchy_<NAME>/``) and writes ``hierarchy_<NAME>_rule.*``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from hierarchy import series

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "hierarchy"
PRIORITY = ("enemies", "shards", "beacon")  # by reward: +10 per roach, +1 per shard, +1 per beacon


def rule_masks(agent, avail: np.ndarray) -> np.ndarray:
    """Per row, the one option the rule allows: the first skill of ``PRIORITY`` whose objective is
    on screen; else every primitive move (the controller's greedy choice among them)."""
    objective = [getattr(o, "objective", None) for o in agent.options]
    primitive = np.array([o is None for o in objective])
    ranked = [i for goal in PRIORITY for i, o in enumerate(objective) if o == goal]  # the skills, by priority
    masks = np.zeros_like(avail)
    for r in range(len(avail)):
        first = next((i for i in ranked if avail[r, i]), None)
        if first is None:
            masks[r] = primitive
        else:
            masks[r, first] = True
    return masks


MODES = {"learned": "learned", "eps": "learned, epsilon 0.05", "rule": "rule"}


def play(run_dir: Path, episodes: int, mode: str) -> dict:
    """Test episodes of ``run_dir``'s last checkpoint, its options chosen as ``mode`` says."""

    from sc2hrl.agents.base import epsilon_greedy
    from sc2hrl.config.run_config import load_run_config
    from sc2hrl.loops.rollout import rollout_vector
    from sc2hrl.wiring.agents import load_acting_agent
    from sc2hrl.wiring.envs import build_batched_env, build_env

    _, cfg = load_run_config(run_dir)
    probe = build_env(cfg)
    agent, _ = load_acting_agent(run_dir, cfg, probe, "latest", best_falls_back=False)
    probe.close()
    if mode == "rule":  # the controller chooses greedily among what the rule allows (one option, or the moves)
        agent.initiation_sets = True
        agent._initiation = lambda avail: None if avail is None else rule_masks(agent, avail)
    elif mode == "eps":
        controller, rng = agent.controller, np.random.default_rng(20000)
        controller.act_batch = lambda obs, infos=None, streams=None, masks=None, **_: epsilon_greedy(
            rng, controller.greedy, obs, 0.05, controller.n_actions)
    res = rollout_vector(agent, build_batched_env(cfg, episodes), seed=20000)
    return {"mean": float(res.scores.mean()), "std": float(res.scores.std()), "episodes": len(res.scores)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument("--kinds", default="array,distilled,scripted")
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--tag", default="", help="the series of hierarchy.py --tag NAME")
    args = parser.parse_args()
    try:
        stem = series(args.tag)
    except ValueError as e:
        parser.error(str(e))
    runs = OUT.parent / "runs" / stem
    import torch

    torch.set_num_threads(1)
    store = OUT / f"{stem}_rule.json"
    out: dict = json.loads(store.read_text()) if store.exists() else {}
    for seed in args.seeds.split(","):
        for kind in args.kinds.split(","):
            run_dir = runs / f"s{seed}" / f"hdrln_{kind}"
            if not (run_dir / "checkpoints").exists():
                raise SystemExit(f"no run {run_dir}: run benchmarks/hierarchy.py --seeds {seed}"
                                 + (f" --tag {args.tag}" if args.tag else "") + " first")
            out.setdefault(kind, {})[seed] = {mode: play(run_dir, args.episodes, mode) for mode in MODES}
            print(kind, seed, out[kind][seed], flush=True)
    store.write_text(json.dumps(out, indent=1))
    seeds = sorted({s for by_seed in out.values() for s in by_seed}, key=int)
    lines = ["# Learned controllers against a fixed rule (complex domain)\n",
             f"`python benchmarks/hierarchy_rule.py --seeds {','.join(seeds)} --kinds {','.join(out)} --episodes "
             f"{args.episodes}" + (f" --tag {args.tag}" if args.tag else "")
             + f"`: each seed's HDRLN run of `{stem}.md` (last checkpoint), {args.episodes} greedy "
             "episodes on the batched engine core (seeds 20000+, one per world), its options chosen by its own "
             "controller ('learned'), by it with a random option 5% of the time ('learned, epsilon 0.05', the last "
             "training epsilon) or by the rule: the skill of an objective on screen, roaches before shards "
             "before the beacon, else the controller's best primitive move ('rule').\n",
             "| agent | options chosen by | " + " | ".join(f"seed {s}" for s in seeds) + " | mean |",
             "|" + "---|" * (len(seeds) + 3)]
    for kind, by_seed in out.items():
        for mode, label in MODES.items():
            cells = [by_seed.get(s, {}).get(mode) for s in seeds]
            lines.append(f"| {kind} | {label} | " + " | ".join(f"{c['mean']:.2f} +- {c['std']:.1f}" if c else ""
                                                               for c in cells)
                         + f" | {np.mean([c['mean'] for c in cells if c]):.2f} |")
    text = "\n".join(lines) + "\n"
    (OUT / f"{stem}_rule.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
