"""Why the DQN grid agents fail on DefeatRoaches: fixed targeting rules through the same action space.

    python benchmarks/dr_targeting.py [--episodes 100] [--grid 20] [--step-mul 8]

Each rule clicks one cell of the ``--grid`` x ``--grid`` Attack_screen grid per agent step
(``--step-mul`` game loops, 8 by default), the action space of ``best_grid_dr`` / ``dqn_fast_dr``, on the batched engine core
(test seeds 20000+). A click on a cell holding a roach focuses the squad's fire on it until it
dies or the next click; a click on an empty cell is an attack-move, on which each marine fires
at the roach nearest to it. The rules read the true unit positions and hit points:

- ``weakest``: the roach with the fewest hit points (the scripted ``FocusFireExpert``'s goal);
- ``first``: the roach in the lowest unit slot (one fixed roach until it dies);
- ``nearest``: the roach nearest to the squad's centre;
- ``random roach``: a uniformly drawn living roach, drawn again every step;
- ``centroid``: the cell under the roaches' centre (mostly an attack-move);
- ``random cell``: a uniformly drawn cell (the epsilon = 1 agent);
- ``kill time``: the roach with the fewest hit points per marine within 5.9 of it (the soonest kill);
- ``most in range``: the roach the most marines are within 5.9 of (ties: the weakest);
- ``line end``: the roach at an end of the roaches' line (farthest from its mean y; ties: the weakest);
- ``kite``: stutter-step, the one rule that also clicks Move_screen (the same 20 x 20 cells, 800 actions
  in all): while fewer than half of the marines have their weapon ready and a roach is within
  ``KITE_NEAR`` of a marine, Move the squad to the cell ``KITE_BACK`` world units from its centre away
  from the roaches' centre (along the wall when that point leaves the playable region); otherwise the
  ``kill time`` click. Marines outrange roaches (5 against 4) at equal speed, so stepping back while
  the weapons cool down keeps them out of reach, as far as one command per agent step can time it.

``kill time``, ``most in range`` and ``line end`` ask whether a smarter squad-level choice than the
weakest roach pays; ``kite`` whether orders beside the choice of target do, and at which step_mul.

Writes ``benchmarks/results/defeat_roaches/dr_targeting.md``.

    python benchmarks/dr_targeting.py --runs dr_dqn_fast_combat_s0,dr_dqn_fast_combat_order_s0 [--episodes 100]

measures trained grid runs instead (names under ``benchmarks/results/runs/`` or paths): their
greedy policy (best.pt) on the same test worlds, and what it clicks: the share of no-ops, of
clicks on a cell holding a roach (an order on that roach; every other click is an attack-move),
and of clicks that change the clicked cell. Rows accumulate in ``dr_policies.md`` by run.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from sc2hrl.engine import camera, units
from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.envs import channels
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv

OUT = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "defeat_roaches"
RUNS = OUT.parent / "runs"
RULES = ("weakest", "first", "nearest", "random roach", "centroid", "random cell", "kill time", "most in range",
         "line end", "kite")
NEAR = 5.9  # a marine this close (centre to centre) to a roach has it in range (5 + the two radii 0.375 + 0.5)
KITE_NEAR = 5.5  # kite: step back only while a roach is this close (centre to centre) to a marine
KITE_BACK = 3.0  # kite: world units from the squad's centre to the point it steps back to
WALL = 0.5  # kite: how far inside the playable region's edge a step-back point stays


def choose(rule: str, world, w: int, actions: GridActions, rng: np.random.Generator) -> int:
    """The cell ``rule`` clicks in world ``w`` (for ``kite``: an index of :class:`KiteActions`)."""
    enemy = world.alive[w] & (world.alliance[w] == units.ENEMY)
    if rule == "random cell":
        return int(rng.integers(actions.n))
    if not enemy.any():
        return actions.n // 2
    ex, ey = camera.world_to_screen(world.pos[w, enemy, 0], world.pos[w, enemy, 1], actions.geometry.size)
    own = world.alive[w] & (world.alliance[w] == units.SELF)
    if rule == "centroid":
        return actions.action_for(None, (ex.mean(), ey.mean()))
    if rule == "weakest":
        k = int(np.argmin(world.hp[w, enemy]))
    elif rule == "first":
        k = 0
    elif rule in ("kill time", "most in range", "line end", "kite") and own.any():
        epos, opos, hp = world.pos[w, enemy, :2], world.pos[w, own, :2], world.hp[w, enemy]
        near = (np.linalg.norm(epos[:, None] - opos[None], axis=2) <= NEAR).sum(axis=1)
        if rule in ("kill time", "kite"):
            k = int(np.argmin(hp / np.maximum(near, 0.5)))
            if rule == "kite":
                return kite(actions, epos, opos, world.cd[w, own], k)
        elif rule == "most in range":
            k = int(np.lexsort((hp, -near))[0])
        else:
            k = int(np.lexsort((hp, -np.abs(epos[:, 1] - epos[:, 1].mean())))[0])
    elif rule == "nearest" and own.any():
        ax, ay = camera.world_to_screen(world.pos[w, own, 0].mean(), world.pos[w, own, 1].mean(),
                                        actions.geometry.size)
        k = int(np.argmin((ex - ax) ** 2 + (ey - ay) ** 2))
    else:  # random roach (or nearest without a squad)
        k = int(rng.integers(len(ex)))
    return actions.action_for(None, (ex[k], ey[k]))


class KiteActions(GridActions):
    """The ``kite`` rule's space: the Attack_screen grid the other rules click (indices ``0 .. cells - 1``),
    then Move_screen at the same cells (``cells .. 2 cells - 1``)."""

    def __init__(self, rows: int, cols: int):
        super().__init__(rows, cols, function="Attack_screen")
        self.move_id = SCREEN_FUNCTIONS["Move_screen"]

    @property
    def cells(self) -> int:
        return self.rows * self.cols

    @property
    def n(self) -> int:
        return 2 * self.cells

    def function_of(self, index):
        return self.function_id if int(index) < self.cells else self.move_id

    def target(self, index, army_xy, enemy_xy=None, screen=None):
        return super().target(int(index) % self.cells, army_xy)


def kite(actions: KiteActions, epos, opos, cooldown, k: int) -> int:
    """The ``kite`` rule's index from the roaches' and marines' world positions ``epos``, ``opos``
    and the marines' weapon ``cooldown`` (game loops): step back (Move_screen) while most weapons
    cool down with a roach near, else Attack_screen on roach ``k``'s cell."""
    size = actions.geometry.size
    if (cooldown <= 0).mean() < 0.5 and np.linalg.norm(epos[:, None] - opos[None], axis=2).min() < KITE_NEAR:
        centre = opos.mean(axis=0)
        away = centre - epos.mean(axis=0)
        away /= np.linalg.norm(away) + 1e-9
        x0, y0, x1, y1 = camera.PLAYABLE
        lo, hi = np.array([x0, y0]) + WALL, np.array([x1, y1]) - WALL
        goal = centre + KITE_BACK * away
        if np.any(goal < lo) or np.any(goal > hi):  # at the wall: slide along it, towards the open side
            side = np.array([-away[1], away[0]])
            if np.dot(side, (lo + hi) / 2 - centre) < 0:
                side = -side
            goal = centre + KITE_BACK * side
        gx, gy = camera.world_to_screen(*np.clip(goal, lo, hi), size)
        return actions.cells + actions.action_for(None, (gx, gy))
    ex, ey = camera.world_to_screen(epos[k, 0], epos[k, 1], size)
    return actions.action_for(None, (ex, ey))


