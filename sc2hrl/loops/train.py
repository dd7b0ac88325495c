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
from tensorboard.compat.proto.summary_pb2 import Summary
from torch.utils.tensorboard import SummaryWriter
from tqdm.auto import tqdm

from sc2hrl.agents.base import Agent
from sc2hrl.loops.interrupt import StopRequest
from sc2hrl.loops.rollout import rollout, split_infos
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.runs.results import EPISODE_FIELDS, TRAIN_EVAL_FIELDS, CsvLog, cut_rows, plot_training

# on_evaluation(mean_return, episode) -> True to stop the run (a sweep's pruner; see sc2hrl.sweeps.trial)
EvaluationCallback = Callable[[float, int], bool]


def _env_rng_states(envs: gym.vector.VectorEnv) -> list | None:
    """The rng state of each sub-env (None for vector envs that do not expose their envs)."""
    subs = getattr(envs, "envs", None)
    return None if subs is None else [e.unwrapped.np_random.bit_generator.state for e in subs]


def _set_env_rng_states(envs: gym.vector.VectorEnv, states: list | None) -> None:
    for env, state in zip(getattr(envs, "envs", []), states or []):
        env.unwrapped.np_random.bit_generator.state = state


def add_scalars(tb: SummaryWriter, scalars: dict[str, float], step: int) -> None:
    """``tb.add_scalar`` of each value, as one event: one protobuf serialisation instead of one per
    value (the pure-Python protobuf that pysc2 needs, see ``pysc2_compat``, makes each one slow)."""
    if scalars:
        summary = Summary(value=[Summary.Value(tag=k, simple_value=float(v)) for k, v in scalars.items()])
        tb._get_file_writer().add_summary(summary, step)


