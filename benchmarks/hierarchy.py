"""Does hierarchy pay on the complex domain? Flat arms vs HDRLN (DSN array, distilled network), per seed.

    python benchmarks/hierarchy.py [--seeds 0,1,2] [--max-steps 200000] [--episodes 50]
                                   [--skill-episodes 100] [--only flat,flat_grid,flat_ppo,flat_sc2le,array,distilled,distilled_primitive,scripted]
                                   [--skills skill_beacon,skill_shards,skill_roaches]
                                   [--retrain-skills] [--test-epsilon 0.05]
                                   [--train-extra "..."] [--skill-extra "..."] [--distill-extra "..."]
    python benchmarks/hierarchy.py --ablation objective_map --seeds 0 [--only flat,array]

For every seed ``s`` (each seed's own skills and student, so the hierarchy's gain is measured
against skills as good as that seed makes them):

1. Skills: ``train.py experiment=<skill> seed=s`` for the beacon, shards and roach skills of
   ``--skills`` (default ``skill_beacon,skill_shards,skill_roaches``; ``skill_shards_fast`` trains
   the shards skill on 64 batched worlds) on the minigames (kept in ``benchmarks/results/runs/hierarchy/s<s>/`` and reused unless
   ``--retrain-skills``), each tested for ``--skill-episodes`` greedy episodes on its own
   minigame (the protocol of ``minigame_learning.py``: best checkpoint, test seeds 20000+).
2. ``distill.py seed=s`` distils that seed's three skills into one student, each head tested for
   ``--skill-episodes`` episodes beside its teacher (its table: ``results/distill.md``).
3. ``train.py experiment=<PRESETS[kind]> seed=s`` for each kind with that seed's skills and student,
   all with the same env-step budget (``train.max_steps``): the flat arms ``flat`` (4 compass
   attack-moves), ``flat_grid`` and ``flat_ppo`` (DQN and PPO on the skills' 20 x 20 grid) and
   ``flat_sc2le`` (the generic agent, ``experiment=sc2le env=complex_domain``), HDRLN's ``array``
   and ``distilled``, ``distilled_primitive`` (a student distilled with ``distill.primitive_head=true``,
   its primitive-action head a fourth option: ``agent.skills.primitive_head=true``), the ``scripted`` reference; the last checkpoint plays
   ``--episodes`` greedy test episodes on the complex domain (``evaluate.py``); with
   ``--test-epsilon E`` as many again with ``evaluate.py epsilon=E`` (an HDRLN controller draws a
   uniform option per decision with probability E, the DQN Atari protocol at its own decisions).
   ``--only flat,scripted`` trains no skill (a seed's saved skills and student rows stay).

Writes ``benchmarks/results/hierarchy/hierarchy.md`` (per-seed tables: skills, distillation, flat vs HDRLN
with each seed's ratio, the mean and the worst seed), ``hierarchy.png`` (learning curves: game
score per training episode against env steps, mean over seeds) and ``hierarchy.json``. Seeds not
re-run are kept from their last run (the JSON), so seeds can run in separate commands.
``--train-extra`` / ``--distill-extra`` add overrides to every ``train.py`` / ``distill.py`` call
(a smoke run: ``"train.episodes=2"``, ``"distill.steps=20 distill.states_per_teacher=100"``);
``--skill-extra`` adds overrides to the three skills' ``train.py`` calls alone (the skills seeing
the hit points: ``"env.observation.hp_levels=4"``; the complex-domain runs take theirs from the
skills' saved configs).

A skill trained with ``action_space.per_unit=true`` (``dqfd_cms_units``: one marine commanded per step)
commands the unit in turn alone: the array and distilled runs then take ``action_space.unit_commands=true
env.use_feature_units=true`` (``experiment=ablations/hdrln_array_units``; docs/agents.md, "Skills that
command one unit at a time").

``--ablation NAME`` (one of ``ABLATIONS``) reruns only the complex-domain runs of ``--only`` with
that ablation's overrides, on each seed's existing skills and student, into
``runs/hierarchy/s<s>/hdrln_<kind>_<NAME>``; it writes ``hierarchy_ablations.md`` (each run beside
the same seed's and kind's run of ``hierarchy.md``, with its option statistics) and
``hierarchy_ablations.json``.

``--growth`` (on each seed of ``--seeds``, with that seed's skills, trained first where missing:
give the series' ``--skill-extra``) distils the beacon and shards skills,
then grows the student by the roach skill three ways (frozen trunk, free trunk, free trunk with
rehearsal) and writes ``distill_growth[_<tag>].md``: each head's student / teacher ratio per variant and
seed, the mean and the worst seed; a variant already run is kept, so a run cut off resumes.

``--zoo`` gives every seed the shipped skills and student of ``zoo/`` (``benchmarks/zoo.py`` trained
them once, on seed 0) instead of its own: nothing but the complex-domain runs trains, the user's
setting of ``experiment=hdrln_array``, where the skills were paid for before the task (their rows are
zoo/'s). With a small ``--max-steps`` it asks what the skills buy a controller with little budget of its own.

``--equal-total`` trains each flat arm of ``--only`` for the hierarchy's total env steps on the seed
(its skills' training counted); ``--equal-wall`` then tests each such run's last periodic checkpoint
written within the wall time the seed's skills and array controller took, which compares only where
the two trained side by side (the same load on the machine), as the table says.

``--tag NAME`` keeps a second series apart (other skills, say): its runs go under
``runs/hierarchy_<NAME>/`` and its files are ``hierarchy_<NAME>.md/.png/.json`` (and
``hierarchy_<NAME>_ablations.*``); the untagged series is left as it is.
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
import warnings
from pathlib import Path

import _stats
import numpy as np
from _entry import read_rows, run_entry

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "hierarchy"
RUNS = OUT.parent / "runs" / "hierarchy"  # runs/hierarchy_<tag> with --tag
ZOO = ROOT / "zoo"  # the shipped skills and student (benchmarks/zoo.py), every seed's with --zoo
USE_ZOO = False  # --zoo: skill_dir and student_dir are the zoo's
STEM = "hierarchy"  # the results files' stem: hierarchy_<tag> with --tag
DEFAULT_SKILLS = ("skill_beacon", "skill_shards", "skill_roaches")  # the final skills' presets
PRESETS = {"flat": "hdrln_flat", "flat_grid": "hdrln_flat_grid", "flat_ppo": "hdrln_flat_ppo",
           "flat_sc2le": "sc2le env=complex_domain", "array": "hdrln_array", "distilled": "hdrln_distilled",
           "distilled_primitive": "hdrln_distilled",
           "scripted": "ablations/hdrln_scripted"}  # each kind's complex-domain preset (and overrides)
KINDS = {"flat": "flat DQN (4 compass attack-moves)",
         "flat_grid": "flat DQN (attack-move to any cell of the skills' 20 x 20 grid)",
         "flat_ppo": "flat PPO (attack-move to any cell of the skills' 20 x 20 grid)",
         "flat_sc2le": "the generic agent (SC2LE's FullyConv over pysc2's full action space, PPO; tests sample)",
         "array": "HDRLN, DSN array (moves + 3 trained skills)",
         "distilled": "HDRLN, distilled network (moves + 3 heads)",
         "distilled_primitive": "HDRLN, distilled network with its primitive-action head (moves + 3 heads + that head)",
         "scripted": "HDRLN, scripted skills (reference)"}
# The controller the ablations vary: as the series ran before experiment=ablations/hdrln_array|distilled took
# initiation sets and a deliberation cost of 0.3 as defaults (from deliberation_sets_0.3 below), so
# every ablation keeps measuring what it measured; each run's overrides are these, then its own.
ABLATION_BASE = ["agent.initiation_sets=false", "agent.deliberation_cost=0"]
ABLATIONS = {  # name -> (what changes, the train.py overrides)
    "initiation_sets": ("a skill may start only where its objective is on screen; the target's max runs over "
                        "the options that may start in s'", ["agent.initiation_sets=true"]),
    "objective_map": ("the controller sees the own units and each objective in its own channel (ObjectiveMap: "
                      "beacon, shards, enemies, HP) instead of UnitChannels' player_relative one-hot, where the beacon "
                      "and the shards are both 'neutral'",
                      ["env.observation._target_=sc2hrl.envs.objectives.ObjectiveMap"]),
    "objective_map_sets": ("both of the above",
                           ["env.observation._target_=sc2hrl.envs.objectives.ObjectiveMap", "agent.initiation_sets=true"]),
    "explore_initiation": ("the controller's random choices only are drawn among the options that may start (a skill "
                           "where its objective is on screen); greedy choices and targets stay free",
                           ["agent.explore_initiation=true"]),
    "clip_rewards": ("each env reward enters the controller's return clipped to [-1, 1], so a roach's +10 counts as "
                     "a beacon's +1 (the test score stays the game's)", ["agent.clip_rewards=true"]),
    "deliberation_cost": ("each decision costs 0.1 in the controller's option return (Harb et al. 2018): a skill that "
                          "runs k steps pays it once, k primitive moves k times (the test score stays the game's)",
                          ["agent.deliberation_cost=0.1"]),
    "deliberation_sets": ("deliberation_cost and initiation_sets together",
                          ["agent.deliberation_cost=0.1", "agent.initiation_sets=true"]),
    "deliberation_sets_0.3": ("deliberation_sets with a cost of 0.3 per decision",
                              ["agent.deliberation_cost=0.3", "agent.initiation_sets=true"]),
}
def series(tag: str) -> str:
    """The results stem of a series: ``hierarchy``, or ``hierarchy_<tag>`` for ``--tag`` (letters,
    digits and _; its runs are ``runs/<stem>/``)."""
    if tag and not tag.replace("_", "").isalnum():
        raise ValueError(f"--tag takes letters, digits and _, got {tag!r}")
    return f"hierarchy_{tag}" if tag else "hierarchy"


WINDOW = 50  # episodes per point of the learning curves (32 worlds finish ~1,000-1,500 episodes per run)


def test_score(run_dir: Path, episodes: int, checkpoint: str = "latest", epsilon: float = 0.0) -> tuple[float, float]:
    """Mean and std of the game score of greedy test episodes (seeds 20000+); with ``epsilon`` the
    DQN Atari protocol's test epsilon (``evaluate.py epsilon=``: an HDRLN run draws a uniform option
    per decision with that probability, a flat one a uniform action per step)."""
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={checkpoint}", f"episodes={episodes}", "seed=20000",
              "progress=false", "num_envs=8", f"epsilon={epsilon}",
              f"hydra.run.dir={run_dir}/eval" + (f"_eps{epsilon:g}" if epsilon else ""))
    scores = np.array([float(r["score"]) for r in read_rows(run_dir / "results" / "evaluations.csv")])
    return float(scores.mean()), float(scores.std())


def skill_dir(seed: int, name: str) -> Path:
    """The run directory of seed ``seed``'s skill ``name`` (with ``--zoo`` the shipped one)."""
    return ZOO / name if USE_ZOO else RUNS / f"s{seed}" / name


