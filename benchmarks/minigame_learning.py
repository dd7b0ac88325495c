"""Train on the embedded minigames with the presets; 100 greedy test episodes on held-out seeds.

    python benchmarks/minigame_learning.py [--only move2beacon,defeat_roaches] [--seeds 0,1,2]
                                           [--episodes 100] [--train-episodes N] [--max-steps N]
    python benchmarks/minigame_learning.py --only <task> --seeds 0,1 --retest-epsilon 0.05
    python benchmarks/minigame_learning.py --only <per-unit task> --seeds 0,1 --retest-mask
    python benchmarks/minigame_learning.py --only <task> --seeds 0,1 --retest-checkpoint latest
    python benchmarks/minigame_learning.py --list          # the tasks, a line each

A task is a preset (``conf/experiment/<preset>.yaml``) and at most a few overrides, written beside it:
the recommended presets of the three maps, the hierarchy's roach skill, and the ablations that led
to them (the map's prefix, ``m2b/``, ``cms/``, ``dr/``). Each runs ``train.py experiment=<preset>
<overrides> seed=<s>`` for every training seed (``--train-episodes`` / ``--max-steps`` override its
budget), then ``evaluate.py checkpoint=best|latest episodes=100 seed=20000``: the test seeds 20000-20099,
which no training run or choice looks at (the periodic evaluations that pick best.pt use seeds 10000+).
It writes ``benchmarks/results/minigame_learning/``: ``README.md`` (the series' header, the per-task mean
over seeds and worst seed beside the published levels, every row with its command), ``rows.json``,
``curves.png`` (the recommended presets' evaluations during training against env steps and wall time,
mean over seeds with the range as a band, the published FullyConv level as a line) and
``ablations_<map>.png`` (every task of a map, mean over seeds). Rows of runs not re-run are kept.
``--retest-checkpoint latest`` trains nothing: it tests those runs' latest.pt beside the best.pt their validations
chose. ``--retest-epsilon E`` trains nothing: it tests those runs' checkpoints again acting epsilon-greedily
(``evaluate.py epsilon=E``, the DQN Atari protocol's 0.05); ``--retest-mask`` tests per-unit runs with the
own cell of the unit in turn masked (``evaluate.py mask_own_cell=true``).
"""

from __future__ import annotations

import argparse
import datetime
import json
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib
import matplotlib.ticker
import numpy as np
from _entry import read_rows, run_entry

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "minigame_learning"
RUNS = ROOT / "benchmarks" / "results" / "runs"
TEST_SEED = 20000  # evaluate.py's test episodes: seeds 20000-20099


@dataclass(frozen=True)
class Map:
    name: str
    fullyconv: float  # SC2LE's FullyConv (FACTS section 4)
    expert: float  # our scripted expert through the 20 x 20 grid, army as one (benchmarks/results/experts/expert_levels.md)
    target: str
    report: str
    published: str
    reaver: float | None = None  # Reaver's A2C (FACTS section 4)
    env: str = ""  # the env option


MAPS = {
    "m2b": Map("MoveToBeacon", 26, 26.26, ">= 26", "~21-22 (compass), ~8 (84x64 grid)",
               "random 1, human 26, FullyConv 26, Reaver 26.3"),
    "cms": Map("CollectMineralShards", 103, 87.52, ">= 100", "~8 (20x20 grid)",
               "random 17, human 133, FullyConv 103, Reaver 102.8"),
    "dr": Map("DefeatRoaches", 100, 37.60, ">= 100", "~30 mean, max 250 (20x20 grid)",
              "random 1, human 41, FullyConv 100, Reaver 72.5"),
    "fadz": Map("FindAndDefeatZerglings", 45, 48.2, ">= 22.1 (Reaver)", "-", "random 4, human 46, FullyConv 45, Reaver 22.1",
                22.1, "find_and_defeat_zerglings"),
    "dzb": Map("DefeatZerglingsAndBanelings", 62, 298.0, ">= 56.8 (Reaver)", "-",
               "random 23, human 729, FullyConv 62, Reaver 56.8", 56.8, "defeat_zerglings_and_banelings"),
    "cmag": Map("CollectMineralsAndGas", 3978, 4632.4, ">= 2267.5 (Reaver)", "-",
                "random 12, human 6880, FullyConv 3978, Reaver 2267.5", 2267.5, "collect_minerals_and_gas"),
    "bm": Map("BuildMarines", 3, 114.0, ">= 3 (FullyConv)", "-", "random < 1, human 138, FullyConv 3", None, "build_marines"),
}
# the generic agent's maps (experiment=sc2le env=<map>), in SC2LE's order
SC2LE = ("m2b", "cms", "fadz", "dr", "dzb", "cmag", "bm")
MAPS["m2b"] = Map(**{**MAPS["m2b"].__dict__, "reaver": 26.3, "env": "move2beacon"})
MAPS["cms"] = Map(**{**MAPS["cms"].__dict__, "reaver": 102.8, "env": "collect_mineral_shards"})
MAPS["dr"] = Map(**{**MAPS["dr"].__dict__, "reaver": 72.5, "env": "defeat_roaches"})


@dataclass(frozen=True)
class Task:
    """``train.py experiment=<preset> <overrides>`` on map ``map`` (a key of MAPS); ``note``: what it is."""

    preset: str
    overrides: list[str] = field(default_factory=list)
    map: str = ""
    note: str = ""
    extends: str = ""  # a task whose run (same seed) this one continues: a resume with the overrides it adds

    def command(self) -> list[str]:
        return [f"experiment={self.preset}", *self.overrides]

    def added(self) -> list[str]:
        """The overrides this task adds to the task it extends: what its resume passes."""
        base = TASKS[self.extends].overrides if self.extends else []
        return [o for o in self.overrides if o not in base]


