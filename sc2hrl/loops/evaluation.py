"""Test a trained run (``evaluate.py``): rebuild its setup, play greedy episodes per checkpoint,
write results and GIFs. The agent is built for acting only: no replay, no optimiser step."""

from __future__ import annotations

import copy
import sys
from pathlib import Path

from omegaconf import DictConfig, open_dict
from tqdm.auto import tqdm

from sc2hrl.agents.base import Actor
from sc2hrl.agents.greedy import TestEpsilon
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.validate import resolve_device
from sc2hrl.engine.render import save_gif
from sc2hrl.loops.interrupt import StopRequest
from sc2hrl.loops.rollout import rollout, rollout_vector
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.runs.results import CsvLog, plot_histogram, plot_progression
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_batched_env, build_env
from sc2hrl.wiring.runtime import seed_everything, set_engine_kernel, set_threads

EVAL_FIELDS = ("checkpoint", "train_episode", "train_step", "test_episode", "return", "length", "score")


def evaluate_run(run_dir: Path, train_cfg: DictConfig, cfg: DictConfig, out_dir: Path) -> list[dict]:
    """Evaluate the selected checkpoints of a run; writes CSV and PNGs into ``out_dir`` and
    ``<run>/results``; returns one summary dict per checkpoint."""
    device = resolve_device(cfg.device)
    set_threads(cfg.num_threads)
    set_engine_kernel(cfg.engine_kernel)
    seed_everything(cfg.seed)
    if cfg.batched and ("map_name" not in train_cfg.env or cfg.reset_options):
        raise ConfigError("batched=true tests embedded minigame runs without reset_options "
                          f"(this run's env: {train_cfg.env.get('map_name') or train_cfg.env.get('id')})")
    for key in ("mask_own_cell", "mask_off_objective"):  # the run's env with this mask set for this test
        if cfg.get(key) is None:
            continue
        if key not in (train_cfg.get("action_space") or {}) or "map_name" not in train_cfg.env:
            raise ConfigError(f"{key}= tests minigame runs with an action_space that has it (grid, screen"
                              f"{', per-unit compass' if key == 'mask_own_cell' else ''}); this run is not one")
        train_cfg = copy.deepcopy(train_cfg)
        with open_dict(train_cfg):
            train_cfg.action_space[key] = bool(cfg[key])
    make_env = lambda: build_env(train_cfg)  # noqa: E731
    paths = ckpt.select(run_dir, cfg.checkpoint)
    probe = make_env()
    agent = build_agent(train_cfg, probe, device, acting_only=True)
    probe.close()
    first = ckpt.load(paths[0], map_location=device)  # a damaged or foreign checkpoint fails before any file
    ckpt.restore_into(agent, first["agent"], paths[0])
    actor = agent
    if cfg.epsilon:  # the same agent acts, a uniform action replaces its own with probability epsilon;
        # an agent that decides above the env's actions (HDRLN: options) takes it at its own decisions
        own = getattr(agent, "with_test_epsilon", None)
        if own is None and not hasattr(probe.action_space, "n"):
            raise ConfigError(f"epsilon= draws a uniform action of a discrete action space; this run's actions are "
                              f"{type(probe.action_space).__name__} (a pysc2 call: a uniform one ignores which "
                              "functions are available). Such an agent tests by sampling its own policy "
                              "(agent.sample_in_eval): leave epsilon=0")
        actor = own(cfg.epsilon, cfg.seed) if own else TestEpsilon(agent, cfg.epsilon, int(probe.action_space.n),
                                                                   seed=cfg.seed)
    results = run_dir / "results"
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "evaluations.csv").unlink(missing_ok=True)  # one evaluation per file, never appended
    log = CsvLog(out_dir / "evaluations.csv", EVAL_FIELDS)
    summaries, last = [], None
    bar = tqdm(total=len(paths) * cfg.episodes, desc="evaluate", unit="ep", dynamic_ncols=True,
               disable=None if cfg.progress is None else not cfg.progress)
    stop = StopRequest()  # Ctrl-C / SIGTERM: keep the finished test episodes, write them, stop
    try:
        stop.__enter__()
        for path in paths:
            if stop.requested:
                break
            state = first if path == paths[0] else ckpt.load(path, map_location=device)
            if any(s["train_step"] == state["agent"]["steps"] for s in summaries):
                bar.update(cfg.episodes)  # latest.pt is the same weights as the last periodic file
                continue
            ckpt.restore_into(agent, state["agent"], path)
            if cfg.batched:  # one world per test episode, all in one batched engine core
                res = rollout_vector(actor, build_batched_env(train_cfg, cfg.episodes), seed=cfg.seed, progress=bar)
            else:
                res = rollout(actor, make_env, cfg.episodes, cfg.num_envs, seed=cfg.seed,
                              reset_options=dict(cfg.reset_options), progress=bar,
                              should_stop=lambda: stop.requested)
            a = state["agent"]
            ids = res.ids if res.ids is not None else range(len(res.returns))
            for i, r, n, s in zip(ids, res.returns, res.lengths, res.scores):
                log.write(checkpoint=path.name, train_episode=a["episodes"], train_step=a["steps"],
                          test_episode=int(i), **{"return": float(r)}, length=int(n), score=float(s))
            if res.interrupted:
                tqdm.write(f"{stop.signal_name}: stopped with {len(res.returns)} of {cfg.episodes} test episodes of "
                           f"{path.name} finished; evaluations.csv holds them", file=sys.stderr)
                if not len(res.returns):
                    break
            summaries.append({"checkpoint": path.name, "train_episode": a["episodes"], "train_step": a["steps"],
                              "mean": res.mean, "std": res.std, "min": float(res.returns.min()),
                              "max": float(res.returns.max()), "mean_length": float(res.lengths.mean()),
                              "mean_score": float(res.scores.mean())})
            last = res
    finally:
        stop.__exit__(None, None, None)
        bar.close()
        log.close()
    names = ["evaluations.csv"]
    if last is not None:
        names += write_plots(summaries, last.returns, train_cfg, cfg, paths[-1].name, out_dir)
    if not stop.requested:
        names += [save_episode_gif(agent, train_cfg, cfg.seed + i, dict(cfg.reset_options),
                                   out_dir / f"episode_{i:03d}.gif").name for i in range(cfg.gif)]
    results.mkdir(exist_ok=True)
    for name in names:
        (results / name).write_bytes((out_dir / name).read_bytes())
    return summaries


