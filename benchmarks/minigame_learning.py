"""Train on the embedded minigames with our best settings; 100 greedy test episodes each.

    python benchmarks/minigame_learning.py [--only mtb_grid,mtb_compass] [--seeds 0,1]
                                           [--episodes 100] [--train-episodes N] [--max-steps N]
    python benchmarks/minigame_learning.py --only <task> --seeds 0,1 --retest-epsilon 0.05
    python benchmarks/minigame_learning.py --only <per-unit task> --seeds 0,1 --retest-mask

Each task runs ``train.py experiment=<its file> [its ABLATIONS overrides] seed=<s>`` for every training seed
(``--train-episodes`` / ``--max-steps`` override its budget), then ``evaluate.py checkpoint=best|latest
episodes=100 seed=20000`` (test seeds kept apart from training), and writes mean, std and max
score, training env steps and wall time per seed, and per task the mean over seeds and the worst
seed, to ``benchmarks/results/minigame_learning.md`` beside the report's and the published
numbers (FACTS section 4). ``minigame_learning.png`` draws every run's evaluations during
training (the game's score) against env steps and against wall time, with the published
FullyConv level and our scripted expert as lines. Rows of runs not re-run are kept from their
last run (``minigame_learning.json``), each with the command that made it. ``--retest-epsilon E``
trains nothing: it tests those runs' checkpoints again acting epsilon-greedily (``evaluate.py
epsilon=E``, the DQN Atari protocol's 0.05), beside their greedy score; ``--retest-mask`` tests
per-unit runs greedily with the own cell of the unit in turn masked (``evaluate.py mask_own_cell=true``).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import matplotlib
import numpy as np
from _entry import read_rows, run_entry

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"

# task -> experiment file, target, the report's result, published; ABLATIONS: a task's overrides
TASKS = {
    "mtb_grid": ("best_grid_m2b", ">= 25", "~8 (84x64 grid)", "random 1, human 26, FullyConv 26"),
    "mtb_compass": ("best_compass_m2b", ">= 25", "~21-22 at best", "random 1, human 26, FullyConv 26"),
    "mtb_dqn_fast": ("dqn_fast_m2b", ">= 26", "~8 (84x64 grid)", "random 1, human 26, FullyConv 26"),
    "mtb_ppo": ("ppo_m2b", ">= 26", "~21-22 at best (compass DQN)", "random 1, human 26, FullyConv 26, Reaver 26.3"),
    "cms_grid": ("best_grid_cms", ">= 100", "~8 (20x20 grid)", "random 17, human 133, FullyConv 103"),
    "cms_dqn_fast": ("dqn_fast_cms", ">= 100", "~8 (20x20 grid)", "random 17, human 133, FullyConv 103"),
    "cms_ppo": ("ppo_cms", ">= 100", "~8 (20x20 grid DQN)", "random 17, human 133, FullyConv 103, Reaver 102.8"),
    "dr_grid": ("best_grid_dr", ">= 100", "~30 mean, max 250", "random 1, human 41, FullyConv 100"),
    "dr_dqn_fast": ("dqn_fast_dr", ">= 100", "~30 mean, max 250", "random 1, human 41, FullyConv 100"),
    "dr_ppo": ("ppo_dr", ">= 100", "~30 mean (20x20 grid DQN)", "random 1, human 41, FullyConv 100, Reaver 72.5"),
}
# the DQfD agents' overrides (expert episodes kept in the replay, the large-margin loss), which their variants extend
DQFD_DR = ["reward=combat", "action_space.noop=true", "env.channels=[order]",
           "agent.supervised_episodes=1280", "agent.policy.margin=0.8", "replay.capacity=500000"]
# the same without the no-op and the order channel: the roach skill's (experiment=skill_roaches_dqfd)
DQFD_DR_SKILL = ["reward=combat", "agent.supervised_episodes=1280", "agent.policy.margin=0.8",
                 "replay.capacity=500000"]


# DefeatRoaches kited: DQFD_DR's agent (with the hit points channel) at step_mul 2, with the grid's retreat, the
# weapon-ready channel and KiteExpert's demonstrations; evaluations every 128 episodes (122,880 env steps)
def kite_dr(episodes: int = 192, channels: str = "order,weapon") -> list[str]:
    """DefeatRoaches stutter-stepped at step_mul 2 from ``episodes`` of KiteExpert's episodes (DQfD's margin),
    seeing ``channels`` after the observation."""
    return ["reward=combat", "env.step_mul=2", "action_space.noop=true", f"env.channels=[{channels}]",
            "action_space.retreat=true", "env.use_feature_units=true",
            "env.expert._target_=sc2hrl.agents.minigame_experts.KiteExpert", "+env.observation.hp_levels=4",
            f"agent.supervised_episodes={episodes}", "agent.policy.margin=0.8", "replay.capacity=500000",
            "eval.every_episodes=128", "train.model_save_period=128"]


KITE_DR = kite_dr()
# the same seeing the target channel (the roach the last Attack_screen click landed on)
KITE_TARGET = kite_dr(channels="order,weapon,target")
# the kiting agent's snap and best.pt chosen on 100 evaluation episodes (experiment=dqfd_dr_kite, with KITE_TARGET)
KITE_SNAP_EV100 = ["action_space.snap_to_enemy=true", "eval.episodes=100"]


def dqfd_cms(episodes: int = 640) -> list[str]:
    """CollectMineralShards's DQfD overrides: ``episodes`` expert episodes, the margin, a replay that keeps them."""
    return [f"agent.supervised_episodes={episodes}", "agent.policy.margin=0.8", "replay.capacity=500000"]


