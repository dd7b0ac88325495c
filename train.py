"""Train an agent: ``python train.py [env=cartpole] [agent=dqn] [key=value ...]``.

Builds env and agent from the composed config (the agent's ``_target_`` tree: network, replay,
schedule, policy module), then runs the training loop into Hydra's run directory. Returns the
sweep objective (mean evaluation return); inside an Optuna sweep the loop's periodic
evaluations go to the trial's pruner.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

import sc2hrl  # noqa: F401 - applies the pysc2 workarounds before anything imports protobuf
from sc2hrl.build.agents import build_agent
from sc2hrl.build.envs import build_env, build_vector_env
from sc2hrl.build.runtime import seed_everything, set_threads
from sc2hrl.config.run_config import resume_config
from sc2hrl.config.schemas import register_configs
from sc2hrl.config.validate import ConfigError, resolve_device, validate_train
from sc2hrl.loops.train import Trainer
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.sweeps import trial

register_configs()


@hydra.main(config_path="conf", config_name="train", version_base="1.3")
def main(cfg: DictConfig) -> float:
    try:
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        if cfg.resume:
            run_dir, cfg = resume_config(cfg)
        elif (run_dir / "checkpoints" / ckpt.LATEST).exists():
            raise ConfigError(f"hydra.run.dir: {run_dir} already holds a run; continue it with resume={run_dir} "
                              "or choose a new directory")
        validate_train(cfg)
        device = resolve_device(cfg.device)
        set_threads(cfg.num_threads)
        seed_everything(cfg.seed)
        env = build_vector_env(cfg)
        agent = build_agent(cfg, env, device)
        trainer = Trainer(agent, env, make_eval_env=lambda: build_env(cfg), cfg=cfg, run_dir=run_dir,
                          on_evaluation=trial.report)
        if cfg.resume:
            trainer.restore(ckpt.load(run_dir / "checkpoints" / ckpt.LATEST, map_location=device))
    except (ConfigError, FileNotFoundError, MemoryError) as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    value = trainer.run()
    trial.conclude(trainer.pruned, trainer.stop_signal, agent.episodes, trainer.last_eval)
    return value


if __name__ == "__main__":
    main()