def student_dir(seed: int) -> Path:
    """The run directory of seed ``seed``'s distilled student (with ``--zoo`` the shipped one)."""
    return ZOO / "student" if USE_ZOO else RUNS / f"s{seed}" / "student"


def primitive_student_dir(seed: int) -> Path:
    """The run directory of the student distilled with ``distill.primitive_head=true`` from seed
    ``seed``'s skills (with ``--zoo`` one from zoo/'s skills, shared by every seed)."""
    return RUNS / "zoo_student_primitive" if USE_ZOO else RUNS / f"s{seed}" / "student_primitive"


def zoo_skills(names: tuple) -> dict:
    """The rows of ``skills`` for the shipped skills, from ``zoo/entries.json`` (100 greedy episodes of
    best.pt on seeds 20000+, the protocol of ``skills``): nothing is trained or tested again."""
    entries = json.loads((ZOO / "entries.json").read_text())
    missing = [n for n in names if n not in entries or not (ZOO / n / "checkpoints").exists()]
    if missing:
        raise SystemExit(f"--zoo: zoo/ has no {', '.join(missing)}: build it with python benchmarks/zoo.py")
    return {n: {"mean": entries[n]["mean"], "std": entries[n]["std"], "steps": int(entries[n]["env_steps"]),
                "episodes": int(read_rows(ZOO / n / "results" / "episodes.csv")[-1]["episode"]),
                "wall_s": entries[n]["wall_s"], "checkpoint": entries[n]["checkpoint"]} for n in names}


def skills(names: tuple, seed: int, episodes: int, retrain: bool, extra: list[str]) -> dict:
    """Seed ``seed``'s three skills, trained (or reused) and tested on their own minigames (with
    ``--zoo`` the shipped ones, as ``zoo/`` reports them)."""
    if USE_ZOO:
        return zoo_skills(names)
    out = {}
    for name in names:  # each name is its run directory's and its experiment's
        run_dir = skill_dir(seed, name)
        wall = None
        if retrain or not (run_dir / "checkpoints" / "latest.pt").exists():
            shutil.rmtree(run_dir, ignore_errors=True)
            wall = run_entry("train.py", f"experiment={name}", f"seed={seed}", "train.progress=false", *extra,
                             f"hydra.run.dir={run_dir}")
        which = "best" if (run_dir / "checkpoints" / "best.pt").exists() else "latest"
        mean, std = test_score(run_dir, episodes, which)
        last = read_rows(run_dir / "results" / "episodes.csv")[-1]
        out[name] = {"mean": mean, "std": std, "steps": int(last["step"]), "episodes": int(last["episode"]),
                     "wall_s": None if wall is None else round(wall), "checkpoint": which}
    return out


def distill(names: tuple, seed: int, retrain: bool, test_episodes: int, extra: list[str],
            primitive: bool = False) -> list[dict]:
    """Seed ``seed``'s student of its three skills: the rows of its ``distill.csv`` (with ``--zoo`` the
    shipped student's, not distilled again). ``primitive``: the student with the primitive-action head
    (``distill.primitive_head=true``; with ``--zoo`` distilled once from zoo/'s skills, on seed 0 as
    zoo/student was); its rows then include the head's (``head`` "primitive", one per teacher's map)."""
    student = primitive_student_dir(seed) if primitive else student_dir(seed)
    fresh = retrain and not USE_ZOO
    if (primitive or not USE_ZOO) and (fresh or not (student / "checkpoints" / "student.pt").exists()):
        shutil.rmtree(student, ignore_errors=True)
        runs = ",".join(str(skill_dir(seed, s)) for s in names)
        run_entry("distill.py", f"skills=[{runs}]", f"seed={0 if USE_ZOO else seed}",
                  f"distill.test_episodes={test_episodes}", "progress=false",
                  *(["distill.primitive_head=true"] if primitive else []), *extra, f"hydra.run.dir={student}")
    return [{"map": r["map"], "teacher": float(r["teacher_score"]), "student": float(r["student_score"]),
             "ratio": float(r["score_ratio"]), "agreement": float(r["agreement"]),
             **({"head": r["head"]} if primitive else {})}
            for r in read_rows(student / "results" / "distill.csv")]


