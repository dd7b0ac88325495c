"""Test a trained run: ``python evaluate.py run=<run dir> episodes=1000 checkpoint=latest|best|all``.

Rebuilds the exact setup from ``<run>/.hydra/config.yaml``, plays greedy episodes in testing
mode (no updates) and writes ``evaluations.csv``, ``progression.png`` and
``reward_histogram.png`` into ``<run>/results`` (and into ``<run>/evaluations/<time>/`` with Hydra's
record of the command); it writes nothing anywhere else, and nothing at all when it fails.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

import sc2hrl  # noqa: F401 - applies the pysc2 workarounds before anything imports protobuf
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.run_config import check_output_dir, load_run_config
from sc2hrl.config.store import register_configs
from sc2hrl.config.validate import validate_evaluate
from sc2hrl.loops.evaluation import evaluate_run
from sc2hrl.runs.checkpoints import CheckpointError
from sc2hrl.runs.run_dir import discard_if_untouched

register_configs()


@hydra.main(config_path="conf", config_name="evaluate", version_base="1.3")
def main(cfg: DictConfig) -> float:
    out_dir = Path(HydraConfig.get().runtime.output_dir)  # <run>/evaluations/<time>
    try:
        validate_evaluate(cfg)
        run_dir, train_cfg = load_run_config(cfg.run)
        summaries = evaluate_run(run_dir, train_cfg, cfg, out_dir)
    except KeyboardInterrupt:  # a second Ctrl-C while stopping: what had finished is written already
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    except (ConfigError, CheckpointError, FileNotFoundError, ValueError) as e:
        if out_dir.resolve() != Path.cwd().resolve():
            discard_if_untouched(out_dir, stop_at=Path(str(cfg.run)))
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    for s in summaries:
        print(f"{s['checkpoint']:>16}  episode {s['train_episode']:>6}  return {s['mean']:9.2f} +- {s['std']:7.2f}"
              f"  min {s['min']:8.2f}  max {s['max']:8.2f}")
    return summaries[-1]["mean"] if summaries else float("nan")


if __name__ == "__main__":
    check_output_dir(sys.argv, "run")  # a run directory that cannot be written: one line, not Hydra's traceback
    main()