def play(rule: str, episodes: int, grid: int, step_mul: int = 8, seed: int = 20000) -> np.ndarray:
    """Game scores of ``episodes`` episodes of ``rule`` (all worlds stepped together)."""
    space = KiteActions(grid, grid) if rule == "kite" else GridActions(grid, grid, function="Attack_screen")
    env = BatchedMinigameEnv("DefeatRoaches", episodes, seed=seed, step_mul=step_mul, action_space=space)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    scores, done = np.zeros(episodes), np.zeros(episodes, bool)
    while not done.all():
        acts = np.array([choose(rule, env.world, w, env.actions, rng) for w in range(episodes)])
        _, _, terminated, truncated, info = env.step(acts)
        scores += np.where(done, 0.0, info["score"])
        done |= terminated | truncated
    return scores


def roach_cells(world, w: int, actions: GridActions) -> set[int]:
    """The grid cells that hold a living roach of world ``w``."""
    enemy = world.alive[w] & (world.alliance[w] == units.ENEMY)
    ex, ey = camera.world_to_screen(world.pos[w, enemy, 0], world.pos[w, enemy, 1], actions.geometry.size)
    return {actions.action_for(None, (x, y)) for x, y in zip(ex, ey)}


def policy_stats(run: Path, episodes: int, seed: int = 20000) -> dict:
    """Score and click statistics of a grid run's greedy policy (best.pt), one world per episode; for a
    run with the grid's retreat (``experiment=ablations/dqfd_dr_kite``) also how often it retreats, and how it
    agrees with ``KiteExpert`` (its demonstrator) in the states the policy itself reaches."""
    from sc2hrl.agents.minigame_experts import KiteExpert
    from sc2hrl.config.run_config import load_run_config
    from sc2hrl.wiring.agents import load_acting_agent
    from sc2hrl.wiring.envs import build_batched_env

    run_dir, cfg = load_run_config(run)
    envs = build_batched_env(cfg, episodes)
    agent, path = load_acting_agent(run_dir, cfg, envs, "best")
    world, actions = envs.unwrapped.world, envs.unwrapped.actions
    cells = actions.rows * actions.cols
    retreat = getattr(actions, "retreat_index", None)
    expert = KiteExpert(**_expert_kwargs(cfg)) if retreat is not None else None
    obs, info = envs.reset(seed=seed)
    scores, done = np.zeros(episodes), np.zeros(episodes, bool)
    last = np.full(episodes, -1)
    n = {"actions": 0, "noop": 0, "on_roach": 0, "changes": 0, "retreat": 0, "expert_retreat": 0,
         "both_retreat": 0, "expert_attack": 0, "same_attack": 0}
    while not done.all():
        acts = np.asarray(agent.act_batch(obs, None))
        for w in np.flatnonzero(~done):
            a = int(acts[w])
            n["actions"] += 1
            if expert is not None:
                e = expert(None, {"action_space": actions, "units": info["units"][w]})
                n["retreat"] += a == retreat
                n["expert_retreat"] += e == retreat
                n["both_retreat"] += a == e == retreat
                n["expert_attack"] += e < cells
                n["same_attack"] += a == e < cells
            if a == retreat:
                continue
            if a >= cells:
                n["noop"] += 1
                continue
            n["on_roach"] += a in roach_cells(world, w, actions)
            n["changes"] += bool(last[w] >= 0 and last[w] != a)
            last[w] = a
        obs, _, terminated, truncated, info = envs.step(acts)
        scores += np.where(done, 0.0, info["score"])
        done |= terminated | truncated
    clicks = max(n["actions"] - n["noop"] - n["retreat"], 1)
    out = {"score": float(scores.mean()), "std": float(scores.std()), "steps": n["actions"] / episodes,
           "noop": n["noop"] / n["actions"], "on_roach": n["on_roach"] / clicks, "changes": n["changes"] / clicks,
           "checkpoint": path.name}
    node = cfg.get("action_space") or {}
    tracked = "target" in channels.names(cfg.env.get("channels"))
    if isinstance(actions, GridActions) and not tracked and actions.function == "Attack_screen":
        out["snap"] = not bool(node.get("snap_to_enemy", False))  # the same greedy policy, its clicks snapped the other way
        out["snap_score"] = other_snap_score(cfg, agent, episodes, seed, out["snap"])
    if expert is not None:
        out |= {"retreat": n["retreat"] / n["actions"], "expert_retreat": n["expert_retreat"] / n["actions"],
                "retreat_recall": n["both_retreat"] / max(n["expert_retreat"], 1),
                "attack_agreement": n["same_attack"] / max(n["expert_attack"], 1),
                "its_retreats": mixed_score(cfg, agent, episodes, seed, "its retreats"),
                "its_clicks": mixed_score(cfg, agent, episodes, seed, "its clicks")}
    return out