@dataclass(frozen=True)
class Variant:
    """The generic agent's variant ``<prefix>/<map>``: ``experiment=<preset> env=<map> <overrides>``, drawn in
    sc2le.png in ``color``; ``extends``: the variant whose runs it continues (a resume, not a fresh run)."""

    preset: str
    overrides: list[str]
    note: str
    color: str
    extends: str = ""


SC2LE_VARIANTS = {
    "sc2le": Variant("sc2le", [], "experiment=sc2le: FullyConv, pysc2's actions, PPO", "C1"),
    # the same agent learned by A2C at Reaver's settings (experiment=sc2le_a2c)
    "sc2le_a2c": Variant("sc2le_a2c", [], "experiment=sc2le_a2c: FullyConv, pysc2's actions, A2C", "C4"),
    # the network's forward passes in bfloat16 (agent.precision): does it learn as float32 does?
    "sc2le_bf16": Variant("sc2le", ["agent.precision=bfloat16"],
                          "experiment=sc2le agent.precision=bfloat16: the same agent, forward passes in bfloat16", "C5"),
    # A2C at the values of Reaver's a2c/sc2 configs (advantages normalised, Adam lr 5e-4) instead of
    # sc2le_a2c's older ones (advantages as they are, lr 7e-4): the values Reaver's MoveToBeacon figure came from
    "sc2le_a2c_norm": Variant("sc2le_a2c", ["agent.normalize_advantages=true", "optim.lr=5e-4"],
                              "experiment=sc2le_a2c agent.normalize_advantages=true optim.lr=5e-4: Reaver's a2c/sc2 values",
                              "C7"),
    # half the preset's learning rate (chosen on seed 0 against 5e-4, 1e-3 never tried)
    "sc2le_lr1e3": Variant("sc2le", ["optim.lr=1e-3"], "experiment=sc2le optim.lr=1e-3: half the preset's learning rate",
                           "C8"),
    # ten times Reaver's entropy weight: does the early collapse onto one function go?
    "sc2le_ent": Variant("sc2le", ["agent.entropy_coef=0.01"],
                         "experiment=sc2le agent.entropy_coef=0.01: ten times the entropy weight", "C6"),
    # the preset's 500k-step runs (--max-steps 500000) resumed to 1M env steps: what twice the samples buy
    "sc2le_1m": Variant("sc2le", ["train.max_steps=1000000"],
                        "experiment=sc2le train.max_steps=1000000: the 500k runs of sc2le resumed to 1M env steps",
                        "C9", extends="sc2le"),
    # validations every 75k env steps (eval.every_steps) instead of every 640 episodes, which the long maps
    # never reach in 500k steps (their runs kept latest.pt), and 750k env steps
    "sc2le_val": Variant("sc2le", ["eval.every_episodes=0", "eval.every_steps=75000", "train.max_steps=750000"],
                         "experiment=sc2le eval.every_episodes=0 eval.every_steps=75000 train.max_steps=750000: "
                         "best.pt chosen on a validation every 75k env steps, 750k env steps", "C0"),
}