DQFD_CMS = dqfd_cms()
DISTANCE = "env.channels=[turn_distance]"


def dqfd_units(*extra: str, episodes: int = 640) -> list[str]:
    """The per-unit DQfD CollectMineralShards task's overrides with ``extra`` (``episodes`` expert episodes):
    one marine commanded per step, read from feature_units, the expert's target the shard nearest to the
    marine in turn that the other is not nearer to; the turn channel marks it (``extra`` may name another)."""
    if not any(e.startswith("env.channels=") for e in extra):
        extra = ("env.channels=[turn]", *extra)
    return [*dqfd_cms(episodes), "action_space.per_unit=true", *extra,
            "env.use_feature_units=true", "env.target=unclaimed_neutral"]


# ablation task -> (the task it varies, its overrides); it takes that task's experiment and levels
ABLATIONS = {"cms_dqn_fast_dueling": ("cms_dqn_fast", ["network.dueling=true"]),
             "mtb_grid_lr": ("mtb_grid", ["optim.lr=2.5e-4", "train.episodes=80"]),  # the beacon skill, 4x lower lr
             "dr_dqn_fast_combat": ("dr_dqn_fast", ["reward=combat"]),
             "dr_dqn_fast_combat_hp": ("dr_dqn_fast", ["reward=combat", "+env.observation.hp_levels=4"]),
             "dr_dqn_fast_combat_noop": ("dr_dqn_fast", ["reward=combat", "action_space.noop=true"]),
             "dr_dqn_fast_combat_order": ("dr_dqn_fast", ["reward=combat", "action_space.noop=true",
                                                          "env.channels=[order]"]),
             # the report's supervised mode: FocusFireExpert plays the first 1280 episodes (20 per world)
             "dr_dqn_fast_combat_expert": ("dr_dqn_fast", ["reward=combat", "agent.supervised_episodes=1280"]),
             "dr_dqn_fast_combat_order_expert": ("dr_dqn_fast", ["reward=combat", "action_space.noop=true",
                                                                 "env.channels=[order]",
                                                                 "agent.supervised_episodes=1280"]),
             # DQfD: the expert's episodes kept for the whole run, imitated through the large-margin loss
             "dr_dqn_fast_combat_order_dqfd": ("dr_dqn_fast", DQFD_DR),
             # the same with the demonstrations kept apart and half of every batch drawn from them: the
             # plain run's evaluations peak at ~200k env steps, when they are half of the replay, and
             # fall as they thin out to a fifth
             "dr_dqn_fast_combat_order_dqfd_half": ("dr_dqn_fast", ["reward=combat", "action_space.noop=true",
                                                                    "env.channels=[order]",
                                                                    "agent.supervised_episodes=1280",
                                                                    "agent.policy.margin=0.8", "replay=uniform",
                                                                    "replay.obs_dtype=uint8", "replay.capacity=500000",
                                                                    "replay.keep_expert=true",
                                                                    "replay.expert_fraction=0.5"]),
             # DQfD's n-step part (it mixes 1- and 10-step TD; here 3-step alone) on the dqfd_dr agent
             "dr_dqn_fast_combat_order_dqfd_n3": ("dr_dqn_fast", [*DQFD_DR, "agent.n_step=3"]),
             # the same with 10-step returns (DQfD's n; the per-unit CMS agent gained 7 points from it)
             "dr_dqn_fast_combat_order_dqfd_n10": ("dr_dqn_fast", [*DQFD_DR, "agent.n_step=10"]),
             # the same with the roaches' hit points in a third channel (ObjectiveChannels' hp_levels): the
             # expert it imitates clicks the weakest roach, which the two 0/1 channels alone do not show
             "dr_dqn_fast_combat_order_dqfd_hp": ("dr_dqn_fast", [*DQFD_DR, "+env.observation.hp_levels=4"]),
             # stutter-step at 4x the action rate (env.step_mul=2): the grid gains a retreat (Move_screen away
             # from the roaches) and the observation the weapons' readiness; KiteExpert (the kite rule of
             # benchmarks/dr_targeting.py; 61.91 through this space, expert_levels.md) plays the first 192 episodes (3 per world:
             # 184,320 env steps, an episode being 960 steps at step_mul 2)
             "dr_dqn_fast_kite_dqfd": ("dr_dqn_fast", KITE_DR),
             # the same with KiteExpert firing at the weakest roach, which the hit points channel shows (the two
             # experts' levels: expert_levels.md): seed 0's greedy policy clicked the expert's cell in only 52% of
             # the states where the expert attacks (dr_targeting.py --runs, dr_policies.md)
             "dr_dqn_fast_kite_dqfd_weakest": ("dr_dqn_fast", [*KITE_DR, "+env.expert.target=weakest"]),
             # the same with the channel of the roach the last click landed on, followed as it walks
             # (env.channels: target): KiteExpert with 4 hit-point levels scores 38.67 breaking ties at
             # random every step and 59.51 breaking them towards the roach it clicked last (dr_memory.md); the
             # kiting policies click the expert's roach in 38-52% of the states where it fires (dr_policies.md)
             "dr_dqn_fast_kite_dqfd_target": ("dr_dqn_fast", [*KITE_TARGET]),
             # the same with action_space.snap_to_enemy (the target channel follows the roach a click lands on):
             # the step_mul-8 roach skill gained 2.3 on the mean of 3 seeds from it (dr_dqn_fast_combat_dqfd_hp16_snap)
             "dr_dqn_fast_kite_dqfd_target_snap": ("dr_dqn_fast", [*KITE_TARGET,
                                                                   "action_space.snap_to_enemy=true"]),
             # the same with best.pt chosen on 100 evaluation episodes (as the roach skill's _ev100): this agent's
             # test scores spread widely (seed 0: 43.20 +- 42.23), a 20-episode mean's error is ~9
             "dr_dqn_fast_kite_dqfd_target_snap_ev100": ("dr_dqn_fast", [*KITE_TARGET, *KITE_SNAP_EV100]),
             # the same from twice the demonstrations (384 episodes, 6 per world): every run's best checkpoint
             # comes right after the 192 expert episodes end, and its evaluations fall 5-10 points after them
             "dr_dqn_fast_kite_dqfd_target_snap_ev100_demo384": ("dr_dqn_fast", [*kite_dr(384, "order,weapon,target"), *KITE_SNAP_EV100]),
             # the same with KiteExpert firing at the weakest roach: with the target channel its choice is what
             # the observation shows (the hit points channel, the mark of its last target; dr_memory.md)
             "dr_dqn_fast_kite_dqfd_target_weakest": ("dr_dqn_fast", [*KITE_TARGET,
                                                                      "+env.expert.target=weakest"]),
             # the same with DQfD's pre-training (agent.pretrain_steps): 20,000 gradient steps on the 192 expert
             # episodes alone when they end, more than the 15,600 of the whole run after them (one per 32 env
             # steps): the kiting policies click the expert's roach in only 46-52% of its attacking states
             "dr_dqn_fast_kite_dqfd_target_pre": ("dr_dqn_fast", [*KITE_TARGET,
                                                                  "agent.pretrain_steps=20000"]),
             "dr_dqn_fast_combat_dqfd": ("dr_dqn_fast", DQFD_DR_SKILL),
             # the same (experiment=skill_roaches_dqfd, the hierarchy's roach skill) with DQfD's pre-training:
             # 20,000 gradient steps of batch 64 on FocusFireExpert's 1280 episodes alone when they end (about
             # 102,000 env steps: the squad is dead in ~80 steps; 12 passes over them), while the run's own
             # 15,600 updates draw 1M samples from a replay they are all to a fifth of; the skill (25.12) stays
             # far under the expert it imitates (37.60)
             "dr_dqn_fast_combat_dqfd_pre": ("dr_dqn_fast", [*DQFD_DR_SKILL, "agent.pretrain_steps=20000"]),
             # the roach skill seeing the roaches' hit points (4 levels in their channel, ObjectiveChannels'
             # hp_levels): FocusFireExpert clicks the weakest roach, which the 0/1 channels do not show; with the
             # order channel and the no-op the same channel gave +2.4 (dr_dqn_fast_combat_order_dqfd_hp)
             "dr_dqn_fast_combat_dqfd_hp": ("dr_dqn_fast", [*DQFD_DR_SKILL, "+env.observation.hp_levels=4"]),
             # the same with action_space.mask_off_objective: the squad's clicks only onto cells that hold a roach
             # (ArmyCellMask, objective mode), in acting and in the TD target's max. FocusFireExpert clicks a roach
             # every step, the greedy skill only in 61% of its clicks (dr_policies.md): a click on empty ground
             # attack-moves, and the marines then spread their fire
             "dr_dqn_fast_combat_dqfd_hp_obj": ("dr_dqn_fast", [*DQFD_DR_SKILL, "+env.observation.hp_levels=4",
                                                                "action_space.mask_off_objective=true"]),
             # the roach skill with 16 hit-point levels instead of 4: FocusFireExpert clicks the roach with the
             # fewest exact hit points, nearest to the army among ties; under focus fire one roach at a time is
             # damaged, and at 4 levels (rint) it shows as full for its first 7 hits (140/145 -> 3.86 -> 4), so
             # the expert's choice is invisible while each fight starts. At 16 one hit shows (15.45 -> 15)
             "dr_dqn_fast_combat_dqfd_hp16": ("dr_dqn_fast", [*DQFD_DR_SKILL, "+env.observation.hp_levels=16"]),
             # the same with action_space.snap_to_enemy: an Attack_screen click lands on the enemy pixel nearest to
             # its cell's centre (within a cell). A roach's pixels fall into one to four cells of the pooled
             # observation and of the grid, whose edges differ, and only the cell holding its centre orders the
             # squad onto it; the others attack-move (the greedy hp16 skill: 72% of its clicks on a roach's cell,
             # dr_policies.md). Its seed-0 best.pt tested with the snap on 100 batched worlds: 38.45 (35.40 without)
             "dr_dqn_fast_combat_dqfd_hp16_snap": ("dr_dqn_fast", [*DQFD_DR_SKILL, "+env.observation.hp_levels=16",
                                                                   "action_space.snap_to_enemy=true"]),
             # the same with best.pt chosen on 100 evaluation episodes instead of 20: the curves of the three
             # seeds above are flat from 50,000 env steps on (35-42 on 20 episodes, a standard error of ~2.1), so
             # the best of 10 evaluations is mostly the luckiest
             "dr_dqn_fast_combat_dqfd_hp16_snap_ev100": ("dr_dqn_fast", [*DQFD_DR_SKILL, "+env.observation.hp_levels=16",
                                                                         "action_space.snap_to_enemy=true",
                                                                         "eval.episodes=100"]),
             # DQfD on CollectMineralShards: NearestShardExpert (80-94 through the grid) plays the first
             # 640 episodes (10 per world, 153,600 env steps), kept in the replay and imitated by the margin
             "cms_dqn_fast_dqfd": ("cms_dqn_fast", DQFD_CMS),
             # the same with the demonstrations never overwritten (replay.keep_expert, which the whole-
             # transition buffer implements): at 1M env steps a FIFO of 500,000 evicts them from step
             # 500,000 on (the plain run's evaluations fall then)
             "cms_dqn_fast_dqfd_keep": ("cms_dqn_fast", ["agent.supervised_episodes=640", "agent.policy.margin=0.8",
                                                         "replay=uniform", "replay.obs_dtype=uint8",
                                                         "replay.capacity=500000", "replay.keep_expert=true"]),
             # the same with 3-step returns (DQfD itself mixes 1- and 10-step TD; here n-step alone)
             "cms_dqn_fast_dqfd_n3": ("cms_dqn_fast", [*DQFD_CMS, "agent.n_step=3"]),
             # the same with 10-step returns, the n that lifted the per-unit agent (cms_dqn_fast_dqfd_units_n10)
             "cms_dqn_fast_dqfd_n10": ("cms_dqn_fast", [*DQFD_CMS, "agent.n_step=10"]),
             # the same (1-step) with a channel of every cell's closeness to the army's centre (ObjectiveChannels'
             # army_reach): NearestShardExpert sends the army to the shard nearest to its centre, which a 7 x 7
             # receptive field cannot find on a 20 x 20 grid; the per-unit agent gained 7 points from the same kind
             # of channel for the marine in turn (cms_dqn_fast_dqfd_units_dist). A skill can use it (the screen alone)
             "cms_dqn_fast_dqfd_army": ("cms_dqn_fast", [*DQFD_CMS, "+env.observation.army_reach=20"]),
             # the same without that channel, with action_space.mask_own_cell: no action onto a cell that holds a
             # marine, in acting and in the TD target's max (sc2hrl/envs/masks.py). 21 of the army run's 100
             # seed-0 test episodes stand still (fault_states' `stuck`): the greedy click on the army's own cell
             "cms_dqn_fast_dqfd_mask": ("cms_dqn_fast", [*DQFD_CMS, "action_space.mask_own_cell=true"]),
             # both: the army run's seed-0 best.pt tested with the mask scores 82.28 (73.52 without), the run
             # trained with the mask alone 73.94
             "cms_dqn_fast_dqfd_army_mask": ("cms_dqn_fast", [*DQFD_CMS, "+env.observation.army_reach=20",
                                                              "action_space.mask_own_cell=true"]),
             # the same without either, with action_space.mask_off_objective: only clicks onto a cell that holds a
             # shard (NearestShardExpert's every click), so neither standing still nor a walk to empty ground
             "cms_dqn_fast_dqfd_obj": ("cms_dqn_fast", [*DQFD_CMS, "action_space.mask_off_objective=true"]),
             # the plain dqfd_cms skill with best.pt chosen on 100 evaluation episodes instead of 20 (as the
             # roach skill's _ev100 task): its 20-episode evaluations swing by 5-25 between neighbours
             "cms_dqn_fast_dqfd_ev100": ("cms_dqn_fast", [*DQFD_CMS, "eval.episodes=100"]),
             # per-unit control (action_space.per_unit): each step commands one marine, the two in turn,
             # marked in one more channel; the expert sends the marine in turn to the nearest shard the
             # other marine is not nearer to (env.target=unclaimed_neutral: 122-129 through this grid,
             # against NearestShardExpert's 80-94 moving both marines as one)
             "cms_dqn_fast_dqfd_units": ("cms_dqn_fast", dqfd_units()),
             # the same with env.channels=[turn_distance]: every cell's closeness to the marine in turn and
             # to the other one, so that a 7 x 7 receptive field can tell the expert's shard anywhere on the grid
             "cms_dqn_fast_dqfd_units_dist": ("cms_dqn_fast", dqfd_units(DISTANCE)),
             # the same with the closeness reaching over the whole grid (turn_reach 29 > its diagonal of 26.9 cells):
             # with the default reach of 20, a marine in a corner sees the last shard in the far corner at 0,
             # as every cell there, and the seed-0 test's stuck episodes stand in a corner with it there
             "cms_dqn_fast_dqfd_units_reach29": ("cms_dqn_fast", dqfd_units("env.channels=[{name:turn_distance,reach:29}]")),
             # the same with action_space.mask_own_cell: the actions that send the marine in turn to its own cell
             # are not allowed, in acting and in the TD target's max (the fault state: the greedy argmax there)
             "cms_dqn_fast_dqfd_units_mask": ("cms_dqn_fast", dqfd_units(DISTANCE, "action_space.mask_own_cell=true")),
             # the same (no mask) with 10-step returns, DQfD's n: the stuck states are far from every shard, where
             # a one-step target has the next shard's reward many discounted bootstraps away
             "cms_dqn_fast_dqfd_units_n10": ("cms_dqn_fast", dqfd_units(DISTANCE, "agent.n_step=10")),
             # the same with best.pt chosen on 100 evaluation episodes (as the roach skill's _ev100): seed 0's
             # 20-episode evaluations reached 102.7 and its best.pt tested 94.55 (a 20-episode mean's error is ~5)
             "cms_dqn_fast_dqfd_units_n10_ev100": ("cms_dqn_fast", dqfd_units(DISTANCE, "agent.n_step=10",
                                                                             "eval.episodes=100")),
             # the same with twice the demonstrations (1280 episodes, 273,920 env steps): the stuck test episodes
             # stand with the last shard of a set far away, a state each demonstration episode shows a few times
             "cms_dqn_fast_dqfd_units_dist_demo1280": ("cms_dqn_fast", dqfd_units(DISTANCE, episodes=1280)),
             # DQfD on MoveToBeacon: MoveToBeaconExpert (25-28 through the grid) plays 320 episodes (5 per
             # world, 76,800 env steps), against the oscillating greedy policies of mtb_dqn_fast
             "mtb_dqn_fast_dqfd": ("mtb_dqn_fast", ["agent.supervised_episodes=320", "agent.policy.margin=0.8",
                                                    "replay.capacity=300000"])}