def other_snap_score(cfg, agent, episodes: int, seed: int, snap: bool) -> float:
    """Mean score of a run's greedy policy on the same test worlds with ``action_space.snap_to_enemy``
    set to ``snap`` (the other setting than its training's): how much of its score is where its clicks
    land rather than which cell it picks."""
    import copy

    from omegaconf import open_dict

    from sc2hrl.wiring.envs import build_batched_env

    cfg = copy.deepcopy(cfg)
    with open_dict(cfg):
        cfg.action_space.snap_to_enemy = snap
    return episode_score(build_batched_env(cfg, episodes), seed, lambda obs, info: agent.act_batch(obs, None))


def episode_score(envs, seed: int, act) -> float:
    """Mean game score of one episode per world of ``envs`` (reset with ``seed``), ``act(obs, info) ->
    actions`` choosing every step."""
    obs, info = envs.reset(seed=seed)
    scores, done = np.zeros(envs.num_envs), np.zeros(envs.num_envs, bool)
    while not done.all():
        obs, _, terminated, truncated, info = envs.step(np.asarray(act(obs, info)))
        scores += np.where(done, 0.0, info["score"])
        done |= terminated | truncated
    return float(scores.mean())


def mixed_score(cfg, agent, episodes: int, seed: int, mix: str) -> float:
    """Mean score of a kiting run's greedy policy mixed with KiteExpert on the same test worlds:
    ``its retreats`` (the policy decides when to step back, the expert what to click otherwise) or
    ``its clicks`` (the expert decides when to step back, the policy's best Attack_screen or no-op
    otherwise): which half of the policy falls short of its demonstrator."""
    from sc2hrl.agents.minigame_experts import KiteExpert
    from sc2hrl.wiring.envs import build_batched_env

    envs = build_batched_env(cfg, episodes)
    actions, expert = envs.unwrapped.actions, KiteExpert(**_expert_kwargs(cfg))
    retreat = actions.retreat_index
    no_retreat = np.ones((episodes, actions.n), bool)
    no_retreat[:, retreat] = False
    def act(obs, info):
        choices = [expert.choices({"action_space": actions, "units": u}) for u in info["units"]]
        if mix == "its retreats":
            own = np.asarray(agent.act_batch(obs, None))
            return np.where(own == retreat, retreat, [attack for _, attack in choices])
        own = np.asarray(agent.act_batch(obs, None, masks=no_retreat))
        return np.array([r if r is not None else a for (r, _), a in zip(choices, own)])

    return episode_score(envs, seed, act)