RECOMMENDED = ("move2beacon", "collect_mineral_shards", "defeat_roaches")
TASKS = {
    "move2beacon": Task("move2beacon", [], "m2b", "the recommended preset"),
    "collect_mineral_shards": Task("collect_mineral_shards", [], "cms", "the recommended preset"),
    "defeat_roaches": Task("defeat_roaches", [], "dr", "the recommended preset"),
    "skill_roaches": Task("skill_roaches", [], "dr", "the hierarchy's roach skill"),
    "m2b/grid": Task("ablations/best_grid_m2b", [], "m2b", "grid DQN over the objective channels, one façade env"),
    "m2b/compass": Task("ablations/best_compass_m2b", [], "m2b", "the compass agent (egocentric observation, 8 moves, diff shaping)"),
    "m2b/dqn_fast": Task("ablations/dqn_fast_m2b", ["train.max_steps=300000"], "m2b", "the grid DQN at speed: 64 batched worlds, FullyConv [8, 16]"),
    "m2b/ppo": Task("ablations/ppo_m2b", [], "m2b", "PPO over the 20 x 20 grid"),
    "m2b/grid_lr": Task("ablations/best_grid_m2b", ["optim.lr=0.00025", "train.episodes=80"], "m2b", "m2b/grid at a 4x lower learning rate"),
    "cms/grid": Task("ablations/best_grid_cms", [], "cms", "grid DQN over the objective channels, one façade env"),
    "cms/dqn_fast": Task("ablations/dqn_fast_cms", ["train.max_steps=500000"], "cms", "the grid DQN at speed: 64 batched worlds, FullyConv [8, 16]"),
    "cms/ppo": Task("ablations/ppo_cms", [], "cms", "PPO over the 20 x 20 grid"),
    "cms/dqn_fast_dueling": Task("ablations/dqn_fast_cms", ["network.dueling=true", "train.max_steps=500000"], "cms", "cms/dqn_fast with a dueling head"),
    "cms/dqfd": Task("ablations/dqfd_cms", [], "cms", "the army as one, from NearestShardExpert's 640 episodes (DQfD)"),
    "cms/dqfd_keep": Task("ablations/dqfd_cms", ["replay=uniform", "replay.obs_dtype=uint8", "replay.capacity=500000", "replay.keep_expert=true"], "cms", "cms/dqfd, the demonstrations never overwritten"),
    "cms/dqfd_n3": Task("ablations/dqfd_cms", ["agent.n_step=3"], "cms", "cms/dqfd with 3-step returns"),
    "cms/dqfd_n10": Task("ablations/dqfd_cms", ["agent.n_step=10", "train.max_steps=500000"], "cms", "cms/dqfd with 10-step returns"),
    "cms/dqfd_army": Task("ablations/dqfd_cms", ["env.observation.army_reach=20"], "cms", "cms/dqfd with a channel of every cell's closeness to the army's centre"),
    "cms/dqfd_mask": Task("ablations/dqfd_cms", ["action_space.mask_own_cell=true"], "cms", "cms/dqfd with no action onto a cell holding a marine"),
    "cms/dqfd_army_mask": Task("ablations/dqfd_cms", ["env.observation.army_reach=20", "action_space.mask_own_cell=true"], "cms", "cms/dqfd with both"),
    "cms/dqfd_obj": Task("ablations/dqfd_cms", ["action_space.mask_off_objective=true"], "cms", "cms/dqfd with clicks onto shard cells only"),
    "cms/dqfd_ev100": Task("ablations/dqfd_cms", ["eval.episodes=100"], "cms", "cms/dqfd, best.pt chosen on 100 evaluation episodes"),
    "cms/units_turn_1step": Task("collect_mineral_shards", ["env.channels=[turn]", "agent.n_step=1", "train.max_steps=1000000", "eval.episodes=20"], "cms", "per-unit control marked by the turn channel alone, 1-step returns"),
    "cms/units_1step": Task("collect_mineral_shards", ["agent.n_step=1", "eval.episodes=20"], "cms", "collect_mineral_shards with 1-step returns, 20-episode evaluations"),
    "cms/units_reach29_1step": Task("collect_mineral_shards", ["env.channels=[{name:turn_distance,reach:29}]", "agent.n_step=1", "eval.episodes=20"], "cms", "cms/units_1step, the closeness reaching over the whole grid"),
    "cms/units_mask_1step": Task("collect_mineral_shards", ["agent.n_step=1", "action_space.mask_own_cell=true", "eval.episodes=20"], "cms", "cms/units_1step, the marine in turn never sent to its own cell"),
    "cms/units_ev20": Task("collect_mineral_shards", ["eval.episodes=20"], "cms", "collect_mineral_shards, best.pt chosen on 20 evaluation episodes"),
    "cms/units_demo1280_1step": Task("collect_mineral_shards", ["agent.supervised_episodes=1280", "agent.n_step=1", "eval.episodes=20"], "cms", "cms/units_1step from twice the demonstrations"),
    "cms/units_ev20_1m": Task("collect_mineral_shards", ["train.max_steps=1000000", "eval.episodes=20"], "cms", "cms/units_ev20 for 1M env steps"),
    "cms/units_n20_ev20": Task("collect_mineral_shards", ["agent.n_step=20", "eval.episodes=20"], "cms", "cms/units_ev20 with 20-step returns"),
    "dr/grid": Task("ablations/best_grid_dr", [], "dr", "grid DQN over the objective channels, one façade env"),
    "dr/dqn_fast": Task("ablations/dqn_fast_dr", ["train.max_steps=500000"], "dr", "the grid DQN at speed: 64 batched worlds, FullyConv [8, 16]"),
    "dr/ppo": Task("ablations/ppo_dr", [], "dr", "PPO over the 20 x 20 Attack_screen grid"),
    "dr/combat": Task("ablations/skill_roaches_fast", [], "dr", "dr/dqn_fast on reward=combat (damage dealt and taken)"),
    "dr/combat_hp": Task("ablations/skill_roaches_fast", ["env.observation.hp_levels=4"], "dr", "dr/combat seeing the roaches' hit points (4 levels)"),
    "dr/combat_noop": Task("ablations/skill_roaches_fast", ["action_space.noop=true"], "dr", "dr/combat with the grid's no-op"),
    "dr/combat_order": Task("ablations/skill_roaches_fast", ["env.channels=[order]", "action_space.noop=true"], "dr", "dr/combat with the no-op and the order channel"),
    "dr/combat_expert": Task("ablations/skill_roaches_fast", ["agent.supervised_episodes=1280", "train.max_steps=1000000"], "dr", "dr/combat, FocusFireExpert playing the first 1280 episodes"),
    "dr/combat_order_expert": Task("ablations/skill_roaches_fast", ["env.channels=[order]", "agent.supervised_episodes=1280", "action_space.noop=true"], "dr", "dr/combat_order, FocusFireExpert playing the first 1280 episodes"),
    "dr/combat_order_dqfd": Task("ablations/skill_roaches_dqfd", ["env.channels=[order]", "action_space.noop=true"], "dr", "dr/combat_order from FocusFireExpert's demonstrations (DQfD)"),
    "dr/combat_order_dqfd_half": Task("ablations/skill_roaches_dqfd", ["env.channels=[order]", "action_space.noop=true", "replay=uniform", "replay.obs_dtype=uint8", "replay.capacity=500000", "replay.keep_expert=true", "replay.expert_fraction=0.5"], "dr", "the same, half of every batch drawn from the demonstrations"),
    "dr/combat_order_dqfd_n3": Task("ablations/skill_roaches_dqfd", ["env.channels=[order]", "agent.n_step=3", "action_space.noop=true"], "dr", "dr/combat_order_dqfd with 3-step returns"),
    "dr/combat_order_dqfd_n10": Task("ablations/skill_roaches_dqfd", ["env.channels=[order]", "agent.n_step=10", "action_space.noop=true"], "dr", "dr/combat_order_dqfd with 10-step returns"),
    "dr/dqfd": Task("ablations/dqfd_dr", [], "dr", "dr/combat_order_dqfd seeing the roaches' hit points (ablations/dqfd_dr)"),
    "dr/kite_no_target_no_snap_ev20": Task("defeat_roaches", ["env.channels=[order,weapon]", "action_space.snap_to_enemy=false", "eval.episodes=20"], "dr", "defeat_roaches without the target channel and the snap, 20-episode evaluations"),
    "dr/kite_weakest_no_target_no_snap_ev20": Task("defeat_roaches", ["env.channels=[order,weapon]", "env.expert.target=weakest", "action_space.snap_to_enemy=false", "eval.episodes=20"], "dr", "the same, KiteExpert firing at the weakest roach"),
    "dr/kite_no_snap_ev20": Task("defeat_roaches", ["action_space.snap_to_enemy=false", "eval.episodes=20"], "dr", "defeat_roaches without the snap, 20-episode evaluations"),
    "dr/kite_ev20": Task("defeat_roaches", ["eval.episodes=20"], "dr", "defeat_roaches, best.pt chosen on 20 evaluation episodes"),
    "dr/kite_demo384": Task("defeat_roaches", ["agent.supervised_episodes=384"], "dr", "defeat_roaches from twice the demonstrations"),
    "dr/kite_weakest_no_snap_ev20": Task("defeat_roaches", ["env.expert.target=weakest", "action_space.snap_to_enemy=false", "eval.episodes=20"], "dr", "dr/kite_no_snap_ev20, KiteExpert firing at the weakest roach"),
    "dr/kite_pretrain_no_snap_ev20": Task("defeat_roaches", ["agent.pretrain_steps=20000", "action_space.snap_to_enemy=false", "eval.episodes=20"], "dr", "dr/kite_no_snap_ev20 with 20,000 pre-training steps on the demonstrations"),
    "dr/skill_dqfd": Task("ablations/skill_roaches_dqfd", [], "dr", "the roach skill's line: dr/combat from FocusFireExpert's demonstrations"),
    "dr/skill_dqfd_pretrain": Task("ablations/skill_roaches_dqfd", ["agent.pretrain_steps=20000"], "dr", "dr/skill_dqfd with 20,000 pre-training steps"),
    "dr/skill_dqfd_hp4": Task("ablations/skill_roaches_dqfd", ["env.observation.hp_levels=4"], "dr", "dr/skill_dqfd seeing the hit points in 4 levels"),
    "dr/skill_dqfd_hp4_obj": Task("ablations/skill_roaches_dqfd", ["env.observation.hp_levels=4", "action_space.mask_off_objective=true"], "dr", "dr/skill_dqfd_hp4 with clicks onto roach cells only"),
    "dr/skill_dqfd_hp16": Task("ablations/skill_roaches_dqfd", ["env.observation.hp_levels=16"], "dr", "dr/skill_dqfd seeing the hit points in 16 levels"),
    "dr/skill_ev20": Task("skill_roaches", ["eval.episodes=20"], "dr", "skill_roaches, best.pt chosen on 20 evaluation episodes"),
    # the generic agent and its variants (SC2LE_VARIANTS), on every SC2LE map (sampled tests)
    **{f"{prefix}/{m}": Task(v.preset, [f"env={MAPS[m].env}", *v.overrides], m, v.note,
                             f"{v.extends}/{m}" if v.extends else "")
       for prefix, v in SC2LE_VARIANTS.items() for m in SC2LE},
}
# the rows' task names before the tasks named their presets (the same configs: each old task composes to
# its new task's preset and overrides, checked when they were renamed)
RENAMED = {
    "mtb_dqn_fast_dqfd": "move2beacon",
    "cms_dqn_fast_dqfd_units_n10_ev100": "collect_mineral_shards",
    "dr_dqn_fast_kite_dqfd_target_snap_ev100": "defeat_roaches",
    "dr_dqn_fast_combat_dqfd_hp16_snap_ev100": "skill_roaches",
    "mtb_grid": "m2b/grid",
    "mtb_compass": "m2b/compass",
    "mtb_dqn_fast": "m2b/dqn_fast",
    "mtb_ppo": "m2b/ppo",
    "mtb_grid_lr": "m2b/grid_lr",
    "cms_grid": "cms/grid",
    "cms_dqn_fast": "cms/dqn_fast",
    "cms_ppo": "cms/ppo",
    "cms_dqn_fast_dueling": "cms/dqn_fast_dueling",
    "cms_dqn_fast_dqfd": "cms/dqfd",
    "cms_dqn_fast_dqfd_keep": "cms/dqfd_keep",
    "cms_dqn_fast_dqfd_n3": "cms/dqfd_n3",
    "cms_dqn_fast_dqfd_n10": "cms/dqfd_n10",
    "cms_dqn_fast_dqfd_army": "cms/dqfd_army",
    "cms_dqn_fast_dqfd_mask": "cms/dqfd_mask",
    "cms_dqn_fast_dqfd_army_mask": "cms/dqfd_army_mask",
    "cms_dqn_fast_dqfd_obj": "cms/dqfd_obj",
    "cms_dqn_fast_dqfd_ev100": "cms/dqfd_ev100",
    "cms_dqn_fast_dqfd_units": "cms/units_turn_1step",
    "cms_dqn_fast_dqfd_units_dist": "cms/units_1step",
    "cms_dqn_fast_dqfd_units_reach29": "cms/units_reach29_1step",
    "cms_dqn_fast_dqfd_units_mask": "cms/units_mask_1step",
    "cms_dqn_fast_dqfd_units_n10": "cms/units_ev20",
    "cms_dqn_fast_dqfd_units_dist_demo1280": "cms/units_demo1280_1step",
    "cms_dqn_fast_dqfd_units_n10_long": "cms/units_ev20_1m",
    "cms_dqn_fast_dqfd_units_n20": "cms/units_n20_ev20",
    "dr_grid": "dr/grid",
    "dr_dqn_fast": "dr/dqn_fast",
    "dr_ppo": "dr/ppo",
    "dr_dqn_fast_combat": "dr/combat",
    "dr_dqn_fast_combat_hp": "dr/combat_hp",
    "dr_dqn_fast_combat_noop": "dr/combat_noop",
    "dr_dqn_fast_combat_order": "dr/combat_order",
    "dr_dqn_fast_combat_expert": "dr/combat_expert",
    "dr_dqn_fast_combat_order_expert": "dr/combat_order_expert",
    "dr_dqn_fast_combat_order_dqfd": "dr/combat_order_dqfd",
    "dr_dqn_fast_combat_order_dqfd_half": "dr/combat_order_dqfd_half",
    "dr_dqn_fast_combat_order_dqfd_n3": "dr/combat_order_dqfd_n3",
    "dr_dqn_fast_combat_order_dqfd_n10": "dr/combat_order_dqfd_n10",
    "dr_dqn_fast_combat_order_dqfd_hp": "dr/dqfd",
    "dr_dqn_fast_kite_dqfd": "dr/kite_no_target_no_snap_ev20",
    "dr_dqn_fast_kite_dqfd_weakest": "dr/kite_weakest_no_target_no_snap_ev20",
    "dr_dqn_fast_kite_dqfd_target": "dr/kite_no_snap_ev20",
    "dr_dqn_fast_kite_dqfd_target_snap": "dr/kite_ev20",
    "dr_dqn_fast_kite_dqfd_target_snap_ev100_demo384": "dr/kite_demo384",
    "dr_dqn_fast_kite_dqfd_target_weakest": "dr/kite_weakest_no_snap_ev20",
    "dr_dqn_fast_kite_dqfd_target_pre": "dr/kite_pretrain_no_snap_ev20",
    "dr_dqn_fast_combat_dqfd": "dr/skill_dqfd",
    "dr_dqn_fast_combat_dqfd_pre": "dr/skill_dqfd_pretrain",
    "dr_dqn_fast_combat_dqfd_hp": "dr/skill_dqfd_hp4",
    "dr_dqn_fast_combat_dqfd_hp_obj": "dr/skill_dqfd_hp4_obj",
    "dr_dqn_fast_combat_dqfd_hp16": "dr/skill_dqfd_hp16",
    "dr_dqn_fast_combat_dqfd_hp16_snap": "dr/skill_ev20",
}


