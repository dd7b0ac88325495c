"""Test a trained run: ``python evaluate.py run=<run dir> episodes=1000 checkpoint=latest|best|all``.

Rebuilds the exact setup from ``<run>/.hydra/config.yaml``, plays greedy episodes in testing
mode (no updates) and writes ``evaluations.csv``, ``progression.png`` and
``reward_histogram.png`` into ``<run>/results`` (and into Hydra's own ``outputs/evaluations/...``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

import sc2hrl  # noqa: F401 - applies the pysc2 workarounds before anything imports protobuf
from sc2hrl.config.run_config import load_run_config
from sc2hrl.config.schemas import register_configs
from sc2hrl.config.validate import ConfigError
from sc2hrl.loops.evaluation import evaluate_run

register_configs()


@hydra.main(config_path="conf", config_name="evaluate", version_base="1.3")
def main(cfg: DictConfig) -> float:
    try:
        if cfg.episodes <= 0:
            raise ConfigError(f"episodes must be > 0, got {cfg.episodes}")
        run_dir, train_cfg = load_run_config(cfg.run)
        summaries = evaluate_run(run_dir, train_cfg, cfg, Path(HydraConfig.get().runtime.output_dir))
    except (ConfigError, FileNotFoundError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    for s in summaries:
        print(f"{s['checkpoint']:>16}  episode {s['train_episode']:>6}  return {s['mean']:9.2f} +- {s['std']:7.2f}"
              f"  min {s['min']:8.2f}  max {s['max']:8.2f}")
    return summaries[-1]["mean"]


if __name__ == "__main__":
    main()
