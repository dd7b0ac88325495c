"""Policy distillation of trained skills into one multi-head student (``distill.py``).

1. Each teacher (a trained minigame run) plays its own env epsilon-greedily (``distill.
   collect_epsilon``); its observations and Q values are kept: the teacher's dataset.
2. One student (:class:`~sc2hrl.networks.multihead.MultiHeadNet`: shared trunk, one head per
   teacher) is trained on minibatches drawn per teacher in turn, with the NLL, MSE or KL loss.
3. Each head is tested: greedy-action agreement with its teacher on held-out states, and the
   game score of greedy test episodes in the teacher's env, beside the teacher's own score.

With ``distill.primitive_head`` the student also gets the report's primitive-action head, trained
on every teacher's minibatch beside that teacher's own head (the teachers must share one action
space) and tested in every teacher's env (rows ``primitive`` of the table).

Growing a student (``student=<distill run>``) adds one head per new skill; with
``distill.freeze_trunk`` only the new heads train and the old heads' outputs stay exactly as they
were, otherwise the trunk adapts too and the old heads drift (measured on the old teachers' states),
unless ``distill.rehearse`` keeps distilling the old teachers beside the new ones.
Outputs: ``checkpoints/student.pt``, ``tb/``, ``results/distill.csv`` and ``results/distill.md``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from torch.utils.tensorboard import SummaryWriter
from tqdm.auto import tqdm

from sc2hrl.agents.greedy import GreedyAgent
from sc2hrl.config.errors import ConfigError
from sc2hrl.learning.distill import agreement, distillation_loss
from sc2hrl.learning.optim import make_optimizer
from sc2hrl.loops.interrupt import StopRequest
from sc2hrl.loops.rollout import rollout, rollout_vector
from sc2hrl.networks.multihead import PRIMITIVE, MultiHeadNet, count_parameters
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.runs.results import CsvLog
from sc2hrl.wiring.envs import build_batched_env, build_env
from sc2hrl.wiring.skills import load_q_network, load_student, masked_q, run_action_mask, turn_marks

FIELDS = ("head", "teacher", "map", "teacher_params", "teacher_score", "student_score", "score_ratio",
          "agreement", "agreement_before", "student_score_before", "new")


@dataclass
class Teacher:
    """A trained run as a teacher: its config, frozen network, and collected states."""

    run: str
    cfg: DictConfig
    network: torch.nn.Module
    obs: torch.Tensor  # (N, C, H, W) float32 states, training part first
    q: torch.Tensor  # (N, n_actions) the teacher's Q values on them
    n_train: int
    # obs -> allowed actions where the teacher trained with action_space.mask_own_cell (it, and each head
    # of it, then acts greedily among those; the distillation targets stay its raw Q values)
    mask: Callable[[torch.Tensor], torch.Tensor] | None = None
    turn_channels: int = 0  # a per-unit teacher's channels of the unit in turn, after its observation

    @property
    def map_name(self) -> str:
        """The minigame's map, or the toy problem's / gymnasium env's id."""
        return str(self.cfg.env.get("map_name") or self.cfg.env.get("id"))

    def grid(self) -> list[int] | None:
        g = self.cfg.network.get("grid")
        return None if g is None else [int(v) for v in g]


def collect(network, cfg: DictConfig, n_states: int, epsilon: float, seed: int, device, progress,
            num_envs: int = 8) -> np.ndarray:
    """``n_states`` observations of the teacher playing its own env epsilon-greedily (the rollout
    loop, ``num_envs`` envs at once; episode ``i`` seeded ``seed + i``)."""
    states: list[np.ndarray] = []

    def keep(slot, env, obs, info, done) -> bool:
        if not done:  # the states the teacher acts on (not the terminal ones)
            states.append(obs)
            progress.update(1)
        return len(states) >= n_states

    probe = build_env(cfg)
    n_actions = int(probe.action_space.n)
    probe.close()
    actor = GreedyAgent(network, device, epsilon=epsilon, n_actions=n_actions, seed=seed)
    rollout(actor, lambda: build_env(cfg), episodes=n_states, num_envs=num_envs, seed=seed, observer=keep)
    return np.stack(states[:n_states])