GROWTH_VARIANTS = (("freeze_trunk=true", ["distill.freeze_trunk=true"]),
                   ("freeze_trunk=false", ["distill.freeze_trunk=false"]),
                   ("freeze_trunk=false rehearse=true", ["distill.freeze_trunk=false", "distill.rehearse=true"]))


def grown_dir(seed: int, label: str) -> Path:
    """The run directory of seed ``seed``'s student grown with variant ``label``."""
    return RUNS / f"s{seed}" / ("student_grown_" + label.replace("=", "_").replace(" ", "_"))


def growth(names: tuple, seeds: list[int], retrain: bool, episodes: int, tag: str = "",
           skill_extra: list[str] = (), distill_extra: list[str] = ()) -> str:
    """For each seed: distil its beacon + shards skills (``student_2``), then add its roach skill
    with a frozen trunk, a free trunk, and a free trunk that keeps distilling the old teachers
    (``distill.rehearse``). A seed without its skills trains them first (``skills``, with
    ``skill_extra``: the series' ``--skill-extra``); ``distill_extra`` goes to every ``distill.py``
    call. A variant whose run directory holds its results is kept (a run cut off resumes there)
    unless ``retrain``. After each variant
    ``distill_growth[_<tag>].md`` is rewritten from every seed's run directories; returns its Markdown."""
    out = OUT / (f"distill_growth_{tag}.md" if tag else "distill_growth.md")
    command = ("python benchmarks/hierarchy.py --growth" + (f" --tag {tag}" if tag else "")
               + (f" --skills {','.join(names)}" if names != DEFAULT_SKILLS else "") + f" --skill-episodes {episodes}"
               + (f' --skill-extra "{" ".join(skill_extra)}"' if skill_extra else "")
               + (f' --distill-extra "{" ".join(distill_extra)}"' if distill_extra else ""))
    tests = f"distill.test_episodes={episodes}"
    for seed in seeds:  # a seed's missing skills are trained (and tested) as the series does (pass its --skill-extra)
        missing = tuple(name for name in names if not (RUNS / f"s{seed}" / name / "checkpoints" / "latest.pt").exists())
        if missing:
            skills(missing, seed, episodes, False, skill_extra)
    text = ""
    for seed in seeds:
        skill = [RUNS / f"s{seed}" / name for name in names]
        base = RUNS / f"s{seed}" / "student_2"
        if retrain or not (base / "checkpoints" / "student.pt").exists():
            shutil.rmtree(base, ignore_errors=True)
            run_entry("distill.py", f"skills=[{skill[0]},{skill[1]}]", f"seed={seed}", tests, "progress=false",
                      *distill_extra, f"hydra.run.dir={base}")
        for label, overrides in GROWTH_VARIANTS:
            grown = grown_dir(seed, label)
            if retrain or not (grown / "results" / "distill.csv").exists():
                shutil.rmtree(grown, ignore_errors=True)
                run_entry("distill.py", f"student={base}", f"skills=[{skill[2]}]", *overrides, f"seed={seed}", tests,
                          "progress=false", *distill_extra, f"hydra.run.dir={grown}")
            text = growth_report(names, command)
            out.write_text(text)
    return text


def growth_report(names: tuple, command: str) -> str:
    """``distill_growth*.md`` from every seed's grown students found under this series' runs: a
    table of each head's student / teacher score per variant and seed (with the mean and the worst
    seed), then each run's own ``results/distill.md``."""
    rows: dict[int, dict[str, list[dict]]] = {}  # seed -> variant -> its distill.csv rows
    for seed in (int(p.name[1:]) for p in RUNS.glob("s*") if p.name[1:].isdigit()):
        found = {label: read_rows(csv) for label, _ in GROWTH_VARIANTS
                 if (csv := grown_dir(seed, label) / "results" / "distill.csv").exists()}
        if found:
            rows[seed] = found
    seeds = sorted(rows)
    parts = ["# Growing a distilled student by one skill\n",
             f"`{command}`, per seed `s`: `distill.py skills=[{names[0]},{names[1]}] seed=s` (seed s's skills), "
             f"then `distill.py student=<it> skills=[{names[2]}] seed=s` with `distill.freeze_trunk=true`, with `false`, "
             "and with `false` plus `distill.rehearse=true` (the old teachers distilled beside the new one). "
             "Each cell: the head's student / teacher score (greedy test episodes); 'before growing': the old "
             "heads measured in the same run before the new training, on the same held-out states and test seeds.\n",
             "| variant | head | " + " | ".join(f"seed {s}" for s in seeds) + " | mean | worst seed |",
             "|---|---|" + "---|" * (len(seeds) + 2)]

    def line(what: str, cells: list) -> str:
        got = [c for c in cells if c is not None]
        return (f"| {what} | " + " | ".join("" if c is None else f"{c:.2f}" for c in cells)
                + (f" | {np.mean(got):.2f} | {min(got):.2f} |" if got else " | | |"))

    def first(s: int) -> list[dict] | None:  # any variant's rows (they share the student before growing)
        return next(iter(rows[s].values()), None)

    for head, name in enumerate(("beacon", "shards")):  # the same student_2 in every variant
        parts.append(line(f"before growing | {name}", [
            float(r[head]["student_score_before"]) / float(r[head]["teacher_score"]) if (r := first(s)) else None
            for s in seeds]))
    for label, _ in GROWTH_VARIANTS:
        for head, name in enumerate(("beacon (old head)", "shards (old head)", "roaches (new head)")):
            parts.append(line(f"{label} | {name}", [float(rows[s][label][head]["score_ratio"])
                                                    if label in rows[s] else None for s in seeds]))
    for s in seeds:
        for label, _ in GROWTH_VARIANTS:
            md = grown_dir(s, label) / "results" / "distill.md"
            if md.exists():
                parts.append(f"\n## seed {s}, {label}\n{md.read_text().lstrip('# ')}")
    return "\n".join(parts) + "\n"


def unit_overrides(skill_dirs) -> list[str]:
    """The complex-domain overrides of a DSN array with a skill trained with ``action_space.per_unit=true``
    (it commands the unit in turn alone: ``action_space.unit_commands``, the façade's feature_units)."""
    from omegaconf import OmegaConf

    from sc2hrl.config.run_config import load_run_config

    per_unit = any(OmegaConf.select(load_run_config(d)[1], "action_space.per_unit", default=False) for d in skill_dirs)
    # the presets command units (their shards skill does); skills that never do leave the space as it was
    return ["action_space.unit_commands=true", "env.use_feature_units=true"] if per_unit else \
        ["action_space.unit_commands=false"]


