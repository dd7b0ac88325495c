"""Semantic checks of a composed config: one-line errors naming the key.

Types are checked by the schemas at composition; what is checked here are values that parse but
make no sense. The checks are keyed by path and apply wherever the chosen options have that key
(an agent without a replay has no ``replay.capacity`` to check).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import torch
from omegaconf import DictConfig, OmegaConf


class ConfigError(ValueError):
    """A config value that parses but makes no sense; the message names the key."""


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(message)


POSITIVE, NON_NEGATIVE = (lambda v: v > 0, "> 0"), (lambda v: v >= 0, ">= 0")
UNIT = (lambda v: 0.0 <= v <= 1.0, "in [0, 1]")
# key -> (predicate, what it must be); a key absent from the composed config is skipped
CHECKS: dict[str, tuple[Callable, str]] = {
    "optim.lr": POSITIVE,
    "agent.policy.gamma": (lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
    "agent.policy.grad_clip": NON_NEGATIVE,
    "agent.batch_size": POSITIVE,
    "agent.learning_starts": NON_NEGATIVE,
    "agent.train_frequency": POSITIVE,
    "agent.gradient_steps": POSITIVE,
    "agent.target_update_period": POSITIVE,
    "agent.n_step": (lambda v: v >= 1, ">= 1"),
    "agent.supervised_episodes": NON_NEGATIVE,
    "schedule.start": UNIT,
    "schedule.end": UNIT,
    "schedule.decay": POSITIVE,
    "replay.capacity": POSITIVE,
    "train.episodes": POSITIVE,
    "train.max_steps": POSITIVE,
    "train.model_save_period": POSITIVE,
    "train.keep_checkpoints": NON_NEGATIVE,
    "train.log_every_episodes": POSITIVE,
    "eval.every_episodes": NON_NEGATIVE,
    "eval.episodes": POSITIVE,
    "eval.num_envs": POSITIVE,
    "env.num_envs": POSITIVE,
    "num_threads": NON_NEGATIVE,
}


def check_values(cfg: DictConfig, checks: dict[str, tuple[Callable, str]] = CHECKS) -> None:
    """Every key of ``checks`` present in ``cfg`` (and not null) is finite and satisfies its rule."""
    for key, (ok, what) in checks.items():
        value = OmegaConf.select(cfg, key, default=None)
        if value is None or isinstance(value, bool):
            continue
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(f"{key} must be a finite number {what}, got {value}")
        _check(ok(value), f"{key} must be {what}, got {value}")


def validate_train(cfg: DictConfig) -> None:
    """Reject values that make no sense before any work is done."""
    check_values(cfg)
    s, a = cfg.get("schedule"), cfg.agent
    if s is not None:
        _check(s.end <= s.start, f"schedule.end ({s.end}) must not exceed schedule.start ({s.start})")
    replay = cfg.get("replay")
    if replay is not None and "batch_size" in a:
        _check(a.batch_size <= replay.capacity,
               f"agent.batch_size ({a.batch_size}) must not exceed replay.capacity ({replay.capacity})")
    supervised = a.get("supervised_episodes", 0)
    _check(supervised == 0 or cfg.env.get("expert") is not None,
           "agent.supervised_episodes > 0 needs env.expert (a scripted expert for this env)")
    _check(not (cfg.env.get("batched", False) and supervised > 0),
           "agent.supervised_episodes needs env.batched=false (the experts read the facade's info)")
    resolve_device(cfg.device)


def resolve_device(name: str) -> torch.device:
    """``auto`` picks CUDA when present; an unavailable CUDA device is a config error."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        device = torch.device(name)
    except RuntimeError as e:
        raise ConfigError(f"device: unknown device {name!r} (auto, cpu, cuda, cuda:N)") from e
    if device.type == "cuda" and not torch.cuda.is_available():
        raise ConfigError(f"device={name} but CUDA is not available here (use device=auto or cpu)")
    return device