# the 10-step per-unit agent, trained twice as long (run with --max-steps 1000000): at 500k its seed 0 is the
# one test under 100 (94.55)
ABLATIONS["cms_dqn_fast_dqfd_units_n10_long"] = ABLATIONS["cms_dqn_fast_dqfd_units_n10"]
# the same with 20-step returns: the stuck states that 10 steps left are the ones farthest from any shard
ABLATIONS["cms_dqn_fast_dqfd_units_n20"] = ("cms_dqn_fast", dqfd_units(DISTANCE, "agent.n_step=20"))
TASKS.update({task: TASKS[base] for task, (base, _) in ABLATIONS.items()})
# map -> (published FullyConv level: FACTS section 4; our scripted expert's level through the 20 x 20 grid, army as
# one, 100 façade test episodes: benchmarks/expert_levels.py, expert_levels.md)
LEVELS = {"mtb": ("MoveToBeacon", 26, 26.26), "cms": ("CollectMineralShards", 103, 87.52),
          "dr": ("DefeatRoaches", 100, 37.60)}


def curve(run_dir: Path) -> list[list[float]]:
    """(env step, wall s, mean score) of every evaluation during training."""
    path = run_dir / "results" / "train_evaluations.csv"
    if not path.exists():
        return []
    wall = {int(r["episode"]): float(r["wall_time"]) for r in read_rows(run_dir / "results" / "episodes.csv")}
    return [[int(r["step"]), round(wall.get(int(r["episode"]), float("nan")), 1), float(r["mean_score"])]
            for r in read_rows(path)]


