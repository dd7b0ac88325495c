"""A tiny Hydra app standing in for train.py in the sweeper tests.

It "trains" for ``steps`` steps, reports a value after each one through ``trial.report`` (like the
training loop's periodic evaluations), writes a results file, and returns the last value. Config
lists of trial numbers make it misbehave on purpose: ``fail_on`` raises, ``nan_on`` returns NaN,
``bad_on`` reports poor values (a pruning target). Ctrl-C is caught like the training loop does
(sc2hrl.loops.interrupt.StopRequest) and handed to ``trial.stop_requested``.
"""

import math
import os
import time
from pathlib import Path

import hydra
import optuna
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from sc2hrl.loops.interrupt import StopRequest
from sc2hrl.sweeps import trial


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> float:
    """Return a smooth function of ``x`` and ``y`` (maximum at x=0.3, y=2)."""
    number = int(os.environ.get(trial.ENV_TRIAL, "-1"))
    out = Path(HydraConfig.get().runtime.output_dir) / "results"
    out.mkdir(parents=True, exist_ok=True)
    value, pruned = 0.0, False
    with StopRequest() as stop:  # like the training loop: Ctrl-C ends the run politely
        (out / "started").touch()
        for step in range(1, cfg.steps + 1):
            if stop.requested:
                break
            time.sleep(cfg.sleep)
            value = _step(cfg, number, step)
            if trial.report(value, step):
                pruned = True
                break
            if number in cfg.fail_on and step == 2:
                raise RuntimeError(f"trial {number} fails on purpose")
    (out / "done.txt").write_text(f"{number} {value} pruned={pruned} stopped={stop.requested} pid={os.getpid()}\n")
    if stop.requested:
        trial.stop_requested(stop.signal_name)
    if pruned:
        raise optuna.TrialPruned()
    return math.nan if number in cfg.nan_on else value


def _step(cfg: DictConfig, number: int, step: int) -> float:
    """The value reported after ``step``."""
    value = -((cfg.x - 0.3) ** 2) - (math.log10(cfg.y / 2.0)) ** 2 - 1.0 / step
    return value - 100.0 if number in cfg.bad_on else value


if __name__ == "__main__":
    main()