def load_teacher(run: str, cfg: DictConfig, device, progress, index: int) -> Teacher:
    d = cfg.distill
    run_cfg, base, network = load_q_network(run, cfg.checkpoint, device, minigame=False)
    mask = run_action_mask(run_cfg, base)
    marks = turn_marks(run_cfg, base)  # None but for a per-unit minigame run
    states = collect(masked_q(network, mask), run_cfg, d.states_per_teacher + d.agreement_states, d.collect_epsilon,
                     cfg.seed + 1000 * index, device, progress)
    obs = torch.as_tensor(states, device=device).float()
    with torch.no_grad():
        q = torch.cat([network(chunk) for chunk in obs.split(1024)])
    return Teacher(str(run), run_cfg, network, obs, q, d.states_per_teacher, mask, 0 if marks is None else marks.n)


def teacher_score(teacher: Teacher, q_values, cfg: DictConfig, device) -> float:
    """Mean game score of greedy test episodes of ``q_values`` in the teacher's env: one world
    each of the batched engine core where the teacher's env runs on it (``distill.batched_tests``),
    else on 8 envs of its own kind with episode ``i`` seeded ``seed + 20000 + i``."""
    seed, n = cfg.seed + 20_000, cfg.distill.test_episodes
    if cfg.distill.batched_tests and "map_name" in teacher.cfg.env:
        try:
            envs = build_batched_env(teacher.cfg, n)
        except ConfigError:  # an env key the batched core does not apply: test on the façades
            pass
        else:
            return float(rollout_vector(GreedyAgent(q_values, device), envs, seed=seed).scores.mean())
    res = rollout(GreedyAgent(q_values, device), lambda: build_env(teacher.cfg), n, num_envs=min(8, n), seed=seed)
    return float(res.scores.mean())


