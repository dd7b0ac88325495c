"""Distil trained skills into one multi-head student: ``python distill.py skills=[<run>,<run>]``.

Grow an existing student by new skills: ``python distill.py student=<distill run> skills=[<run>]``.
Each teacher plays its own env to collect states; the student (shared trunk, one head per
teacher) learns with the KL loss at temperature ``distill.tau`` (or NLL, MSE); the run directory
gets ``checkpoints/student.pt``, TensorBoard logs and ``results/distill.md``, a table of each
head's test score against its teacher's. Use the student in the hierarchical agent with
``python train.py agent=hdrln agent.skills.kind=distilled agent.skills.student=<this run>``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

import sc2hrl  # noqa: F401 - applies the pysc2 workarounds before anything imports protobuf
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.config.validate import resolve_device, validate_distill
from sc2hrl.loops.distill import DistillStopped, run_distill
from sc2hrl.runs.checkpoints import CheckpointError
from sc2hrl.runs.run_dir import RunInUse, RunLock, discard_if_untouched
from sc2hrl.wiring.runtime import seed_everything, set_engine_kernel, set_threads

register_configs()


@hydra.main(config_path="conf", config_name="distill", version_base="1.3")
def main(cfg: DictConfig) -> float:
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        RunLock(run_dir).acquire()
    except RunInUse as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    try:
        validate_distill(cfg)
        device = resolve_device(cfg.device)
        set_threads(cfg.num_threads)
        set_engine_kernel(cfg.engine_kernel)
        seed_everything(cfg.seed)
        rows = run_distill(cfg, run_dir, device)
    except DistillStopped as e:  # a polite stop: the student's state is saved, the same command continues
        print(str(e), file=sys.stderr)
        sys.exit(0)
    except (ConfigError, CheckpointError, FileNotFoundError, ValueError) as e:
        discard_if_untouched(run_dir)
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    for r in rows:
        print(f"head {r['head']} {r['map']:>22}: teacher {r['teacher_score']:7.2f}  student {r['student_score']:7.2f}"
              f"  agreement {r['agreement']:.3f}")
    return float(sum(r["score_ratio"] for r in rows) / len(rows))


if __name__ == "__main__":
    main()