def bench(task: str, seed: int, episodes: int, train_episodes: int | None, max_steps: int | None = None) -> dict:
    experiment, target, report, published = TASKS[task]
    ablation = ABLATIONS[task][1] if task in ABLATIONS else []
    run_dir = OUT / "runs" / f"{task}_s{seed}"
    shutil.rmtree(run_dir, ignore_errors=True)
    budget = [f"train.episodes={train_episodes}"] if train_episodes else []
    budget += [f"train.max_steps={max_steps}"] if max_steps else []
    train_s = run_entry("train.py", f"experiment={experiment}", f"seed={seed}", *ablation, *budget, "train.progress=false",
                        f"hydra.run.dir={run_dir}")
    last = read_rows(run_dir / "results" / "episodes.csv")[-1]
    which = "best" if (run_dir / "checkpoints" / "best.pt").exists() else "latest"
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={which}", f"episodes={episodes}", "seed=20000",
        "progress=false", f"hydra.run.dir={run_dir}/eval")
    scores = np.array([float(r["score"]) for r in read_rows(run_dir / "results" / "evaluations.csv")])
    return {"task": task, "seed": seed, "experiment": " ".join([experiment, *ablation]), "checkpoint": which, "mean": float(scores.mean()),
            "std": float(scores.std()), "max": float(scores.max()), "episodes": len(scores),
            "train_steps": int(last["step"]), "train_episodes": int(last["episode"]), "train_s": round(train_s),
            "curve": curve(run_dir),
            "command": f"python benchmarks/minigame_learning.py --only {task} --seeds {seed} --episodes {episodes}"
                       + (f" --train-episodes {train_episodes}" if train_episodes else "")
                       + (f" --max-steps {max_steps}" if max_steps else "")}