def hierarchy(names: tuple, kinds: list[str], seed: int, max_steps: int, episodes: int, extra: list[str],
              suffix: str = "", test_epsilon: float = 0.0) -> dict:
    """Each kind's complex-domain run of seed ``seed``, with that seed's skills and student (run
    directories ``hdrln_<kind><suffix>``); with ``test_epsilon`` each is tested that way too."""
    out: dict[str, dict] = {}
    skill_runs = ",".join(str(skill_dir(seed, s)) for s in names)
    units = unit_overrides(skill_dir(seed, s) for s in names) if set(SKILL_KINDS) & set(kinds) else []
    for kind in kinds:  # kinds alternate within each seed, so machine load drifts hit all alike
        run_dir = RUNS / f"s{seed}" / f"hdrln_{kind}{suffix}"
        shutil.rmtree(run_dir, ignore_errors=True)
        own = {"array": [f"agent.skills.runs=[{skill_runs}]", *units],
               "distilled": [f"agent.skills.student={student_dir(seed)}", *units],
               "distilled_primitive": [f"agent.skills.student={primitive_student_dir(seed)}",
                                       "agent.skills.primitive_head=true", *units]}.get(kind, [])
        wall = run_entry("train.py", *f"experiment={PRESETS[kind]}".split(), f"seed={seed}", f"train.max_steps={max_steps}",
                         *own, "train.progress=false", *extra, f"hydra.run.dir={run_dir}")
        mean, std = test_score(run_dir, episodes)
        ep = read_rows(run_dir / "results" / "episodes.csv")
        out[kind] = {"seed": seed, "mean": mean, "std": std, "wall_s": round(wall),
                     "steps": [int(r["step"]) for r in ep], "scores": [float(r["score"]) for r in ep]}
        if kind in OPTION_KINDS:  # kept in the JSON: the report is rewritten without the run directories
            out[kind]["options"] = option_stats(run_dir)
        if test_epsilon and kind not in SAMPLING_KINDS:
            m, sd = test_score(run_dir, episodes, epsilon=test_epsilon)
            out[kind]["test_epsilon"] = {"epsilon": test_epsilon, "mean": m, "std": sd}
    return out


def skill_steps(seed_result: dict) -> int:
    """The env steps a seed's skills trained for (demonstrations included), from its saved skills."""
    return sum(int(r["steps"]) for r in seed_result.get("skills", {}).values())


def equal_total(names: tuple, kinds: list[str], seed: int, args, extra: list[str], saved: dict) -> None:
    """Each flat arm of ``kinds`` on seed ``seed`` with the hierarchy's total env steps: ``--max-steps``
    (the controller's own) plus the steps the seed's three skills trained for; kept under the seed's
    ``total`` (run directories ``hdrln_<kind>_total``)."""
    before = saved.get(str(seed), {})
    if not before.get("skills"):
        raise SystemExit(f"--equal-total needs seed {seed}'s skills: run benchmarks/hierarchy.py --seeds {seed} first")
    budget = args.max_steps + skill_steps(before)
    runs = hierarchy(names, kinds, seed, budget, args.episodes, extra, suffix="_total")
    command = (f"python benchmarks/hierarchy.py --seeds {seed} --max-steps {args.max_steps} --episodes {args.episodes} "
               f"--only {args.only} --equal-total" + (f" --tag {args.tag}" if args.tag else "")
               + (f' --train-extra "{args.train_extra}"' if extra else ""))
    for run in runs.values():
        run.update(budget=budget, command=command)
    before.setdefault("total", {}).update(runs)


def hierarchy_wall(seed_result: dict) -> float | None:
    """The wall seconds seed ``seed_result``'s DSN array cost: its three skills' training and its
    controller's (None where a skill was reused, so its training time was not recorded)."""
    walls = [r.get("wall_s") for r in seed_result.get("skills", {}).values()]
    array = seed_result.get("runs", {}).get("array", {}).get("wall_s")
    if not walls or None in walls or array is None:
        return None
    return float(sum(walls) + array)


def equal_wall(kinds: list[str], seed: int, episodes: int, saved: dict) -> None:
    """Each flat arm of ``kinds`` at the seed's hierarchy's wall time: the last periodic checkpoint its
    ``--equal-total`` run (``hdrln_<kind>_total``) had written when the hierarchy (skills and array
    controller) had spent its own, tested as the other runs are; kept under the seed's ``wall``. Wall
    times compare only where the two ran under the same load, side by side."""
    from sc2hrl.runs.checkpoints import periodic

    before = saved.get(str(seed), {})
    budget = hierarchy_wall(before)
    if budget is None:
        raise SystemExit(f"--equal-wall needs seed {seed}'s skills and array trained with their wall times "
                         f"recorded: run benchmarks/hierarchy.py --seeds {seed} --only array first")
    for kind in kinds:
        run_dir = RUNS / f"s{seed}" / f"hdrln_{kind}_total"
        if not (run_dir / "results" / "episodes.csv").exists():
            raise SystemExit(f"--equal-wall needs {run_dir}: run --seeds {seed} --only {kind} --equal-total first")
        episodes_csv = read_rows(run_dir / "results" / "episodes.csv")
        command = (f"python benchmarks/hierarchy.py --seeds {seed} --episodes {episodes} --only {kind} --equal-wall"
                   + (f" --tag {STEM[len('hierarchy_'):]}" if STEM != "hierarchy" else ""))
        last = episodes_csv[-1]
        if float(last["wall_time"]) <= budget:  # its whole run took no longer than the hierarchy: a bound
            total = before.get("total", {}).get(kind)
            if total is None:
                raise SystemExit(f"seed {seed} has no --equal-total row for {kind}: run it first")
            before.setdefault("wall", {})[kind] = {
                "mean": total["mean"], "std": total["std"], "checkpoint": "latest.pt", "finished_first": True,
                "step": int(last["step"]), "wall_s": round(float(last["wall_time"])), "hierarchy_wall_s": round(budget),
                "command": command}
            continue
        rows = {int(r["episode"]): r for r in episodes_csv}
        within = [(ep, path) for ep, path in periodic(run_dir / "checkpoints")
                  if ep in rows and float(rows[ep]["wall_time"]) <= budget]
        if not within:
            raise SystemExit(f"{run_dir}: no checkpoint within the hierarchy's {budget:.0f} s")
        ep, path = within[-1]
        row = rows[ep]
        mean, std = test_score(run_dir, episodes, checkpoint=path.name)
        before.setdefault("wall", {})[kind] = {
            "mean": mean, "std": std, "checkpoint": path.name,
            "step": int(row["step"]), "wall_s": round(float(row["wall_time"])), "hierarchy_wall_s": round(budget),
            "command": command}


def wall_table(saved: dict, seeds: list[str]) -> str:
    """HDRLN against the flat arms' ``--equal-wall`` checkpoints, seed by seed ('' when none)."""
    got = [(s, k, saved[s]["wall"][k]) for s in seeds for k in FLAT_KINDS if k in saved[s].get("wall", {})]
    if not got:
        return ""
    lines = ["| seed | agent | wall s | env steps | test score (mean +- std) | array's score / this |",
             "|---|---|---|---|---|---|"]
    for s in sorted({s for s, _, _ in got}, key=int):
        array = saved[s]["runs"]["array"]
        skills = skill_steps(saved[s])
        lines.append(f"| {s} | {KINDS['array']}, skills' training included | {hierarchy_wall(saved[s]):.0f} | "
                     f"{(max(array['steps']) + skills) / 1e6:.3f}M | {array['mean']:.2f} +- {array['std']:.1f} | |")
        for seed, kind, r in got:
            if seed == s:
                what = ("its whole equal-total run, done sooner (latest.pt)" if r.get("finished_first")
                        else f"its checkpoint at that wall time ({r['checkpoint']})")
                lines.append(f"| {s} | {KINDS[kind]}, {what} | "
                             f"{r['wall_s']} | {r['step'] / 1e6:.3f}M | {r['mean']:.2f} +- {r['std']:.1f} | "
                             f"{array['mean'] / r['mean']:.2f} |")
    return ("\n\n## At equal wall time (`--equal-wall`)\n\nThe seed's hierarchy (its three skills trained, then its "
            "array's controller) and the flat arm's `--equal-total` run trained side by side, one beside the other "
            "on the machine's two cores, so both met the same load; the flat arm's row is the last periodic "
            "checkpoint it had written when the hierarchy had spent its wall time, tested as above (where its "
            "whole run took less time than the hierarchy, that run's own row: the flat arm had less time). A few "
            "seeds are anecdotes, not an interval:\n\n" + "\n".join(lines))