def write_plots(summaries: list[dict], last_returns, train_cfg: DictConfig, cfg: DictConfig, last_name: str,
                out_dir: Path) -> list[str]:
    """``progression.png`` (mean +- std per checkpoint) and ``reward_histogram.png`` (the last one)."""
    title = f"{train_cfg.env.get('id') or train_cfg.env.get('map_name', '')} ({cfg.episodes} test episodes)"
    rows = sorted(summaries, key=lambda s: s["train_episode"])
    plot_progression([s["train_episode"] for s in rows], [s["mean"] for s in rows], [s["std"] for s in rows],
                     out_dir / "progression.png", title)
    plot_histogram(last_returns, out_dir / "reward_histogram.png", f"{title}, {last_name}")
    return ["progression.png", "reward_histogram.png"]


def save_episode_gif(actor: Actor, train_cfg: DictConfig, seed: int, reset_options: dict, path: Path,
                     max_frames: int = 600) -> Path:
    """One greedy test episode (the same seed as test episode ``seed``) as an animated GIF,
    played by the same rollout loop as the test episodes."""

    frames: list = []

    def record(slot, env, obs, info, done) -> bool:
        frames.append(env.render())
        return len(frames) >= max_frames

    rollout(actor, lambda: build_env(train_cfg, render_mode="rgb_array"), 1, 1, seed=seed,
            reset_options=reset_options, observer=record)
    return save_gif([f for f in frames if f is not None], path, fps=8)
