"""Test a trained run: rebuild its setup, play greedy episodes per checkpoint, write results."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig
from tqdm.auto import tqdm

from sc2hrl.experiment import checkpoint as ckpt
from sc2hrl.experiment.builders import build_agent, build_env, seed_everything, set_threads
from sc2hrl.experiment.evaluation import evaluate
from sc2hrl.experiment.results import CsvLog, plot_histogram, plot_progression
from sc2hrl.experiment.validate import ConfigError, resolve_device

EVAL_FIELDS = ("checkpoint", "train_episode", "train_step", "test_episode", "return", "length", "score")


def select_checkpoints(run_dir: Path, which: str) -> list[Path]:
    """The checkpoint files ``latest``, ``best``, ``all`` (periodic + latest) or one file name."""
    directory = run_dir / "checkpoints"
    if which == "all":
        paths = [p for _, p in ckpt.periodic(directory)]
        if (directory / ckpt.LATEST).is_file():
            paths.append(directory / ckpt.LATEST)
    else:
        name = {"latest": ckpt.LATEST, "best": ckpt.BEST}.get(which, which)
        paths = [directory / name] if (directory / name).is_file() else []
    if not paths:
        hint = " (best.pt exists only when training ran periodic evaluations)" if which == "best" else ""
        raise ConfigError(f"checkpoint={which}: nothing to evaluate in {directory}{hint}")
    return paths


def evaluate_run(run_dir: Path, train_cfg: DictConfig, cfg: DictConfig, out_dir: Path) -> list[dict]:
    """Evaluate the selected checkpoints of a run; writes CSV and PNGs into ``out_dir`` and
    ``<run>/results``; returns one summary dict per checkpoint."""
    device = resolve_device(cfg.device)
    set_threads(cfg.num_threads)
    seed_everything(cfg.seed)
    make_env = lambda: build_env(train_cfg)  # noqa: E731
    probe = make_env()
    agent = build_agent(train_cfg, probe, device)
    probe.close()
    paths = select_checkpoints(run_dir, cfg.checkpoint)
    results = run_dir / "results"
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "evaluations.csv").unlink(missing_ok=True)  # one evaluation per file, never appended
    log = CsvLog(out_dir / "evaluations.csv", EVAL_FIELDS)
    summaries, last = [], None
    bar = tqdm(total=len(paths) * cfg.episodes, desc="evaluate", unit="ep", dynamic_ncols=True,
               disable=None if cfg.progress is None else not cfg.progress)
    try:
        for path in paths:
            state = ckpt.load(path, map_location=device)
            if any(s["train_step"] == state["agent"]["steps"] for s in summaries):
                bar.update(cfg.episodes)  # latest.pt is the same weights as the last periodic file
                continue
            agent.set_state(state["agent"])
            res = evaluate(agent, make_env, cfg.episodes, cfg.num_envs, seed=cfg.seed,
                           reset_options=dict(cfg.reset_options), progress=bar)
            a = state["agent"]
            for i, (r, n, s) in enumerate(zip(res.returns, res.lengths, res.scores)):
                log.write(checkpoint=path.name, train_episode=a["episodes"], train_step=a["steps"], test_episode=i,
                          **{"return": float(r)}, length=int(n), score=float(s))
            summaries.append({"checkpoint": path.name, "train_episode": a["episodes"], "train_step": a["steps"],
                              "mean": res.mean, "std": res.std, "min": float(res.returns.min()),
                              "max": float(res.returns.max()), "mean_length": float(res.lengths.mean()),
                              "mean_score": float(res.scores.mean())})
            last = res
    finally:
        bar.close()
        log.close()
    title = f"{train_cfg.env.get('id') or train_cfg.env.get('map_name', '')} ({cfg.episodes} test episodes)"
    periodic_rows = sorted(summaries, key=lambda s: s["train_episode"])
    plot_progression([s["train_episode"] for s in periodic_rows], [s["mean"] for s in periodic_rows],
                     [s["std"] for s in periodic_rows], out_dir / "progression.png", title)
    plot_histogram(last.returns, out_dir / "reward_histogram.png", f"{title}, {paths[-1].name}")
    names = ["evaluations.csv", "progression.png", "reward_histogram.png"]
    names += [save_episode_gif(agent, train_cfg, cfg.seed + i, dict(cfg.reset_options), out_dir / f"episode_{i:03d}.gif").name
              for i in range(cfg.gif)]
    results.mkdir(exist_ok=True)
    for name in names:
        (results / name).write_bytes((out_dir / name).read_bytes())
    return summaries


def save_episode_gif(agent, train_cfg: DictConfig, seed: int, reset_options: dict, path: Path,
                     max_frames: int = 600) -> Path:
    """One greedy test episode (the same seed as test episode ``seed``) as an animated GIF."""
    from sc2hrl.engine.render import save_gif

    env = build_env(train_cfg, render_mode="rgb_array")
    try:
        obs, _ = env.reset(seed=seed, options=reset_options or None)
        frames, done = [env.render()], False
        while not done and len(frames) < max_frames:
            obs, _, terminated, truncated, _ = env.step(int(agent.greedy(obs[None])[0]))
            frames.append(env.render())
            done = terminated or truncated
    finally:
        env.close()
    return save_gif([f for f in frames if f is not None], path, fps=8)
