"""Train an agent: ``python train.py [env=cartpole] [agent=dqn] [key=value ...]``.

Builds env and agent from the composed config (the agent's ``_target_`` tree: network, replay,
schedule, policy module), then runs the training loop into Hydra's run directory. Returns the
sweep objective (mean evaluation return); inside an Optuna sweep the loop's periodic
evaluations go to the trial's pruner.

Every failure is one line on stderr: exit 2 for a config or run-directory problem (nothing is
left behind: a fresh run directory is removed again, a refused resume writes nothing), 3 when
training diverged (latest.pt keeps the last finite state), 130 for a second Ctrl-C. Inside a
sweep the error is raised instead, so the sweeper records the trial as FAIL and goes on.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

import sc2hrl  # noqa: F401 - applies the pysc2 workarounds before anything imports protobuf
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.run_config import check_output_dir, record_resume, resume_argv, resume_config
from sc2hrl.config.store import register_configs
from sc2hrl.config.validate import resolve_device, validate_train
from sc2hrl.loops.train import Trainer
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.runs.run_dir import RunInUse, RunLock, discard_if_untouched
from sc2hrl.sweeps import trial
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_env, build_vector_env
from sc2hrl.wiring.runtime import seed_everything, set_engine_kernel, set_threads

register_configs()
# ValueError: a part that refuses the env (action_space=compass on a toy problem, per-unit control on a
# façade without feature units), raised while the env is built or first reset, before any file is written
SETUP_ERRORS = (ConfigError, ckpt.CheckpointError, FileNotFoundError, MemoryError, RunInUse, ValueError)


def fail(error: BaseException, code: int, run_dir: Path | None = None) -> None:
    """One line and exit ``code`` (a fresh run directory is removed); in a sweep, raise it."""
    if trial.active():
        raise error
    if run_dir is not None:
        discard_if_untouched(run_dir)
    print(f"error: {error}", file=sys.stderr)
    sys.exit(code)


def budget_left(cfg: DictConfig, agent) -> None:
    """A resume must leave something to do: refuse one whose budget the run has spent already."""
    t = cfg.train
    if agent.episodes >= t.episodes or (t.max_steps and agent.steps >= t.max_steps):
        raise ConfigError(f"resume: the run has done {agent.episodes} episodes and {agent.steps} env steps, "
                          f"train.episodes={t.episodes} and train.max_steps={t.max_steps} leave nothing to do; "
                          "raise one of them")


@hydra.main(config_path="conf", config_name="train", version_base="1.3")
def main(cfg: DictConfig) -> float:
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        changes = None
        if cfg.resume:
            run_dir, cfg, changes = resume_config(cfg)
        RunLock(run_dir).acquire()  # held until the process ends (kill -9 included)
        if not cfg.resume and (run_dir / "checkpoints" / ckpt.LATEST).exists():
            raise ConfigError(f"hydra.run.dir: {run_dir} already holds a run; continue it with resume={run_dir} "
                              "or choose a new directory")
        validate_train(cfg)
        device = resolve_device(cfg.device)
        set_threads(cfg.num_threads)
        set_engine_kernel(cfg.engine_kernel)
        seed_everything(cfg.seed)
        env = build_vector_env(cfg)
        agent = build_agent(cfg, env, device)
        trainer = Trainer(agent, env, make_eval_env=lambda: build_env(cfg), cfg=cfg, run_dir=run_dir,
                          on_evaluation=trial.report)
        if cfg.resume:
            trainer.restore(ckpt.load(run_dir / "checkpoints" / ckpt.LATEST, map_location=device))
            budget_left(cfg, agent)
            record_resume(run_dir, changes)
    except RunInUse as e:  # another process trains there: touch nothing
        fail(e, 2)
    except SETUP_ERRORS as e:
        # a fresh run's directory, or the one Hydra made for a resume of no run (no .hydra/ in it)
        made = Path(HydraConfig.get().runtime.output_dir)
        fail(e, 2, made if not cfg.resume or not (made / ".hydra").exists() else None)
    try:
        value = trainer.run()
    except (FloatingPointError, ckpt.CheckpointError) as e:
        fail(e, 3)
    except ValueError as e:  # the env's first reset refused (nothing written yet)
        if trainer.started:
            raise
        made = Path(HydraConfig.get().runtime.output_dir)
        fail(e, 2, made if not cfg.resume or not (made / ".hydra").exists() else None)
    except KeyboardInterrupt as e:  # a second Ctrl-C: stop at once
        if trial.active():
            raise
        print(f"error: interrupted twice: stopped at once after {agent.episodes} episodes; "
              f"checkpoints/latest.pt is the last one written ({e or 'KeyboardInterrupt'})", file=sys.stderr)
        sys.exit(130)
    trial.conclude(trainer.pruned, trainer.stop_signal, agent.episodes, trainer.last_eval)
    return value


if __name__ == "__main__":
    check_output_dir(sys.argv, "resume")  # an output directory that cannot be written: one line, not Hydra's traceback
    sys.argv = resume_argv(sys.argv)  # a resume's keys compose against the run's own config
    main()