def curve(run_dir: Path) -> list[list[float]]:
    """(env step, wall s, mean score) of every evaluation during training."""
    path = run_dir / "results" / "train_evaluations.csv"
    if not path.exists():
        return []
    wall = {int(r["episode"]): float(r["wall_time"]) for r in read_rows(run_dir / "results" / "episodes.csv")}
    return [[int(r["step"]), round(wall.get(int(r["episode"]), float("nan")), 1), float(r["mean_score"])]
            for r in read_rows(path)]


def run_dir_of(task: str, seed: int) -> Path:
    return RUNS / "minigame_learning" / f"{task.replace('/', '__')}_s{seed}"


def command(task: str, seed: int, episodes: int, train_episodes: int | None, max_steps: int | None) -> str:
    return (f"python benchmarks/minigame_learning.py --only {task} --seeds {seed} --episodes {episodes}"
            + (f" --train-episodes {train_episodes}" if train_episodes else "")
            + (f" --max-steps {max_steps}" if max_steps else ""))


def bench(task: str, seed: int, episodes: int, train_episodes: int | None, max_steps: int | None = None) -> dict:
    spec = TASKS[task]
    run_dir = run_dir_of(task, seed)
    shutil.rmtree(run_dir, ignore_errors=True)
    budget = [f"train.episodes={train_episodes}"] if train_episodes else []
    budget += [f"train.max_steps={max_steps}"] if max_steps else []
    source = run_dir_of(spec.extends, seed) if spec.extends else None
    resumed = None
    if source is not None and (source / "checkpoints" / "latest.pt").exists():
        # continue the extended task's run in a copy of its directory (its own tests left behind): training
        # resumes exactly where that run stopped, so this equals a fresh run of the task's own command
        shutil.copytree(source, run_dir, ignore=shutil.ignore_patterns("eval", "eval_*"))
        before = read_rows(run_dir / "results" / "episodes.csv")[-1]
        resumed = {"task": spec.extends, "train_steps": int(before["step"]), "wall_s": float(before["wall_time"])}
        run_entry("train.py", f"resume={run_dir}", *spec.added(), *budget, "train.progress=false")
    else:
        if source is not None:
            print(f"{task}: no run of {spec.extends} seed {seed} in {source}: training from scratch")
        train_s = run_entry("train.py", *spec.command(), f"seed={seed}", *budget, "train.progress=false",
                            f"hydra.run.dir={run_dir}")
    last = read_rows(run_dir / "results" / "episodes.csv")[-1]
    if resumed is not None:
        # the whole run's training wall time (the loop's clock carries over a resume), start-up not counted
        train_s = float(last["wall_time"])
    which = "best" if (run_dir / "checkpoints" / "best.pt").exists() else "latest"
    # the generic agent's tests: one episode per world of a batched core seeded TEST_SEED (its façade tests
    # would take as long as its training on the long maps)
    batched = ["batched=true"] if spec.preset.startswith("sc2le") else []
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={which}", f"episodes={episodes}", f"seed={TEST_SEED}",
              *batched, "progress=false", f"hydra.run.dir={run_dir}/eval")
    scores = np.array([float(r["score"]) for r in read_rows(run_dir / "results" / "evaluations.csv")])
    return {"task": task, "seed": seed, "experiment": " ".join(spec.command()), "checkpoint": which,
            "mean": float(scores.mean()), "std": float(scores.std()), "max": float(scores.max()), "episodes": len(scores),
            "train_steps": int(last["step"]), "train_episodes": int(last["episode"]), "train_s": round(train_s),
            "curve": curve(run_dir), "commit": commit(), "date": datetime.date.today().isoformat(),
            "command": command(task, seed, episodes, train_episodes, max_steps),
            **({"resumed_from": resumed} if resumed else {})}