def total_table(saved: dict, seeds: list[str]) -> str:
    """HDRLN against the flat arms run with ``--equal-total``: scores, env steps and wall time, the
    skills' own training counted on the hierarchy's side ('' when no seed has such a run)."""
    flats = [k for k in FLAT_KINDS if any(k in saved[s].get("total", {}) for s in seeds)]
    if not flats:
        return ""
    lines = ["| agent | seeds | mean [95% CI] | worst seed | env steps per seed, skills' included | wall s per seed, "
             "skills' included (seeds with it recorded) | array's mean / this mean [95% CI] | P(array > this) [95% CI] |",
             "|---|---|---|---|---|---|---|---|"]
    array_seeds = [s for s in seeds if "array" in saved[s].get("runs", {})]
    walls = [saved[s]["runs"]["array"]["wall_s"] + sum(r["wall_s"] for r in saved[s]["skills"].values())
             for s in array_seeds if all(r.get("wall_s") for r in saved[s]["skills"].values())]
    steps = [max(saved[s]["runs"]["array"]["steps"]) + skill_steps(saved[s]) for s in array_seeds]
    x = [saved[s]["runs"]["array"]["mean"] for s in array_seeds]

    def row(label, scores, steps, walls, ratio=""):
        m = _stats.interval(scores)
        wall = f"{np.mean(walls):.0f} ({len(walls)})" if walls else ""
        return (f"| {label} | {len(scores)} | {m[0]:.2f} [{m[1]:.2f}, {m[2]:.2f}] | {min(scores):.2f} | "
                f"{np.mean(steps) / 1e6:.3f}M | {wall} | {ratio}")

    if x:
        lines.append(row(KINDS["array"], x, steps, walls, " | |"))
    for kind in flats:
        runs = [saved[s]["total"][kind] for s in seeds if kind in saved[s].get("total", {})]
        y = [r["mean"] for r in runs]
        cells = " | |"
        if x:
            r, pi = _stats.ratio_of_means_interval(x, y), _stats.prob_improvement_interval(x, y)
            cells = f"{r[0]:.2f} [{r[1]:.2f}, {r[2]:.2f}] | {pi[0]:.2f} [{pi[1]:.2f}, {pi[2]:.2f}] |"
        lines.append(row(f"{KINDS[kind]}, the hierarchy's total env steps", y, [max(r["steps"]) for r in runs],
                         [r["wall_s"] for r in runs], cells))
    return ("\n\n## At equal total env steps (`--equal-total`)\n\nThe hierarchy's budget counts its skills' own "
            "training (demonstrations included) beside the controller's steps; each flat arm here trained for that "
            "total on the same seed, tested as above:\n\n" + "\n".join(lines))


def option_stats(run_dir: Path, last: float = 0.2) -> dict[str, float]:
    """Mean of each ``options/*`` TensorBoard scalar over the last ``last`` of training's episodes."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    events = EventAccumulator(str(run_dir / "tb"), size_guidance={"scalars": 0})
    events.Reload()
    out = {}
    for tag in events.Tags()["scalars"]:
        if tag.startswith("options/"):
            values = [e.value for e in events.Scalars(tag)]
            out[tag[len("options/"):]] = float(np.mean(values[int(len(values) * (1 - last)):]))
    return out


def ablation_table(ablations: dict, saved: dict) -> str:
    """The Markdown of ``hierarchy_ablations.md``: each ablation run beside the same seed's and
    kind's run of ``hierarchy.md``, with its training curve's ends and option statistics."""
    tag = f" --tag {STEM[len('hierarchy_'):]}" if STEM != "hierarchy" else ""
    lines = ["# HDRLN ablations on the complex domain (embedded engine, 2-core CPU)\n",
             f"`python benchmarks/hierarchy.py{tag} --ablation <name> --seeds <s> --only <kinds>`: the complex-domain "
             f"runs of `{STEM}.md` again (same skills, student, budget and test), with the ablation's overrides. "
             "Option statistics: the last fifth of training; per skill (beacon, shards, roaches): its share of the "
             "decisions, the share of its choices made with its objective on screen, and the share of all "
             "decisions that had it on screen.\n"]
    for name, (what, overrides) in ABLATIONS.items():
        if name in ablations:
            lines.append(f"- `{name}` ({' '.join(overrides)}): {what}.")
    lines += ["", f"| ablation | seed | agent | greedy test | {STEM}.md's run | / the seed's flat DQN | training, first "
              "-> last tenth | skill choices | with the objective on screen | decisions with it on screen | choice "
              "rate with / without it on screen |", "|" + "---|" * 11]
    for name, by_seed in ablations.items():
        for seed, runs in sorted(by_seed.items(), key=lambda kv: int(kv[0])):
            for kind, r in runs.items():
                series_runs = saved.get(seed, {}).get("runs", {})
                base, flat = series_runs.get(kind), series_runs.get("flat")
                stats = r.get("options", {})
                skills = [k[len("choice_"):] for k in stats if k.startswith("choice_") and not k.startswith("choice_move")]
                cells = [", ".join(f"{stats.get(key + n, float('nan')):.2f}" for n in skills)
                         for key in ("choice_", "chosen_present_", "present_")]
                cells.append(", ".join(f"{lift(stats, n):.2f}" for n in skills))
                lines.append(f"| {name} | {seed} | {kind} | {r['mean']:.2f} +- {r['std']:.1f} | "
                             + (f"{base['mean']:.2f}" if base else "") + " | "
                             + (f"{r['mean'] / flat['mean']:.2f}x" if flat and flat["mean"] > 0 else "")
                             + f" | {first_last_tenth(r['scores'])} | "
                             + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def lift(stats: dict, name: str) -> float:
    """P(the controller chooses skill ``name`` | its objective on screen) / P(... | not on screen),
    from its share of choices c, the share of those made with the objective on screen q and the
    share of decisions that had it there p: ``(c q / p) / (c (1 - q) / (1 - p))``. Above 1: the
    skill is chosen more where it applies; inf where it is chosen only there (initiation sets); nan
    where undefined."""
    q, p = stats.get(f"chosen_present_{name}"), stats.get(f"present_{name}")
    if q is None or p is None:
        return float("nan")
    if q >= 1:  # every choice made with the objective on screen
        return float("inf") if p < 1 else float("nan")
    if not 0 < p < 1:
        return float("nan")
    return (q / p) / ((1 - q) / (1 - p))


SAMPLING_KINDS = ("flat_sc2le",)  # tested by sampling their policy (a pysc2 call): no --test-epsilon run
SKILL_KINDS = ("array", "distilled", "distilled_primitive")  # the kinds over a seed's trained skills
OPTION_KINDS = (*SKILL_KINDS, "scripted")  # the kinds whose controllers choose among options


def option_table(saved: dict, seeds: list[str]) -> str:
    """Per seed and HDRLN kind: each option's share of the controller's choices over the last
    fifth of training, and for each skill the share of its choices made with its objective on
    screen against the share of decisions that had it there (from the run's saved ``options``, else
    from its TensorBoard log)."""
    lines = ["| seed | agent | option | choices | its choices with the objective on screen | "
             "decisions with it on screen | choice rate with / without it on screen | mean length (steps) |",
             "|---|---|---|---|---|---|---|---|"]
    for seed in seeds:
        for kind in OPTION_KINDS:
            run_dir = RUNS / f"s{seed}" / f"hdrln_{kind}"
            stats = saved[seed]["runs"].get(kind, {}).get("options")
            if stats is None:
                if not (run_dir / "tb").exists():
                    continue
                stats = option_stats(run_dir)
            for name in sorted({k.split("_", 1)[1] for k in stats if k.startswith("choice_")},
                               key=lambda n: (not n.startswith("move_"), n)):
                cells = [f"{stats[key + name]:.2f}" if key + name in stats else ""
                         for key in ("choice_", "chosen_present_", "present_")]
                cells += [f"{lift(stats, name):.2f}" if "present_" + name in stats else "",
                          f"{stats['length_' + name]:.2f}" if "length_" + name in stats else ""]
                lines.append(f"| {seed} | {kind} | {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines) if len(lines) > 2 else ""


def plot(results: dict, path: Path, max_steps: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = np.linspace(0, max_steps, 49)[1:]
    fig, ax = plt.subplots(figsize=(9, 5.5))
    for kind, runs in results.items():
        curves = []
        for r in runs:  # rolling mean of WINDOW episodes, on a common env-step grid
            s = np.asarray(r["scores"])
            smooth = np.convolve(s, np.ones(WINDOW) / WINDOW, "valid") if len(s) >= WINDOW else s
            steps = np.asarray(r["steps"][len(s) - len(smooth):])
            curves.append(np.interp(grid, steps, smooth, left=np.nan))
        c = np.array(curves)
        with warnings.catch_warnings():  # grid points before every run's first full window are all NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            mean, low, high = np.nanmean(c, axis=0), np.nanmin(c, axis=0), np.nanmax(c, axis=0)
        line, = ax.plot(grid, mean, label=KINDS[kind])
        if len(runs) > 1:  # the band in its line's colour
            ax.fill_between(grid, low, high, alpha=0.2, color=line.get_color())
    ax.set_xlabel("env steps")
    ax.set_ylabel(f"game score per training episode\n(rolling mean of {WINDOW})")
    ax.set_title("ComplexDomain: the flat arms and HDRLN (mean over seeds; band: min-max)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8)  # below: clear of the curves
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def profile_arms(saved: dict, seeds: list[str]) -> dict[str, list[float]]:
    """Each arm's per-seed test scores, for the arms with 3 or more seeds (those drawn as profiles)."""
    arms = {k: [saved[s]["runs"][k]["mean"] for s in seeds if k in saved[s].get("runs", {})] for k in KINDS}
    return {k: v for k, v in arms.items() if len(v) >= 3}