def teacher_turn(step: int, n_teachers: int, switch_every: int = 1) -> int:
    """The teacher whose minibatch gradient step ``step`` draws: ``switch_every`` consecutive steps
    per teacher, in turn (the report's teacher switch period; 1: a new teacher every step)."""
    return (step // switch_every) % n_teachers


def train_student(student: MultiHeadNet, teachers: list[Teacher], heads: list[int], cfg: DictConfig,
                  tb: SummaryWriter, params, progress, resume: dict | None = None, save=None) -> None:
    """``distill.steps`` gradient steps, minibatches drawn per teacher (head) in turn, ``distill.
    switch_every`` consecutive steps per teacher (1: a new teacher every step). Every
    ``distill.save_every`` steps ``save(training_state)`` (optimiser, sampler, step); ``resume``
    is such a state: training goes on exactly where it stopped."""
    d = cfg.distill
    opt = make_optimizer(instantiate(cfg.optim), params)  # the optim group (conf/distill.yaml: adam, lr 1e-3)
    gen = torch.Generator(device=teachers[0].obs.device).manual_seed(cfg.seed)
    first = 0
    if resume is not None:
        opt.load_state_dict(resume["optimizer"])
        gen.set_state(resume["generator"])
        first = int(resume["step"])
        progress.update(first)
    student.train()
    with StopRequest() as stop:
        for step in range(first, d.steps):
            if stop.requested:  # Ctrl-C / SIGTERM: the state of this step, then stop (the same command continues)
                if save is not None:
                    save({"optimizer": opt.state_dict(), "generator": gen.get_state(), "step": step})
                raise DistillStopped(f"{stop.signal_name}: stopped at step {step} of {d.steps}; the same command "
                                     "continues the student")
            _one_step(student, teachers, heads, d, opt, gen, tb, progress, step, first, save)
    student.eval()


class DistillStopped(Exception):
    """A stop signal ended the distillation politely (its state saved)."""


def _one_step(student, teachers, heads, d, opt, gen, tb, progress, step, first, save) -> None:
    """One gradient step of the teacher in turn (and the periodic save before it)."""
    if save is not None and step > first and step % d.save_every == 0:
        save({"optimizer": opt.state_dict(), "generator": gen.get_state(), "step": step})
    j = teacher_turn(step, len(heads), d.switch_every)
    t = teachers[j]
    idx = torch.randint(0, t.n_train, (d.batch_size,), generator=gen, device=t.obs.device)
    loss = step_loss(student, t.obs[idx], t.q[idx], heads[j], d)
    opt.zero_grad(set_to_none=True)
    loss.backward()
    opt.step()
    if step % 50 == 0:
        tb.add_scalar(f"distill/loss_head{heads[j]}", loss.item(), step)
    progress.update(1)


def step_loss(student: MultiHeadNet, obs: torch.Tensor, teacher_q: torch.Tensor, head: int, d) -> torch.Tensor:
    """The loss of one minibatch of one teacher: its own head's, plus the primitive-action head's
    on the same states and targets when the student has one (one trunk pass for both)."""
    features = student.features(obs)
    loss = distillation_loss(student.head(head)(features), teacher_q, d.loss, d.tau)
    if student.primitive is not None:
        loss = loss + distillation_loss(student.primitive(features), teacher_q, d.loss, d.tau)
    return loss


def held_out_agreement(student: MultiHeadNet, teacher: Teacher, head: int | str) -> float:
    with torch.no_grad():
        obs = teacher.obs[teacher.n_train:]
        student_q, teacher_q = student(obs, head), teacher.q[teacher.n_train:]
        if teacher.mask is not None:  # the greedy actions among the allowed ones, as both act
            allowed = teacher.mask(obs)
            student_q, teacher_q = (q.masked_fill(~allowed, float("-inf")) for q in (student_q, teacher_q))
        return agreement(student_q, teacher_q)


def run_distill(cfg: DictConfig, run_dir: Path, device) -> list[dict]:
    """Distil ``cfg.skills`` into a new student (or into ``cfg.student``, grown); returns the table
    rows. A run directory holding an unfinished student (a killed distillation) continues it
    exactly: the teachers' states are collected again (seeded: the same states), the student,
    its optimiser and sampler come from the last ``distill.save_every`` checkpoint."""
    d = cfg.distill
    if not cfg.skills:
        raise ValueError("skills=[<run dir>,...] must name at least one trained run")
    hide = (not sys.stderr.isatty()) if cfg.progress is None else not cfg.progress
    student, old_heads = load_student(cfg.student, device) if cfg.student else (None, {"heads": []})
    old_heads = old_heads["heads"]
    runs, n_old = [h["run"] for h in old_heads] + [str(r) for r in cfg.skills], len(old_heads)
    unfinished = unfinished_student(run_dir, runs, device)
    with tqdm(total=len(runs) * (d.states_per_teacher + d.agreement_states), desc="collect", unit="state",
              disable=hide, dynamic_ncols=True) as bar:
        teachers = [load_teacher(r, cfg, device, bar, i) for i, r in enumerate(runs)]
    student = student_for(teachers, student, cfg, device)
    before = unfinished["before"] if unfinished else {
        j: (held_out_agreement(student, teachers[j], j), teacher_score(teachers[j], lambda x, h=j: student(x, h),
                                                                      cfg, device)) for j in range(n_old)}
    new_heads = [student.add_head(t.q.shape[1], t.grid()) for t in teachers[n_old:]]
    if d.primitive_head and student.primitive is None:
        if n_old:
            raise ValueError(f"student {cfg.student} has no primitive-action head: distill.primitive_head=true "
                             "needs a new student (the head learns from every teacher)")
        student.add_primitive_head(**primitive_head_spec(teachers))
    if unfinished:
        student.load_state_dict(unfinished["network"])
    params, train_on, heads = trainable(student, teachers, n_old, new_heads, d.freeze_trunk, d.rehearse)
    heads_state = [{"run": h["run"], "config": h["config"]} for h in old_heads]
    heads_state += [{"run": t.run, "config": OmegaConf.to_container(t.cfg, resolve=True)} for t in teachers[n_old:]]

    def save(training: dict | None) -> None:  # training None: the finished student
        ckpt.save_atomic({"spec": student.spec(), "network": student.state_dict(), "heads": heads_state,
                          "runs": runs, "before": before, "training": training}, run_dir / "checkpoints" / ckpt.STUDENT)

    tb = SummaryWriter(str(run_dir / "tb"))
    with tqdm(total=d.steps, desc="distill", unit="step", disable=hide, dynamic_ncols=True) as bar:
        train_student(student, train_on, heads, cfg, tb, params, bar,
                      resume=unfinished["training"] if unfinished else None, save=save)
    tb.close()
    save(None)
    rows = [head_row(student, j, t, before.get(j), j >= n_old, cfg, device) for j, t in enumerate(teachers)]
    if student.primitive is not None:
        rows += [head_row(student, PRIMITIVE, t, None, True, cfg, device, teacher_row=r) for t, r in zip(teachers, rows)]
    write_table(rows, count_parameters(student), run_dir / "results", cfg)
    return rows


def unfinished_student(run_dir: Path, runs: list[str], device) -> dict | None:
    """The checkpoint of a distillation into ``run_dir`` that was cut short, or None (a new one)."""
    path = run_dir / "checkpoints" / ckpt.STUDENT
    if not path.is_file():
        return None
    state = ckpt.load(path, map_location=device)
    if state.get("training") is None:
        raise ValueError(f"{run_dir} already holds a distilled student: grow it with student={run_dir} "
                         "or choose a new hydra.run.dir")
    if state.get("runs") != runs:
        raise ValueError(f"{run_dir} holds an unfinished distillation of {state.get('runs')}, not of {runs}: "
                         "rerun it with its own skills or choose a new hydra.run.dir")
    return state


def student_for(teachers: list[Teacher], student: MultiHeadNet | None, cfg: DictConfig, device) -> MultiHeadNet:
    """A new student for the teachers' common input shape, or the grown one after checking it fits.
    A per-unit teacher (``action_space.per_unit``) observes the others' format and then the channels
    of the unit in turn: the student takes those too, the other teachers' states zero-padded."""
    turns = {t.turn_channels for t in teachers} - {0}
    if len(turns) > 1:
        raise ValueError(f"the per-unit teachers mark the unit in turn with {sorted(turns)} channels: distil "
                         "teachers of one turn channel (env.channels: turn or turn_distance)")
    extra = turns.pop() if turns else 0
    shapes = {(t.obs.shape[1] - t.turn_channels, *t.obs.shape[2:]) for t in teachers}
    vectors = all(len(s) == 1 for s in shapes)
    if vectors and cfg.network.kind != "mlp":
        raise ValueError(f"the teachers observe vectors {sorted(shapes)} (toy problems): distill them into "
                         "network.kind=mlp, not network.kind=" + str(cfg.network.kind))
    if len(shapes) != 1 and not (vectors and cfg.network.kind == "mlp"):
        raise ValueError(f"the teachers' observations differ in shape {sorted(shapes)}: a shared trunk needs "
                         "one input format (train the skills with the same env.observation, e.g. ObjectiveChannels; "
                         "toy problems' vectors of different lengths share network.kind=mlp, zero-padded)")
    shape = max(shapes) if vectors else shapes.pop()  # vectors: the longest; shorter ones are zero-padded
    if extra:
        shape = (shape[0] + extra, *shape[1:])
    if student is None:
        n = cfg.network
        return MultiHeadNet(shape, [], n.kind, n.channels, n.kernels, n.hidden, n.input_scale).to(device)
    if tuple(student.in_shape) != shape and not (vectors and len(student.in_shape) == 1 and student.in_shape >= shape):
        raise ValueError(f"student {cfg.student} takes {student.in_shape}, the new skills give {shape}")
    return student


def primitive_head_spec(teachers: list[Teacher]) -> dict:
    """The primitive-action head's spec: the teachers' one action space (refused if they differ)."""
    spaces = {(int(t.q.shape[1]), None if t.grid() is None else tuple(t.grid())) for t in teachers}
    if len(spaces) != 1:
        raise ValueError(f"distill.primitive_head=true needs teachers of one action space, got (actions, grid) "
                         f"{sorted(spaces, key=str)}: train the skills with the same action_space")
    n, grid = spaces.pop()
    return {"n_actions": n, "grid": None if grid is None else list(grid)}


def trainable(student: MultiHeadNet, teachers: list[Teacher], n_old: int, new_heads: list[int], freeze_trunk: bool,
              rehearse: bool = False):
    """(parameters, teachers, heads) to train: all of a new student; a grown one's new heads, with the
    trunk unless ``freeze_trunk`` (then the old heads stay exact; else they drift, as measured);
    with ``rehearse`` every head and the trunk, on the old teachers' states as well as the new ones'
    (the old heads keep being distilled while the trunk learns the new skills)."""
    if not n_old:
        return list(student.parameters()), teachers, list(range(len(teachers)))
    if rehearse:
        if freeze_trunk:
            raise ValueError("distill.rehearse=true trains the trunk on every teacher: it needs "
                             "distill.freeze_trunk=false")
        return list(student.parameters()), teachers, list(range(n_old)) + list(new_heads)
    params = [p for h in new_heads for p in student.heads[h].parameters()]
    if not freeze_trunk:  # the trunk and the primitive-action head (which also learns the new teachers)
        params = list(student.trunk.parameters()) + params
        params += list(student.primitive.parameters()) if student.primitive is not None else []
    elif student.primitive is not None:  # a frozen trunk keeps the primitive head exact too
        student.primitive.requires_grad_(False)
    return params, teachers[n_old:], new_heads


def head_row(student: MultiHeadNet, j: int | str, t: Teacher, before, new: bool, cfg: DictConfig, device,
             teacher_row: dict | None = None) -> dict:
    """One row of the table: head ``j`` against its teacher (scores, agreement, before growing);
    ``teacher_row``: that teacher's score was measured already (the primitive head's rows)."""
    t_score = teacher_row["teacher_score"] if teacher_row else teacher_score(t, masked_q(t.network, t.mask), cfg,
                                                                             device)
    s_score = teacher_score(t, masked_q(lambda x: student(x, j), t.mask), cfg, device)
    ag_before, sc_before = before or (float("nan"), float("nan"))
    return {"head": j, "teacher": t.run, "map": t.map_name, "teacher_params": count_parameters(t.network),
            "teacher_score": t_score, "student_score": s_score,
            "score_ratio": s_score / t_score if t_score else float("nan"),
            "agreement": held_out_agreement(student, t, j), "agreement_before": ag_before,
            "student_score_before": sc_before, "new": new}


def write_table(rows: list[dict], student_params: int, out: Path, cfg: DictConfig) -> None:
    """``results/distill.csv`` and a Markdown table ``results/distill.md``."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "distill.csv").unlink(missing_ok=True)
    log = CsvLog(out / "distill.csv", FIELDS)
    for r in rows:
        log.write(**r)
    log.close()
    total = sum(r["teacher_params"] for r in rows)
    d = cfg.distill
    lines = [f"# Distillation: {len(rows)} heads, loss {getattr(d.loss, 'value', d.loss)} (tau {d.tau}), "
             f"{d.steps} steps, {d.states_per_teacher} states per teacher",
             "", f"Student parameters: {student_params} ({student_params / total:.2f} of the teachers' {total}). "
             f"Scores: mean of {d.test_episodes} greedy test episodes; agreement on {d.agreement_states} "
             "held-out teacher states.", "",
             "| head | map | teacher score | student score | student / teacher | greedy agreement | before growing |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        grown = "" if r["new"] else f"agreement {r['agreement_before']:.3f}, score {r['student_score_before']:.2f}"
        lines.append(f"| {r['head']} | {r['map']} | {r['teacher_score']:.2f} | {r['student_score']:.2f} | "
                     f"{r['score_ratio']:.2f} | {r['agreement']:.3f} | {grown or 'new head'} |")
    (out / "distill.md").write_text("\n".join(lines) + "\n")