def commit() -> str:
    out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return out.stdout.strip() or "unknown"


def retest(row: dict, episodes: int, epsilon: float = 0.0, mask_own_cell: bool = False, checkpoint: str = "") -> None:
    """Test a benchmarked run again: its checkpoint acting epsilon-greedily (``evaluate.py epsilon=``) or
    with the own-cell mask (``evaluate.py mask_own_cell=true``), how much of the greedy score the endless
    loops of a deterministic policy cost; or another of its checkpoints (``checkpoint``: latest against the
    best.pt the validations chose), under the row's own test protocol. Kept in the row."""
    if checkpoint:
        flag, label, out_name = "--retest-checkpoint", f"checkpoint={checkpoint}", f"eval_checkpoint_{checkpoint}"
        tail = f"--retest-checkpoint {checkpoint}"
    elif mask_own_cell:
        flag, label, out_name, tail = "--retest-mask", "mask_own_cell=true", "eval_mask_own_cell", "--retest-mask"
    else:
        flag, label, out_name = "--retest-epsilon", f"epsilon={epsilon:g}", f"eval_epsilon_{epsilon:g}"
        tail = f"--retest-epsilon {epsilon:g}"
    run_dir = run_dir_of(row["task"], row["seed"])
    if not (run_dir / "checkpoints").exists():
        sys.exit(f"{flag}: no run directory {run_dir} (this checkout has not trained it)")
    if checkpoint and not (run_dir / "checkpoints" / f"{checkpoint}.pt").exists():
        sys.exit(f"{flag}: {run_dir} has no checkpoints/{checkpoint}.pt")
    out = run_dir / out_name
    # the generic agent's tests: one episode per world of a batched core, as in bench()
    batched = ["batched=true"] if TASKS[row["task"]].preset.startswith("sc2le") else []
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={checkpoint or row['checkpoint']}", f"episodes={episodes}",
              f"seed={TEST_SEED}", *([] if checkpoint else [f"epsilon={epsilon}"]),
              *(["mask_own_cell=true"] if mask_own_cell else []), *batched, "progress=false", f"hydra.run.dir={out}")
    scores = np.array([float(r["score"]) for r in read_rows(out / "evaluations.csv")])
    greedy = np.array([float(r["score"]) for r in read_rows(run_dir / "eval" / "evaluations.csv")])
    row.setdefault("retests", {})[label] = {
        "mean": float(scores.mean()), "std": float(scores.std()), "median": float(np.median(scores)),
        "episodes": len(scores), "greedy_median": float(np.median(greedy)), "stuck": int((scores < 50).sum()),
        "greedy_stuck": int((greedy < 50).sum()),
        "command": f"python benchmarks/minigame_learning.py --only {row['task']} --seeds {row['seed']} "
                   f"--episodes {episodes} {tail}"}


