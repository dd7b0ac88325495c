"""The training loop: act, step, observe; log, evaluate and checkpoint on schedule.

Read top to bottom like a CleanRL script; every output goes under the run directory:
``checkpoints/`` (latest.pt, best.pt, ep_000050.pt ...), ``tb/`` (TensorBoard),
``results/`` (episodes.csv, train_evaluations.csv, training.png).
"""

from __future__ import annotations

import math
import sys
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import numpy as np
from omegaconf import DictConfig
from torch.utils.tensorboard import SummaryWriter
from tqdm.auto import tqdm

from sc2hrl.agents.dqn import DQNAgent
from sc2hrl.experiment import checkpoint as ckpt
from sc2hrl.experiment.evaluation import evaluate
from sc2hrl.experiment.interrupt import StopRequest
from sc2hrl.experiment.results import EPISODE_FIELDS, TRAIN_EVAL_FIELDS, CsvLog, plot_training


def _env_rng(env: gym.Env):
    return env.unwrapped.np_random.bit_generator


class Trainer:
    """Trains ``agent`` on ``env``; ``make_eval_env`` builds fresh envs for greedy evaluations."""

    def __init__(self, agent: DQNAgent, env: gym.Env, make_eval_env: Callable[[], gym.Env], cfg: DictConfig,
                 run_dir: Path):
        self.agent, self.env, self.make_eval_env = agent, env, make_eval_env
        self.cfg, self.run_dir = cfg, Path(run_dir)
        self.ckpt_dir = self.run_dir / "checkpoints"
        self.best_eval = -math.inf
        self.last_eval: float | None = None
        self.wall_time = 0.0
        self.recent = deque(maxlen=20)

    # -- checkpoints ---------------------------------------------------------------------
    def state(self) -> dict:
        t = self.cfg.train
        return {"agent": self.agent.get_state(with_replay=t.save_replay), "rng": ckpt.rng_state(),
                "env_rng": _env_rng(self.env).state, "best_eval": self.best_eval, "last_eval": self.last_eval,
                "wall_time": self.wall_time, "recent": list(self.recent)}

    def restore(self, state: dict) -> None:
        self.agent.set_state(state["agent"])
        ckpt.set_rng_state(state["rng"])
        self.best_eval, self.last_eval = state["best_eval"], state["last_eval"]
        self.wall_time = state["wall_time"]
        self.recent.extend(state["recent"])
        self._env_rng_state = state["env_rng"]

    def save(self, periodic: bool) -> None:
        state = self.state()
        ckpt.save_atomic(state, self.ckpt_dir / ckpt.LATEST)
        if periodic:
            ckpt.save_atomic(state, self.ckpt_dir / f"ep_{self.agent.episodes:06d}.pt")
            ckpt.prune(self.ckpt_dir, self.cfg.train.keep_checkpoints)

    # -- the loop ------------------------------------------------------------------------
    def run(self) -> float:
        """Train until ``train.episodes`` or ``train.max_steps``; returns the sweep objective."""
        t, e = self.cfg.train, self.cfg.eval
        agent, env = self.agent.train(), self.env
        episodes_csv = CsvLog(self.run_dir / "results" / "episodes.csv", EPISODE_FIELDS)
        evals_csv = CsvLog(self.run_dir / "results" / "train_evaluations.csv", TRAIN_EVAL_FIELDS)
        tb = SummaryWriter(str(self.run_dir / "tb"))
        max_steps = t.max_steps or sys.maxsize
        seeded = agent.episodes == 0
        if not seeded and getattr(self, "_env_rng_state", None) is not None:
            _env_rng(env).state = self._env_rng_state
        bar = tqdm(total=t.episodes, initial=agent.episodes, desc="train", unit="ep", dynamic_ncols=True,
                   disable=(not sys.stderr.isatty()) if t.progress is None else not t.progress)
        pruned = False
        t0, steps0 = time.perf_counter(), agent.steps
        try:
            with StopRequest() as stop:
                while agent.episodes < t.episodes and agent.steps < max_steps and not stop.requested:
                    ret, score, length, finished = self._episode(seed=self.cfg.seed if seeded else None,
                                                                 stop=stop, max_steps=max_steps)
                    seeded = False
                    if not finished:
                        break
                    agent.end_episode()
                    now = time.perf_counter()
                    self.wall_time += now - t0
                    sps = (agent.steps - steps0) / max(now - t0, 1e-9)
                    t0, steps0 = now, agent.steps
                    self.recent.append(ret)
                    loss, q = agent.pop_stats()
                    if not math.isnan(loss) and not math.isfinite(loss):
                        raise FloatingPointError(f"loss became {loss} at step {agent.steps}; "
                                                 "lower optim.lr or use agent.loss=huber")
                    n, eps = agent.episodes, agent.epsilon(agent.steps)
                    if n % t.log_every_episodes == 0:
                        episodes_csv.write(episode=n, step=agent.steps, **{"return": ret}, length=length,
                                           epsilon=eps, loss=loss, mean_q=q, wall_time=round(self.wall_time, 3),
                                           score=score)
                        for key, value in (("episode/return", ret), ("episode/score", score),
                                           ("episode/length", length), ("train/epsilon", eps),
                                           ("train/loss", loss), ("train/mean_q", q), ("train/steps_per_s", sps)):
                            if not math.isnan(value):
                                tb.add_scalar(key, value, agent.steps)
                    bar.update(1)
                    bar.set_postfix(steps=agent.steps, sps=f"{sps:.0f}", ret=f"{np.mean(self.recent):.1f}",
                                    eps=f"{eps:.3f}", refresh=False)
                    if e.every_episodes and n % e.every_episodes == 0:
                        pruned = self._evaluate(evals_csv, tb)
                    if n % t.model_save_period == 0:
                        self.save(periodic=True)
                    if pruned:
                        break
            if stop.requested:
                tqdm.write(f"{stop.signal_name}: stopping after {agent.episodes} episodes, "
                           f"{agent.steps} steps; checkpoint saved", file=sys.stderr)
        finally:
            bar.close()
            self.save(periodic=False)
            episodes_csv.close()
            evals_csv.close()
            tb.flush()
            tb.close()
            plot_training(self.run_dir)
        if pruned:
            import optuna

            raise optuna.TrialPruned(f"pruned at episode {agent.episodes} (eval {self.last_eval:.3f})")
        return self.objective()

    def objective(self) -> float:
        """Last periodic evaluation's mean return, else the mean of the last 20 episode returns."""
        if self.last_eval is not None:
            return float(self.last_eval)
        return float(np.mean(self.recent)) if self.recent else float("nan")

    def _episode(self, seed, stop: StopRequest, max_steps: int) -> tuple[float, float, int, bool]:
        """One learning episode; returns (return, score, length, finished)."""
        agent, env = self.agent, self.env
        obs, info = env.reset(seed=seed)
        ret = score = 0.0
        length = 0
        while True:
            action = agent.act(obs, info)
            next_obs, reward, terminated, truncated, info = env.step(action)
            agent.observe(obs, action, reward, next_obs, terminated)
            ret += float(reward)
            score += float(info.get("score", reward))
            length += 1
            obs = next_obs
            if terminated or truncated:
                return ret, score, length, True
            if stop.requested or agent.steps >= max_steps:
                return ret, score, length, False

    def _evaluate(self, evals_csv: CsvLog, tb: SummaryWriter) -> bool:
        """Greedy evaluation; saves best.pt on improvement; reports to a sweep trial. True: prune."""
        from sc2hrl.experiment import trial

        e, agent = self.cfg.eval, self.agent
        res = evaluate(agent, self.make_eval_env, e.episodes, e.num_envs, seed=self.cfg.seed + 10_000,
                       reset_options=dict(e.reset_options))
        self.last_eval = res.mean
        evals_csv.write(episode=agent.episodes, step=agent.steps, mean_return=res.mean, std_return=res.std,
                        mean_score=float(res.scores.mean()))
        tb.add_scalar("eval/mean_return", res.mean, agent.steps)
        tb.add_scalar("eval/mean_score", float(res.scores.mean()), agent.steps)
        if res.mean > self.best_eval:
            self.best_eval = res.mean
            ckpt.save_atomic(self.state(), self.ckpt_dir / ckpt.BEST)
        return trial.report(res.mean, agent.episodes)