def plot_profiles(saved: dict, seeds: list[str], path: Path) -> None:
    """Performance profiles (Agarwal et al. 2021) of the arms with 3 or more seeds: the fraction of seeds
    whose test score exceeds each threshold, with a 95% bootstrap band over seeds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arms = profile_arms(saved, seeds)
    if not arms:
        return
    taus = np.linspace(0, max(max(v) for v in arms.values()) * 1.05, 200)
    fig, ax = plt.subplots(figsize=(9, 5))
    for kind, scores in arms.items():
        curve, low, high = _stats.profile_interval(scores, taus)
        line, = ax.step(taus, curve, where="post", label=f"{KINDS[kind]} ({len(scores)} seeds)")
        ax.fill_between(taus, low, high, step="post", alpha=0.15, color=line.get_color())
    ax.set_xlabel("test score (mean of a seed's test episodes)")
    ax.set_ylabel("fraction of seeds scoring above")
    ax.set_title("ComplexDomain: performance profiles over seeds (band: 95% bootstrap)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def first_last_tenth(scores) -> str:
    """``"<mean of the first tenth> -> <mean of the last tenth>"`` of a run's training-episode scores."""
    scores = np.asarray(scores)
    tenth = max(1, len(scores) // 10)
    return f"{scores[:tenth].mean():.2f} -> {scores[-tenth:].mean():.2f}"


def curve_table(saved: dict, seeds: list[str]) -> str:
    """Mean training-episode score in the first and the last tenth of each run's episodes."""
    lines = ["| agent | " + " | ".join(f"seed {s}: first -> last tenth" for s in seeds) + " |",
             "|" + "---|" * (len(seeds) + 1)]
    for kind, label in KINDS.items():
        cells = []
        for s in seeds:
            run = saved[s]["runs"].get(kind)
            if not run or not run["scores"]:
                cells.append("")
                continue
            cells.append(first_last_tenth(run["scores"]))
        if any(cells):
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def made_by(seed_result: dict) -> dict[str, list[str]]:
    """The commands behind one seed's runs, each with the kinds it ran (the seed's last command
    first; a run without its own command is the seed's)."""
    out = {seed_result["command"]: []}
    for kind, run in seed_result["runs"].items():
        out.setdefault(run.get("command", seed_result["command"]), []).append(kind)
    return {c: kinds for c, kinds in out.items() if kinds} or {seed_result["command"]: ["skills"]}


def score_lines(saved: dict, seeds: list[str], pick) -> list[str]:
    """The Markdown rows of a flat-vs-HDRLN table: each kind's ``pick(run)`` (a dict with ``mean``
    and ``std``, or None) per seed, their mean, and over the flat DQN's own ``pick`` (mean, worst)."""
    lines = ["| agent | " + " | ".join(f"seed {s}" for s in seeds) + " | mean | / flat, mean | / flat, worst seed |",
             "|" + "---|" * (len(seeds) + 4)]
    for kind, label in KINDS.items():
        runs = [pick(r) if (r := saved[s]["runs"].get(kind)) else None for s in seeds]
        if not any(runs):
            continue
        flats = [pick(f) if (f := saved[s]["runs"].get("flat")) else None for s in seeds]
        ratios = [r["mean"] / f["mean"] for r, f in zip(runs, flats) if r and f and f["mean"] > 0]
        lines.append(f"| {label} | " + " | ".join(f"{r['mean']:.2f} +- {r['std']:.1f}" if r else "" for r in runs)
                     + f" | {np.mean([r['mean'] for r in runs if r]):.2f} | "
                     + (f"{np.mean(ratios):.2f} | {min(ratios):.2f} |" if ratios else " | |"))
    return lines


FLAT_KINDS = ("flat", "flat_grid", "flat_ppo", "flat_sc2le")  # the flat arms every other kind is compared with


def interval_table(saved: dict, seeds: list[str]) -> str:
    """Each kind over the seeds as Agarwal et al. (2021) aggregate (``_stats``): the mean and the IQM of the
    seeds' scores with 95% bootstrap intervals, the worst seed, and against each flat arm run (``FLAT_KINDS``)
    the ratio of the means (not a mean of per-seed ratios) and the probability of improvement, each with its
    interval."""
    scores = {kind: [saved[s]["runs"][kind]["mean"] for s in seeds if saved[s]["runs"].get(kind)] for kind in KINDS}
    flats = [k for k in FLAT_KINDS if scores[k]]
    lines = ["| agent | seeds | mean [95% CI] | IQM [95% CI] | worst seed | "
             + " | ".join(f"mean / {k}'s mean [95% CI] | P(improvement over {k}) [95% CI]" for k in flats) + " |",
             "|" + "---|" * (5 + 2 * len(flats))]
    for kind, label in KINDS.items():
        x = scores[kind]
        if not x:
            continue
        m, iq = _stats.interval(x), _stats.interval(x, _stats.iqm)
        row = (f"| {label} | {len(x)} | {m[0]:.2f} [{m[1]:.2f}, {m[2]:.2f}] | {iq[0]:.2f} [{iq[1]:.2f}, {iq[2]:.2f}] "
               f"| {min(x):.2f} |")
        for flat in flats:
            if kind == flat:
                row += " | |"
                continue
            r, pi = _stats.ratio_of_means_interval(x, scores[flat]), _stats.prob_improvement_interval(x, scores[flat])
            row += f" {r[0]:.2f} [{r[1]:.2f}, {r[2]:.2f}] | {pi[0]:.2f} [{pi[1]:.2f}, {pi[2]:.2f}] |"
        lines.append(row)
    counts = sorted({len(x) for x in scores.values() if x})
    few = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]} to {counts[-1]}"
    return ("\n\nOver the seeds (each seed's score the mean of its test episodes; 95% percentile-bootstrap "
            f"intervals, `benchmarks/_stats.py`; with {few} seeds an interval says little; each arm on its own seeds: "
            "a ratio is of the two arms' means, a probability of improvement over all pairs of their seeds):\n\n" + "\n".join(lines))