def retest_table(saved: dict) -> str:
    """The rows' tests beside their retests (epsilon-greedy, own-cell mask, another checkpoint)."""
    lines = ["| task | seed | test: mean (median) | tested with | mean +- std (median) | episodes | command |",
             "|" + "---|" * 7]
    for _, r in sorted(saved.items()):
        tests = {f"epsilon={eps}": t for eps, t in r.get("test_epsilon", {}).items()}  # rows before "retests"
        tests.update(r.get("retests", {}))
        for label, t in sorted(tests.items()):
            lines.append(f"| {r['task']} | {r['seed']} | {r['mean']:.2f} ({t['greedy_median']:.1f}) | {label} | "
                         f"{t['mean']:.2f} +- {t['std']:.2f} ({t['median']:.1f}) | {t['episodes']} | `{t['command']}` |")
    if len(lines) == 2:
        return ""
    return ("\n\nThe same checkpoints tested again acting epsilon-greedily (`--retest-epsilon`, `evaluate.py "
            "epsilon=`) or greedily with the own cell of the unit in turn masked (`--retest-mask`, `evaluate.py "
            "mask_own_cell=true`), or the run's other checkpoint under the row's own protocol (`--retest-checkpoint "
            "latest`: the last one beside the best.pt the validations chose); test seeds 20000+:\n\n" + "\n".join(lines))


def seeds_curve(runs: list[dict], column: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The runs' evaluation curves on a common x grid (column 0: env steps, 1: wall s): x, mean, min, max."""
    curves = [np.array(r["curve"], float) for r in runs if r.get("curve")]
    curves = [c[~np.isnan(c[:, column])] for c in curves]
    curves = [c for c in curves if len(c)]
    if not curves:
        return None
    lo, hi = max(c[0, column] for c in curves), min(c[-1, column] for c in curves)
    x = np.linspace(lo, hi, 50) if hi > lo else np.array([lo])
    ys = np.stack([np.interp(x, c[:, column], c[:, 2]) for c in curves])
    return x, ys.mean(axis=0), ys.min(axis=0), ys.max(axis=0)


def by_task(saved: dict) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for _, r in sorted(saved.items()):
        out.setdefault(r["task"], []).append(r)
    return out


def finish_axis(ax, column: int, xlabel: str, ylabel: str, title: str, millions: bool) -> None:
    """Labels and title of one panel; the env-step axis (``column`` 0) in thousands or millions."""
    ax.set_xlabel(xlabel)
    ax.set_xlim(left=0)
    if column == 0:
        # millions with as many decimals as the ticks need (0.05M steps apart: 0.15M, not a second 0.1M)
        text = (lambda v, _: f"{v / 1e6:.2f}".rstrip("0").rstrip(".") + "M") if millions \
            else (lambda v, _: f"{v / 1000:.0f}k")
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(text))
    ax.set_ylabel(ylabel)
    ax.set_title(title)