def _expert_kwargs(cfg) -> dict:
    """The run's KiteExpert arguments (its target), from its env.expert config."""
    from omegaconf import OmegaConf

    node = OmegaConf.to_container(cfg.env.expert, resolve=True) if cfg.env.get("expert") else {}
    return {k: v for k, v in node.items() if not k.startswith("_")}


def policies(runs: list[str], episodes: int) -> None:
    """Measure trained runs; rows accumulate in dr_policies.json / .md."""
    store = OUT / "dr_policies.json"
    saved = json.loads(store.read_text()) if store.exists() else {}
    for name in runs:
        path = Path(name) if Path(name).is_dir() else RUNS / name
        saved[path.name] = {**policy_stats(path, episodes), "episodes": episodes}
        print(path.name, saved[path.name], flush=True)
    store.write_text(json.dumps(saved, indent=1))
    lines = ["| run | score (mean +- std) | steps per episode | no-op share | clicks on a roach cell | "
             "clicks that change the cell | retreat share (KiteExpert's in the same states) | retreats where "
             "KiteExpert retreats | KiteExpert's cell where it attacks | score: its retreats, KiteExpert's clicks "
             "| score: KiteExpert's retreats, its clicks | score with its clicks snapped (snap_to_enemy=true) or "
             "not (false), the other setting than its training's |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in sorted(saved.items()):
        kite = (f"{r['retreat']:.0%} ({r['expert_retreat']:.0%}) | {r['retreat_recall']:.0%} | "
                f"{r['attack_agreement']:.0%} | {r['its_retreats']:.2f} | {r['its_clicks']:.2f}") \
            if "its_retreats" in r else " | | | | "
        snap = f"{r['snap_score']:.2f} ({str(r['snap']).lower()})" if "snap_score" in r else ""
        lines.append(f"| {name} ({r['checkpoint']}) | {r['score']:.2f} +- {r['std']:.1f} | {r['steps']:.0f} | "
                     f"{r['noop']:.0%} | {r['on_roach']:.0%} | {r['changes']:.0%} | {kite} | {snap} |")
    text = ("# DefeatRoaches: what the trained grid policies click\n\n"
            "`python benchmarks/dr_targeting.py --runs <run,...> --episodes <n>`: each run's greedy policy "
            "(best.pt) in n test worlds (seeds 20000+) of the batched core. A click on a cell holding a roach "
            "orders the squad onto that roach; any other click is an attack-move (each marine fires at the "
            "roach nearest to it). The fixed rules of `dr_targeting.md` score 25-33 when they keep one "
            "roach and 3 when they draw it anew each step.\n\n" + "\n".join(lines) + "\n")
    (OUT / "dr_policies.md").write_text(text)
    print(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--grid", type=int, default=20)
    parser.add_argument("--step-mul", default="8", help="game loops per agent step; a list runs each")
    parser.add_argument("--runs", default="", help="trained grid runs to measure instead of the rules")
    args = parser.parse_args()
    if args.runs:
        policies(args.runs.split(","), args.episodes)
        return
    muls = [int(m) for m in args.step_mul.split(",")]
    lines = ["| rule | " + " | ".join(f"step_mul {m}: mean +- std (min, max)" for m in muls) + " |",
             "|---|" + "---|" * len(muls)]
    for rule in RULES:
        cells = []
        for m in muls:
            s = play(rule, args.episodes, args.grid, m)
            cells.append(f"{s.mean():.2f} +- {s.std():.1f} ({s.min():.0f}, {s.max():.0f})")
        lines.append(f"| {rule} | " + " | ".join(cells) + " |")
        print(lines[-1], flush=True)
    text = ("# DefeatRoaches: fixed targeting rules through the Attack_screen grid\n\n"
            f"`python benchmarks/dr_targeting.py --episodes {args.episodes} --grid {args.grid} "
            f"--step-mul {args.step_mul}`: "
            f"{args.episodes} episodes per rule on the batched engine core, test seeds {20000}+, one click of a "
            f"{args.grid} x {args.grid} Attack_screen grid per agent step (the DQN grid agents' action space; `kite` "
            "clicks the same cells with Move_screen too); the rules read the true unit positions, hit points "
            "and weapon cooldowns (see the script's docstring).\n\n"
            + "\n".join(lines) + "\n")
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "dr_targeting.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