def retest(row: dict, episodes: int, epsilon: float = 0.0, mask_own_cell: bool = False) -> None:
    """Test a benchmarked run's checkpoint again, acting epsilon-greedily (``evaluate.py epsilon=``) or
    with the own-cell mask (``evaluate.py mask_own_cell=true``): how much of the greedy score the
    endless loops of a deterministic policy cost. Kept in the row."""
    flag = "--retest-mask" if mask_own_cell else "--retest-epsilon"
    run_dir = OUT / "runs" / f"{row['task']}_s{row['seed']}"
    if not (run_dir / "checkpoints").exists():
        sys.exit(f"{flag}: no run directory {run_dir} (this checkout has not trained it)")
    label = "mask_own_cell=true" if mask_own_cell else f"epsilon={epsilon:g}"
    out = run_dir / ("eval_mask_own_cell" if mask_own_cell else f"eval_epsilon_{epsilon:g}")
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={row['checkpoint']}", f"episodes={episodes}", "seed=20000",
              f"epsilon={epsilon}", *(["mask_own_cell=true"] if mask_own_cell else []), "progress=false",
              f"hydra.run.dir={out}")
    scores = np.array([float(r["score"]) for r in read_rows(out / "evaluations.csv")])
    greedy = np.array([float(r["score"]) for r in read_rows(run_dir / "eval" / "evaluations.csv")])
    row.setdefault("retests", {})[label] = {
        "mean": float(scores.mean()), "std": float(scores.std()), "median": float(np.median(scores)),
        "episodes": len(scores), "greedy_median": float(np.median(greedy)), "stuck": int((scores < 50).sum()),
        "greedy_stuck": int((greedy < 50).sum()),
        "command": f"python benchmarks/minigame_learning.py --only {row['task']} --seeds {row['seed']} "
                   f"--episodes {episodes} " + ("--retest-mask" if mask_own_cell else f"--retest-epsilon {epsilon:g}")}