def plot_recommended(saved: dict, path: Path) -> None:
    """The recommended presets' evaluations during training, one row per map: mean over seeds with the
    seeds' range as a band, against env steps (left) and wall time (right); the published FullyConv level
    and our scripted expert as lines; the legend beside the axes."""
    runs = by_task(saved)
    fig, axes = plt.subplots(len(RECOMMENDED), 2, figsize=(12, 3.0 * len(RECOMMENDED)), squeeze=False)
    for row, task in zip(axes, RECOMMENDED):
        level = MAPS[TASKS[task].map]
        for ax, column, xlabel in ((row[0], 0, "env steps"), (row[1], 1, "training wall time (s, 2 cores)")):
            got = seeds_curve(runs.get(task, []), column)
            if got is not None:
                x, mean, lo, hi = got
                n = len(runs[task])
                ax.plot(x, mean, color="C0", marker="." if len(x) == 1 else None,
                        label=f"experiment={task} (mean of {n} seeds)" if n > 1 else f"experiment={task} (1 seed)")
                if n > 1:
                    ax.fill_between(x, lo, hi, color="C0", alpha=0.25, label="range over seeds")
                for i, r in enumerate(runs[task]):  # each seed's evaluations
                    pts = np.array(r["curve"], float)
                    ax.plot(pts[:, column], pts[:, 2], ".", color="C0", alpha=0.5, ms=4,
                            label="one seed's evaluations" if i == 0 else None)
            ax.axhline(level.fullyconv, color="k", lw=1, label=f"SC2LE FullyConv {level.fullyconv}")
            ax.axhline(level.expert, color="grey", lw=1, ls=":", label=f"our scripted expert {level.expert}")
            finish_axis(ax, column, xlabel, "game score (greedy)", level.name, millions=False)
        row[1].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)


def plot_sc2le(saved: dict, path: Path) -> None:
    """The generic agent on every SC2LE map: mean over seeds (band: range) against env steps and wall time,
    SC2LE's FullyConv and Reaver's A2C as lines."""
    runs = by_task(saved)
    maps = [m for m in SC2LE if runs.get(f"sc2le/{m}")]
    if not maps:
        return
    fig, axes = plt.subplots(len(maps), 2, figsize=(15, 2.8 * len(maps)), squeeze=False)
    for row, m in zip(axes, maps):
        level = MAPS[m]
        for ax, column, xlabel in ((row[0], 0, "env steps"), (row[1], 1, "training wall time (s, 2 cores)")):
            # PPO, and the others where they ran
            for prefix, variant in SC2LE_VARIANTS.items():
                color = variant.color
                got_runs = runs.get(f"{prefix}/{m}", [])
                if not got_runs:
                    continue
                preset = " ".join(o for o in TASKS[f"{prefix}/{m}"].command() if not o.startswith("env="))
                got = seeds_curve(got_runs, column)
                if got is not None:
                    x, mean, lo, hi = got
                    n = len(got_runs)
                    ax.plot(x, mean, color=color, marker="." if len(x) == 1 else None,
                            label=f"{preset} (mean of {n} seeds)" if n > 1 else f"{preset} (1 seed)")
                    if n > 1:
                        ax.fill_between(x, lo, hi, color=color, alpha=0.25, label="range over seeds")
                else:  # no validation during training (episodes longer than the evaluation period): the test scores
                    xs = [r["train_steps"] if column == 0 else r["train_s"] for r in got_runs]
                    ax.plot(xs, [r["mean"] for r in got_runs], "o", color=color,
                            label=f"{preset}, test score per seed ({len(xs)})")
            ax.axhline(level.fullyconv, color="k", lw=1, label=f"SC2LE FullyConv {level.fullyconv}")
            if level.reaver is not None:
                ax.axhline(level.reaver, color="C2", lw=1, ls="--", label=f"Reaver A2C {level.reaver}")
            finish_axis(ax, column, xlabel, "game score (sampled)", level.name, millions=True)
            top = max(level.fullyconv, level.reaver or 0)  # the published levels clear of the frame, from 0 up
            ax.set_ylim(bottom=min(ax.get_ylim()[0], 0.0), top=max(ax.get_ylim()[1], 1.1 * top))
        row[1].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)


def plot_ablations(saved: dict, prefix: str, path: Path) -> None:
    """Every task of one map: the mean over seeds of its evaluations against env steps, the legend beside."""
    runs = by_task(saved)
    # the generic agent (sampled tests) has its own plot, sc2le.png
    tasks = [t for t in TASKS if TASKS[t].map == prefix and runs.get(t) and not t.startswith("sc2le")]
    fig, ax = plt.subplots(figsize=(13, 5.5))
    for i, task in enumerate(tasks):
        got = seeds_curve(runs[task], 0)
        if got is None:
            continue
        x, mean, _, _ = got
        style = "-" if task in RECOMMENDED or "/" not in task else ("--" if i % 2 else ":")
        ax.plot(x, mean, style, color=f"C{i % 10}", lw=2.5 if "/" not in task else 1.2,
                marker="o" if len(x) == 1 else None,  # one evaluation: a point, not an invisible line
                label=f"{task} ({len(runs[task])} seeds)")
    level = MAPS[prefix]
    ax.axhline(level.fullyconv, color="k", lw=1, label=f"SC2LE FullyConv {level.fullyconv}")
    ax.set_xlabel("env steps")
    ax.set_xlim(left=0)
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v / 1000:.0f}k"))
    ax.set_ylabel("game score (greedy, mean over seeds)")
    ax.set_title(f"{level.name}: every task of benchmarks/minigame_learning.py")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5), ncol=1 + len(tasks) // 26)
    fig.tight_layout()
    fig.savefig(path, dpi=80, bbox_inches="tight")
    plt.close(fig)


def upgrade(saved: dict) -> dict:
    """Rows keyed ``task/s<seed>``; rows of a renamed task under its new name (``ran_as``: the command
    that made them, ``command``: today's equivalent)."""
    out = {}
    for k, r in saved.items():
        task = r.get("task", k.split("/")[0])
        if task in RENAMED:
            r = {**r, "task": RENAMED[task], "ran_as": r.get("ran_as", r["command"]),
                 "command": command(RENAMED[task], r.get("seed", 0), r["episodes"], None, None)}
            r["experiment"] = " ".join(TASKS[r["task"]].command())
            for t in {**r.get("retests", {}), **r.get("test_epsilon", {})}.values():  # their commands: today's name
                t["command"] = t["command"].replace(f"--only {task} ", f"--only {r['task']} ")
            task = r["task"]
        if task in TASKS:
            r = {**r, "seed": r.get("seed", 0)}
            out[f"{task}/s{r['seed']}"] = r
    return out