class Trainer:
    """Trains ``agent`` on the vector env ``env`` (autoreset disabled: the loop resets each
    finished env itself, after its bookkeeping); ``make_eval_env`` builds fresh single envs
    for greedy evaluations; ``on_evaluation`` hears each periodic evaluation and may stop the
    run (``pruned``)."""

    def __init__(self, agent: Agent, env: gym.vector.VectorEnv, make_eval_env: Callable[[], gym.Env],
                 cfg: DictConfig, run_dir: Path, on_evaluation: EvaluationCallback | None = None):
        self.agent, self.env, self.make_eval_env = agent, env, make_eval_env
        self.on_evaluation = on_evaluation
        self.cfg, self.run_dir = cfg, Path(run_dir)
        self.ckpt_dir = self.run_dir / "checkpoints"
        self.best_eval = -math.inf
        self.last_eval: float | None = None
        self.eval_mark: int | None = None  # env steps up to which eval.every_steps periods are evaluated
        self.wall_time = 0.0
        self.recent = deque(maxlen=20)
        self.env_rng_state: list | None = None  # restored sub-env rng states, applied when the run starts
        self.pruned, self.stop_signal, self.solved = False, "", False
        self._stop: StopRequest | None = None  # the running loop's stop request
        self.started = False  # the env's first reset succeeded

    # -- checkpoints ---------------------------------------------------------------------
    def state(self) -> dict:
        t = self.cfg.train
        return {"agent": self.agent.get_state(with_replay=t.save_replay), "rng": ckpt.rng_state(),
                "env_rng": _env_rng_states(self.env), "best_eval": self.best_eval, "last_eval": self.last_eval,
                "wall_time": self.wall_time, "recent": list(self.recent), "eval_mark": self.eval_mark}

    def restore(self, state: dict) -> None:
        """Continue from a checkpoint dict; the results files are cut back to its episode count
        (rows written after it, by a run killed before its next checkpoint, would repeat)."""
        ckpt.restore_into(self.agent, state["agent"], "checkpoints/latest.pt")
        for leftover in [*self.ckpt_dir.glob("*.tmp"), *(self.run_dir / "results").glob("*.tmp")]:
            leftover.unlink()  # a write cut short by a kill: the file it was to replace is intact
        for name in ("episodes.csv", "train_evaluations.csv"):
            cut_rows(self.run_dir / "results" / name, "episode", self.agent.episodes)
        ckpt.set_rng_state(state["rng"])
        self.best_eval, self.last_eval = state["best_eval"], state["last_eval"]
        self.eval_mark = state.get("eval_mark")  # None (a checkpoint before eval.every_steps): no catch-up
        self.wall_time = state["wall_time"]
        self.recent.extend(state["recent"])
        self.env_rng_state = state["env_rng"]

    def save(self, periodic: bool) -> None:
        state = self.state()
        ckpt.save_atomic(state, self.ckpt_dir / ckpt.LATEST)
        if periodic:
            ckpt.save_atomic(state, self.ckpt_dir / f"ep_{self.agent.episodes:06d}.pt")
            ckpt.prune(self.ckpt_dir, self.cfg.train.keep_checkpoints)

    # -- the loop ------------------------------------------------------------------------
    def run(self) -> float:
        """Train until ``train.episodes`` or ``train.max_steps`` (or a stop signal, or
        ``on_evaluation`` saying stop: then ``pruned``); returns the sweep objective."""
        t = self.cfg.train
        agent, env = self.agent.train(), self.env
        fresh = agent.episodes == 0 and agent.steps == 0
        if not fresh:
            _set_env_rng_states(env, self.env_rng_state)
        # the first reset before any file is written: an env that cannot start (a missing part, the game
        # not installed) leaves the run directory as Hydra made it
        first = env.reset(seed=self.cfg.seed if fresh else None)
        self.started = True
        episodes_csv = CsvLog(self.run_dir / "results" / "episodes.csv", EPISODE_FIELDS)
        evals_csv = CsvLog(self.run_dir / "results" / "train_evaluations.csv", TRAIN_EVAL_FIELDS)
        tb = SummaryWriter(str(self.run_dir / "tb"))
        max_steps = t.max_steps or sys.maxsize
        bar = tqdm(total=t.episodes, initial=agent.episodes, desc="train", unit="ep", dynamic_ncols=True,
                   disable=(not sys.stderr.isatty()) if t.progress is None else not t.progress)
        self.pruned, self.stop_signal, self.solved = False, "", False
        self._t0, self._steps0 = time.perf_counter(), agent.steps
        diverged = False
        try:
            with StopRequest() as stop:
                self._collect(stop, max_steps, first, bar=bar, episodes_csv=episodes_csv, evals_csv=evals_csv, tb=tb)
            if stop.requested:
                self.stop_signal = stop.signal_name
                tqdm.write(f"{stop.signal_name}: stopping after {agent.episodes} episodes, "
                           f"{agent.steps} steps; checkpoint saved", file=sys.stderr)
        except FloatingPointError:
            diverged = True  # latest.pt keeps the last finite state: nothing diverged is saved
            raise
        finally:
            bar.close()
            if not diverged:
                self.save(periodic=False)
            episodes_csv.close()
            evals_csv.close()
            tb.flush()
            tb.close()
            plot_training(self.run_dir)
        return self.objective()

    def _collect(self, stop: StopRequest, max_steps: int, first, bar, episodes_csv, evals_csv, tb) -> None:
        """Step all envs together until a budget is spent, a stop is requested or the trial is pruned."""
        agent, env, t = self.agent, self.env, self.cfg.train
        self._stop = stop  # a periodic evaluation ends early on it too
        n, episodes = env.num_envs, int(t.episodes)  # plain ints: OmegaConf lookups are slow in a hot loop
        # the per-episode periods (log, evaluate, save), read once
        self._periods = (int(t.log_every_episodes), int(self.cfg.eval.every_episodes or 0), int(t.model_save_period))
        self._eval_steps = int(self.cfg.eval.get("every_steps", 0) or 0)
        if self._eval_steps and self.eval_mark is None:  # a fresh run, or a resume of a run without it
            self.eval_mark = agent.steps // self._eval_steps * self._eval_steps
        obs, infos = first  # the reset run() made
        env_infos = split_infos(infos, n)  # per env: its latest step's (or reset's) info
        ep_ret, ep_score, ep_len = np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int64)

        def done() -> bool:
            return (agent.episodes >= episodes or agent.steps >= max_steps or stop.requested or self.pruned
                    or self.solved)

        while not done():
            want = agent.needs_infos  # split infos only for agents that read them
            actions = agent.act_batch(obs, env_infos if want else None)
            next_obs, rewards, terminated, truncated, infos = env.step(actions)
            env_infos = split_infos(infos, n) if want else None
            agent.observe_batch(obs, actions, rewards, next_obs, terminated, truncated)
            scores = infos.get("score", rewards)
            if "_score" in infos:
                scores = np.where(infos["_score"], scores, rewards)
            ep_ret += rewards
            ep_score += scores
            ep_len += 1
            finished = np.logical_or(terminated, truncated)
            if finished.any():  # (one test per step; the index list only where an episode ended)
                for i in np.flatnonzero(finished):
                    if agent.episodes >= episodes or self.pruned or self.solved:
                        break
                    self._finish_episode(float(ep_ret[i]), float(ep_score[i]), int(ep_len[i]), bar,
                                         episodes_csv, evals_csv, tb)
                ep_ret[finished], ep_score[finished], ep_len[finished] = 0.0, 0.0, 0
                if done():
                    break
                obs, infos = env.reset(options={"reset_mask": finished})
                if env_infos is not None:  # a masked reset reports only the envs it reset
                    for i, info in enumerate(split_infos(infos, n)):
                        if finished[i]:
                            env_infos[i] = info
            else:
                obs = next_obs

    def _finish_episode(self, ret: float, score: float, length: int, bar, episodes_csv, evals_csv, tb) -> None:
        """Count, log, evaluate and checkpoint after one finished learning episode."""
        agent = self.agent
        log_every, eval_every, save_every = self._periods
        agent.end_episode()
        now = time.perf_counter()
        self.wall_time += now - self._t0
        sps = (agent.steps - self._steps0) / max(now - self._t0, 1e-9)
        self._t0, self._steps0 = now, agent.steps
        self.recent.append(ret)
        stats = agent.pop_stats()  # train/loss, train/epsilon, options/... (agent-specific)
        nan = float("nan")
        loss, q, eps = stats.get("train/loss", nan), stats.get("train/mean_q", nan), stats.get("train/epsilon", nan)
        if not math.isnan(loss) and not math.isfinite(loss):
            raise FloatingPointError(f"loss became {loss} at step {agent.steps}; "
                                     "lower optim.lr or use agent.policy.loss=huber")
        n = agent.episodes
        if n % log_every == 0:
            episodes_csv.write(episode=n, step=agent.steps, **{"return": ret}, length=length, epsilon=eps,
                               loss=loss, mean_q=q, wall_time=round(self.wall_time, 3), score=score)
            scalars = {"episode/return": ret, "episode/score": score, "episode/length": length,
                       "train/steps_per_s": sps, **stats}
            add_scalars(tb, {k: v for k, v in scalars.items() if not math.isnan(v)}, agent.steps)
        bar.update(1)
        bar.set_postfix(steps=agent.steps, sps=f"{sps:.0f}", ret=f"{np.mean(self.recent):.1f}", eps=f"{eps:.3f}",
                        refresh=False)
        # by episodes, or at the first episode end past each env-step period (one evaluation where both fall)
        # (the mark in env steps, so that a resume with another period goes on from the same point)
        by_steps = bool(self._eval_steps) and agent.steps // self._eval_steps > self.eval_mark // self._eval_steps
        if by_steps:
            self.eval_mark = agent.steps // self._eval_steps * self._eval_steps
        if (eval_every and n % eval_every == 0) or by_steps:
            self.pruned = self._evaluate(evals_csv, tb)
        if n % save_every == 0:
            self.save(periodic=True)

    def objective(self) -> float:
        """Last periodic evaluation's mean return, else the mean of the last 20 episode returns."""
        if self.last_eval is not None:
            return float(self.last_eval)
        return float(np.mean(self.recent)) if self.recent else float("nan")

    def _evaluate(self, evals_csv: CsvLog, tb: SummaryWriter) -> bool:
        """Greedy evaluation; saves best.pt on improvement; tells ``on_evaluation``. True: stop (prune)."""
        e, agent = self.cfg.eval, self.agent
        stop = self._stop
        res = rollout(agent, self.make_eval_env, e.episodes, e.num_envs, seed=self.cfg.seed + 10_000,
                      reset_options=dict(e.reset_options), should_stop=lambda: stop is not None and stop.requested)
        if res.interrupted:  # a stop signal: the run ends now with its checkpoint, the evaluation is dropped
            tqdm.write(f"{stop.signal_name} during the evaluation at episode {agent.episodes}: it is dropped "
                       f"({len(res.returns)} of {e.episodes} episodes had finished)", file=sys.stderr)
            return False
        self.last_eval = res.mean
        evals_csv.write(episode=agent.episodes, step=agent.steps, mean_return=res.mean, std_return=res.std,
                        mean_score=float(res.scores.mean()))
        tb.add_scalar("eval/mean_return", res.mean, agent.steps)
        tb.add_scalar("eval/mean_score", float(res.scores.mean()), agent.steps)
        if res.mean > self.best_eval:
            self.best_eval = res.mean
            ckpt.save_atomic(self.state(), self.ckpt_dir / ckpt.BEST)
        if e.stop_above is not None and res.mean >= e.stop_above:
            self.solved = True
            tqdm.write(f"evaluation mean {res.mean:.2f} >= eval.stop_above={e.stop_above}: stopping", file=sys.stderr)
        return bool(self.on_evaluation and self.on_evaluation(res.mean, agent.episodes))