def retest_table(saved: dict) -> str:
    """Greedy tests beside the retests of the same checkpoints (epsilon-greedy, own-cell mask)."""
    lines = ["| task | seed | greedy: mean (median) | tested with | mean +- std (median) | episodes | command |",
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
            "mask_own_cell=true`); test seeds 20000+:\n\n" + "\n".join(lines))


def plot(saved: dict, path: Path) -> None:
    """Score during training against env steps (left) and wall time (right), one row per map."""
    fig, axes = plt.subplots(len(LEVELS), 2, figsize=(11, 3.2 * len(LEVELS)), squeeze=False)
    colours = {}
    for row, (prefix, (name, fullyconv, expert)) in zip(axes, LEVELS.items()):
        for _, r in sorted(saved.items()):
            if not r["task"].startswith(prefix) or not r.get("curve"):
                continue
            colour = colours.setdefault(r["task"], f"C{len(colours)}")
            pts = np.array(r["curve"], float)
            label = f"{r['task']} seed {r['seed']}"
            style = "-" if r["seed"] == 0 else "--"
            row[0].plot(pts[:, 0], pts[:, 2], style, color=colour, label=label, marker=".")
            row[1].plot(pts[:, 1], pts[:, 2], style, color=colour, label=label, marker=".")
        for ax, xlabel in zip(row, ("env steps", "training wall time (s)")):
            ax.axhline(fullyconv, color="k", lw=1, label=f"SC2LE FullyConv {fullyconv}")
            ax.axhline(expert, color="grey", lw=1, ls=":", label=f"our scripted expert {expert}")
            ax.set_xlabel(xlabel)
            ax.set_ylabel("game score (greedy)")
            ax.set_title(name)
        row[1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def upgrade(saved: dict) -> dict:
    """Rows of the single-seed benchmark (keyed by task, trained with the default seed 0)."""
    return {(k if "/" in k else f"{k}/s0"): ({**r, "seed": r.get("seed", 0)}) for k, r in saved.items()
            if r.get("task", k.split("/")[0]) in TASKS}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=",".join(TASKS))
    parser.add_argument("--seeds", default="0,1", help="training seeds, comma-separated")
    parser.add_argument("--episodes", type=int, default=100, help="greedy test episodes")
    parser.add_argument("--train-episodes", type=int, default=None, help="override the experiment's budget")
    parser.add_argument("--max-steps", type=int, default=None, help="override the experiment's env-step budget")
    parser.add_argument("--retest-epsilon", type=float, default=None,
                        help="no training: test the runs of --only/--seeds again with this test epsilon")
    parser.add_argument("--retest-mask", action="store_true",
                        help="no training: test the per-unit runs of --only/--seeds again with mask_own_cell=true")
    args = parser.parse_args()
    store = OUT / "minigame_learning.json"
    saved = upgrade(json.loads(store.read_text())) if store.exists() else {}
    seeds = [int(s) for s in args.seeds.split(",") if s != ""]
    for task in filter(None, args.only.split(",")):  # --only "" rewrites the tables from the JSON
        if task not in TASKS:
            sys.exit(f"unknown task {task!r}; choose from {', '.join(TASKS)}")
        for seed in seeds:
            if args.retest_epsilon is not None or args.retest_mask:
                if f"{task}/s{seed}" not in saved:
                    sys.exit(f"--retest: {task} seed {seed} has no row to test again")
                retest(saved[f"{task}/s{seed}"], args.episodes, args.retest_epsilon or 0.0, args.retest_mask)
            else:
                saved[f"{task}/s{seed}"] = bench(task, seed, args.episodes, args.train_episodes, args.max_steps)
            OUT.mkdir(parents=True, exist_ok=True)
            store.write_text(json.dumps(saved, indent=1))
    lines = ["| task | seed | experiment | test score (mean +- std) | max | test episodes | train env steps "
             "| train episodes | train wall s | env steps/s |", "|" + "---|" * 10]
    summary = ["| task | seeds | mean over seeds | worst seed | target | report | published |", "|" + "---|" * 7]
    for task, (experiment, target, report, published) in TASKS.items():
        runs = [r for k, r in sorted(saved.items()) if r["task"] == task]
        if not runs:
            lines.append(f"| {task} | | {experiment} | not run | | | | | | |")
        for r in runs:
            rate = r["train_steps"] / max(r["train_s"], 1)
            lines.append(f"| {task} | {r['seed']} | {r['experiment']} ({r['checkpoint']}.pt) | {r['mean']:.2f} +- "
                         f"{r['std']:.2f} | {r['max']:.0f} | {r['episodes']} | {r['train_steps']} | "
                         f"{r['train_episodes']} | {r['train_s']} | {rate:.0f} |")
        means = [r["mean"] for r in runs]
        if means:
            summary.append(f"| {task} | {len(means)} | {np.mean(means):.2f} | {min(means):.2f} | {target} | {report} "
                           f"| {published} |")
    table = "\n".join(summary) + "\n\nPer seed (train wall s includes start-up and evaluations during training):\n\n" \
        + "\n".join(lines) + retest_table(saved)
    print(table)
    plot(saved, OUT / "minigame_learning.png")
    commands = "\n".join(f"- {k}: `{r['command']}`" for k, r in sorted(saved.items()))
    (OUT / "minigame_learning.md").write_text(
        "# Minigames on the embedded engine: best settings, greedy test episodes\n\n"
        f"Rows came from:\n{commands}\n\nScores are the game's own score (not the shaped reward); "
        "2-core CPU machine, test seeds 20000+. Rows with seed 0 from before `--seeds` existed were trained "
        "with the default seed 0. Learning curves: `minigame_learning.png`.\n\n" + table + "\n")


if __name__ == "__main__":
    main()