def tables(saved: dict) -> str:
    runs = by_task(saved)
    summary = ["| task | preset and overrides | seeds | mean over seeds | worst seed | target | report | published |",
               "|" + "---|" * 8]
    lines = ["| task | seed | test score (mean +- std) | max | test episodes | train env steps | train episodes "
             "| train wall s | env steps/s | checkpoint |", "|" + "---|" * 10]
    for task, spec in TASKS.items():
        level = MAPS[spec.map]
        rows = runs.get(task, [])
        means = [r["mean"] for r in rows]
        if means:
            summary.append(f"| {task} | `{' '.join(spec.command())}` | {len(means)} | {np.mean(means):.2f} | "
                           f"{min(means):.2f} | {level.target} | {level.report} | {level.published} |")
        for r in rows:
            rate = r["train_steps"] / max(r["train_s"], 1)
            lines.append(f"| {task} | {r['seed']} | {r['mean']:.2f} +- {r['std']:.2f} | {r['max']:.0f} | {r['episodes']} | "
                         f"{r['train_steps']} | {r['train_episodes']} | {r['train_s']} | {rate:.0f} | {r['checkpoint']}.pt |")
    return "\n".join(summary) + "\n\nPer seed (train wall s includes start-up and the evaluations during training):\n\n" \
        + "\n".join(lines) + retest_table(saved)


def write(saved: dict) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "rows.json").write_text(json.dumps(saved, indent=1))
    plot_recommended(saved, OUT / "curves.png")
    plot_sc2le(saved, OUT / "sc2le.png")
    for prefix in ("m2b", "cms", "dr"):
        plot_ablations(saved, prefix, OUT / f"ablations_{prefix}.png")
    commands = "\n".join(f"- {k}: `{r['command']}`" + (f" (ran as `{r['ran_as']}`)" if r.get("ran_as") else "")
                         + (f", commit {r['commit']}" if r.get("commit") else "") for k, r in sorted(saved.items()))
    text = tables(saved)
    print(text)
    (OUT / "README.md").write_text(
        "# Minigames on the embedded engine: the presets and their ablations\n\n"
        "- **Status**: current.\n"
        f"- **Command**: `python benchmarks/minigame_learning.py --only <task> --seeds <s>` (each row's own below).\n"
        f"- **Tables written**: {datetime.date.today().isoformat()}, commit {commit()}.\n"
        "- **Protocol**: 100 greedy test episodes of best.pt (latest.pt where a run has none) on seeds "
        "20000-20099, which neither training nor the choice of best.pt (periodic evaluations on seeds 10000+) "
        "sees; the game's own score (not the shaped reward); a 2-core CPU machine.\n"
        "- **The generic agent** (`sc2le/<map>`: `experiment=sc2le`) is tested on sampled episodes (its policy's "
        "draws, as SC2LE and Reaver test), one per world of a batched core seeded 20000 (`evaluate.py "
        "batched=true`), the presets greedily.\n"
        "- **Plots**: `curves.png` (the recommended presets, mean over seeds and range), `sc2le.png` (the generic "
        "agent on every SC2LE map, with SC2LE's and Reaver's levels), `ablations_<map>.png`.\n"
        "- Rows marked *ran as* were trained under the task's earlier name; the task's preset and overrides "
        "compose to the same config.\n\n"
        + text + f"\n\nRows came from:\n{commands}\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=",".join(RECOMMENDED))
    parser.add_argument("--seeds", default="0,1,2", help="training seeds, comma-separated")
    parser.add_argument("--episodes", type=int, default=100, help="greedy test episodes")
    parser.add_argument("--train-episodes", type=int, default=None, help="override the preset's budget")
    parser.add_argument("--max-steps", type=int, default=None, help="override the preset's env-step budget")
    parser.add_argument("--retest-epsilon", type=float, default=None,
                        help="no training: test the runs of --only/--seeds again with this test epsilon")
    parser.add_argument("--retest-mask", action="store_true",
                        help="no training: test the per-unit runs of --only/--seeds again with mask_own_cell=true")
    parser.add_argument("--retest-checkpoint", default="",
                        help="no training: test this checkpoint (latest) of the runs of --only/--seeds too")
    parser.add_argument("--list", action="store_true", help="list the tasks and exit")
    args = parser.parse_args()
    if args.list:
        for task, spec in TASKS.items():
            print(f"{task:42s} {' '.join(spec.command())}\n{'':42s} {spec.note}")
        return
    store = OUT / "rows.json"
    saved = upgrade(json.loads(store.read_text())) if store.exists() else {}
    seeds = [int(s) for s in args.seeds.split(",") if s != ""]
    for task in filter(None, args.only.split(",")):  # --only "" rewrites the tables from the JSON
        if task not in TASKS:
            sys.exit(f"unknown task {task!r}; python benchmarks/minigame_learning.py --list shows them")
        for seed in seeds:
            if args.retest_epsilon is not None or args.retest_mask or args.retest_checkpoint:
                if f"{task}/s{seed}" not in saved:
                    sys.exit(f"--retest: {task} seed {seed} has no row to test again")
                retest(saved[f"{task}/s{seed}"], args.episodes, args.retest_epsilon or 0.0, args.retest_mask,
                       args.retest_checkpoint)
            else:
                saved[f"{task}/s{seed}"] = bench(task, seed, args.episodes, args.train_episodes, args.max_steps)
            OUT.mkdir(parents=True, exist_ok=True)
            store.write_text(json.dumps(saved, indent=1))
    write(saved)


if __name__ == "__main__":
    main()