def epsilon_table(saved: dict, seeds: list[str]) -> str:
    """The runs tested with ``--test-epsilon`` too: each kind per seed and over the flat DQN's own
    epsilon test ('' when no run has one)."""
    eps = {r["test_epsilon"]["epsilon"] for s in seeds for r in saved[s]["runs"].values() if "test_epsilon" in r}
    if not eps:
        return ""
    lines = score_lines(saved, seeds, lambda run: run.get("test_epsilon"))
    return (f"\n\nThe same checkpoints tested with epsilon {', '.join(f'{e:g}' for e in sorted(eps))} (`--test-epsilon`, "
            "the DQN Atari protocol: an HDRLN controller draws a uniform option per decision with that "
            "probability, as in its training episodes; the flat DQN a uniform move per step):\n\n" + "\n".join(lines))


def tables(saved: dict, episodes: int, skill_episodes: int) -> str:
    """The Markdown of ``hierarchy.md`` from every seed in ``saved`` (seed -> its results)."""
    seeds = sorted(saved, key=int)
    lines = score_lines(saved, seeds, lambda run: run)
    skill_lines = ["| skill | " + " | ".join(f"seed {s}" for s in seeds) + " | mean | worst |",
                   "|" + "---|" * (len(seeds) + 3)]
    for name in dict.fromkeys(n for s in seeds for n in saved[s]["skills"]):  # the skills each seed trained
        got = [saved[s]["skills"].get(name) for s in seeds]
        means = [g["mean"] for g in got if g]
        skill_lines.append(f"| {name} | " + " | ".join(f"{g['mean']:.2f} +- {g['std']:.1f} ({g['steps']} steps)"
                                                     if g else "" for g in got)
                           + f" | {np.mean(means):.2f} | {min(means):.2f} |")
    dist_lines = distill_lines(saved, seeds, "distill")
    primitive = distill_lines(saved, seeds, "distill_primitive")
    commands = "\n".join(f"- seed {s}: `{command}` ({', '.join(kinds)}"
                         + (f"; {saved[s]['minutes']:.0f} min)" if command == saved[s]["command"] else ")")
                         for s in seeds for command, kinds in made_by(saved[s]).items())
    own = ("Every seed's array and student are zoo/'s skills and student (trained once, seed 0, by "
           "`benchmarks/zoo.py`; their rows below are zoo/'s): only the complex-domain runs train."
           if all(saved[s].get("zoo") for s in seeds) else "Each seed trains its own skills and student.")
    return ("# Hierarchy on the complex domain (embedded engine, 2-core CPU)\n\n" + commands + "\n\n"
            f"{own} Complex-domain runs: the last checkpoint, {episodes} "
            "greedy episodes, seeds 20000+; '/ flat' divides by the flat DQN of the same seed. Scores are the "
            "game's own (beacon +1, shard +1, roach +10, marine lost -1; at most 27 per cycle).\n\n"
            + "\n".join(lines) + interval_table(saved, seeds) + epsilon_table(saved, seeds) + total_table(saved, seeds)
            + wall_table(saved, seeds)
            + (f"\n\nPerformance profiles over the seeds (the fraction of seeds scoring above each test score; "
               f"band: 95% bootstrap over seeds):\n\n![performance profiles]({STEM}_profiles.png)"
               if profile_arms(saved, seeds) else "")
            + f"\n\n![learning curves]({STEM}.png)\n\n"
            "Does the controller learn? The game score per training episode (exploring), the first tenth of "
            "the training episodes against the last tenth, per seed:\n\n" + curve_table(saved, seeds) + "\n\n"
            f"## The skills (on their own minigames, {skill_episodes} greedy episodes, best checkpoint)\n\n"
            + "\n".join(skill_lines) + "\n\n## The distilled students (each head in its teacher's minigame, "
            f"{skill_episodes} greedy episodes)\n\n" + "\n".join(dist_lines) + "\n"
            + ("\n## The student with a primitive-action head (`distill.primitive_head=true`; head 'primitive' "
               "is tested in every teacher's minigame)\n\n" + "\n".join(primitive) + "\n" if len(primitive) > 2 else "")
            + ("\n## What the controllers chose (TensorBoard `options/`, the last fifth of training)\n\n"
               + options + "\n" if (options := option_table(saved, seeds)) else ""))


def distill_lines(saved: dict, seeds: list[str], key: str) -> list[str]:
    """The Markdown rows of the students' table from each seed's ``key`` rows (``distill`` or
    ``distill_primitive``): per head, the student / teacher score on each seed and the worst ratio."""
    lines = ["| head (teacher map) | " + " | ".join(f"seed {s}: student / teacher" for s in seeds)
             + " | worst |", "|" + "---|" * (len(seeds) + 2)]
    heads = max((saved[s].get(key) or [] for s in seeds), key=len)
    for j, head in enumerate(heads):
        rows = [(saved[s].get(key) or [None] * (j + 1))[j] for s in seeds]
        ratios = [r["ratio"] for r in rows if r]
        lines.append(f"| {head.get('head', j)} ({head['map']}) | " + " | ".join(
            f"{r['student']:.2f} / {r['teacher']:.2f} = {r['ratio']:.2f}" if r else "" for r in rows)
            + f" | {min(ratios):.2f} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument("--tag", default="", help="a separate series: runs/hierarchy_<tag>/, hierarchy_<tag>.md/.png/.json")
    parser.add_argument("--max-steps", type=int, default=200000, help="env steps per complex-domain run")
    parser.add_argument("--episodes", type=int, default=50, help="greedy test episodes per complex-domain run")
    parser.add_argument("--skill-episodes", type=int, default=100,
                        help="greedy test episodes per skill and per distilled head")
    parser.add_argument("--only", default="flat,array,distilled,scripted")
    parser.add_argument("--skills", default=",".join(DEFAULT_SKILLS),
                        help="the beacon, shards and roach skills' experiments, in that order")
    parser.add_argument("--retrain-skills", action="store_true")
    parser.add_argument("--zoo", action="store_true",
                        help="every seed's skills and student are zoo/'s (trained once): only the complex-domain runs train")
    parser.add_argument("--test-epsilon", type=float, default=0.0,
                        help="also test each complex-domain run with evaluate.py epsilon=E (0: greedy only)")
    parser.add_argument("--train-extra", default="", help="overrides added to every train.py call")
    parser.add_argument("--skill-extra", default="", help="overrides added to the skills' train.py calls alone")
    parser.add_argument("--distill-extra", default="", help="overrides added to every distill.py call")
    parser.add_argument("--equal-total", action="store_true",
                        help="only the flat arms of --only, each given the hierarchy's total env steps: --max-steps "
                             "plus the seed's skills' own training steps (its saved skills); the table 'at equal "
                             "total env steps'")
    parser.add_argument("--equal-wall", action="store_true",
                        help="only the flat arms of --only with an --equal-total run on the seed: each tested at the "
                             "checkpoint it had reached when the seed's hierarchy (skills and array) had spent its wall "
                             "time (meaningful where the two trained side by side); the table 'at equal wall time'")
    parser.add_argument("--report", action="store_true",
                        help="only rewrite hierarchy.md and hierarchy.png from hierarchy.json and the run directories")
    parser.add_argument("--ablation", choices=sorted(ABLATIONS),
                        help="only the complex-domain runs of --only, with this ablation's overrides")
    parser.add_argument("--growth", action="store_true",
                        help="only the growth experiment on each of --seeds (a seed's missing skills are trained with "
                             "--skill-extra; a finished variant is kept "
                             "unless --retrain-skills): writes distill_growth[_<tag>].md")
    args = parser.parse_args()
    global RUNS, STEM, USE_ZOO
    try:
        STEM = series(args.tag)
    except ValueError as e:
        parser.error(str(e))
    RUNS = OUT.parent / "runs" / STEM
    names = tuple(args.skills.split(","))
    if len(names) != 3:
        parser.error(f"--skills needs the beacon, shards and roach skills, got {args.skills!r}")
    seeds, kinds, extra = [int(s) for s in args.seeds.split(",")], args.only.split(","), args.train_extra.split()
    USE_ZOO = args.zoo
    if args.zoo and (args.growth or args.retrain_skills or args.skills != ",".join(DEFAULT_SKILLS)):
        parser.error("--zoo takes zoo/'s final skills and student as they are: no --growth, --retrain-skills or --skills")
    if args.growth:
        print(growth(names, seeds, args.retrain_skills, args.skill_episodes, args.tag, args.skill_extra.split(),
                     args.distill_extra.split()))
        return
    store = OUT / f"{STEM}.json"
    saved = json.loads(store.read_text()) if store.exists() else {}
    saved = {k: v for k, v in saved.items() if k.isdigit()}  # the layout before per-seed skills is dropped
    if args.ablation:
        ablate(args.ablation, names, seeds, kinds, args, extra, saved)
        return
    if args.equal_wall:
        if set(kinds) - set(FLAT_KINDS):
            parser.error(f"--equal-wall tests flat arms only ({', '.join(FLAT_KINDS)}), got --only {args.only}")
        for seed in seeds:
            equal_wall(kinds, seed, args.episodes, saved)
            store.write_text(json.dumps(saved, indent=1))
    if args.equal_total:
        if set(kinds) - set(FLAT_KINDS):
            parser.error(f"--equal-total trains flat arms only ({', '.join(FLAT_KINDS)}), got --only {args.only}")
        for seed in seeds:
            equal_total(names, kinds, seed, args, extra, saved)
            store.write_text(json.dumps(saved, indent=1))
    for seed in [] if args.report or args.equal_total or args.equal_wall else seeds:
        t0 = time.perf_counter()
        before = saved.get(str(seed), {})
        # the flat and scripted runs need no trained skill: without array/distilled the seed's saved ones stay
        trained = bool(set(SKILL_KINDS) & set(kinds))
        result = {"skills": skills(names, seed, args.skill_episodes, args.retrain_skills,
                                   extra + args.skill_extra.split()) if trained
                  else before.get("skills", {})}
        result["distill"] = (distill(names, seed, args.retrain_skills, args.skill_episodes, args.distill_extra.split())
                             if "distilled" in kinds else before.get("distill", []))
        result["distill_primitive"] = (distill(names, seed, args.retrain_skills, args.skill_episodes,
                                               args.distill_extra.split(), primitive=True)
                                       if "distilled_primitive" in kinds else before.get("distill_primitive", []))
        result["runs"] = hierarchy(names, kinds, seed, args.max_steps, args.episodes, extra,
                                   test_epsilon=args.test_epsilon)
        result["minutes"] = (time.perf_counter() - t0) / 60
        result["zoo"] = args.zoo
        result["command"] = (f"python benchmarks/hierarchy.py --seeds {seed} --max-steps {args.max_steps} "
                             f"--episodes {args.episodes} --skill-episodes {args.skill_episodes} --only {args.only}"
                             + (f" --skills {args.skills}" if names != DEFAULT_SKILLS else "")
                             + (" --zoo" if args.zoo else "") + (f" --tag {args.tag}" if args.tag else "")
                             + (f" --test-epsilon {args.test_epsilon:g}" if args.test_epsilon else "")
                             + (f' --train-extra "{args.train_extra}"' if extra else "")
                             + (f' --skill-extra "{args.skill_extra}"' if args.skill_extra else "")
                             + (f' --distill-extra "{args.distill_extra}"' if args.distill_extra else ""))
        for run in result["runs"].values():  # each run keeps the command that made it
            run["command"] = result["command"]
        old = {k: {**v, "command": v.get("command", before.get("command"))} for k, v in before.get("runs", {}).items()}
        result["runs"] = {**{k: v for k, v in old.items() if k not in result["runs"]}, **result["runs"]}
        if "total" in before:  # the flat arms at the hierarchy's total env steps stand (the skills' budget is fixed);
            result["total"] = before["total"]  # at its wall time they do not where the skills or the array trained again
        if "wall" in before and not trained:
            result["wall"] = before["wall"]
        saved[str(seed)] = result
        OUT.mkdir(parents=True, exist_ok=True)
        store.write_text(json.dumps(saved, indent=1))
    by_kind: dict[str, list] = {}
    for s in sorted(saved, key=int):
        for kind, r in saved[s]["runs"].items():
            by_kind.setdefault(kind, []).append(r)
    plot(by_kind, OUT / f"{STEM}.png", args.max_steps)
    plot_profiles(saved, sorted(saved, key=int), OUT / f"{STEM}_profiles.png")
    text = tables(saved, args.episodes, args.skill_episodes)
    (OUT / f"{STEM}.md").write_text(text)
    print(text)


def ablate(name: str, names: tuple, seeds: list[int], kinds: list[str], args, extra: list[str], saved: dict) -> None:
    """The complex-domain runs of ``kinds`` with ablation ``name``'s overrides, on each seed's
    skills and student; accumulates ``hierarchy_ablations.json`` and rewrites its Markdown."""
    store = OUT / f"{STEM}_ablations.json"
    ablations = json.loads(store.read_text()) if store.exists() else {}
    for seed in seeds:
        if "array" in kinds and not (skill_dir(seed, names[0]) / "checkpoints").exists():
            raise SystemExit(f"--ablation needs seed {seed}'s skills: run benchmarks/hierarchy.py --seeds {seed} first")
        runs = hierarchy(names, kinds, seed, args.max_steps, args.episodes, extra + ABLATION_BASE + ABLATIONS[name][1],
                         suffix=f"_{name}")
        for kind, r in runs.items():
            r["options"] = option_stats(RUNS / f"s{seed}" / f"hdrln_{kind}_{name}")
        ablations.setdefault(name, {}).setdefault(str(seed), {}).update(runs)
        store.write_text(json.dumps(ablations, indent=1))
    text = ablation_table(ablations, saved)
    (OUT / f"{STEM}_ablations.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
