"""Semantic checks of a composed config: one-line errors naming the key."""

from __future__ import annotations

import torch
from omegaconf import DictConfig


class ConfigError(ValueError):
    """A config value that parses but makes no sense; the message names the key."""


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(message)


def validate_train(cfg: DictConfig) -> None:
    """Reject values that make no sense before any work is done."""
    a, t, e = cfg.agent, cfg.train, cfg.eval
    lr = cfg.optim.get("lr")
    if lr is not None:
        _check(lr > 0, f"optim.lr must be > 0, got {lr}")
    _check(0.0 < a.gamma <= 1.0, f"agent.gamma must be in (0, 1], got {a.gamma}")
    _check(0.0 <= a.eps_end <= 1.0, f"agent.eps_end must be in [0, 1], got {a.eps_end}")
    _check(0.0 <= a.eps_start <= 1.0, f"agent.eps_start must be in [0, 1], got {a.eps_start}")
    _check(a.eps_end <= a.eps_start, f"agent.eps_end ({a.eps_end}) must not exceed agent.eps_start ({a.eps_start})")
    _check(a.eps_decay > 0, f"agent.eps_decay must be > 0, got {a.eps_decay}")
    _check(a.batch_size > 0, f"agent.batch_size must be > 0, got {a.batch_size}")
    _check(a.replay_capacity > 0, f"agent.replay_capacity must be > 0, got {a.replay_capacity}")
    _check(a.batch_size <= a.replay_capacity,
           f"agent.batch_size ({a.batch_size}) must not exceed agent.replay_capacity ({a.replay_capacity})")
    _check(a.learning_starts >= 0, f"agent.learning_starts must be >= 0, got {a.learning_starts}")
    _check(a.train_frequency > 0, f"agent.train_frequency must be > 0, got {a.train_frequency}")
    _check(a.gradient_steps > 0, f"agent.gradient_steps must be > 0, got {a.gradient_steps}")
    _check(a.target_update_period > 0, f"agent.target_update_period must be > 0, got {a.target_update_period}")
    _check(a.grad_clip >= 0, f"agent.grad_clip must be >= 0, got {a.grad_clip}")
    _check(a.n_step >= 1, f"agent.n_step must be >= 1, got {a.n_step}")
    _check(a.supervised_episodes >= 0, f"agent.supervised_episodes must be >= 0, got {a.supervised_episodes}")
    _check(a.supervised_episodes == 0 or cfg.env.get("expert") is not None,
           "agent.supervised_episodes > 0 needs env.expert (a scripted expert for this env)")
    _check(t.episodes > 0, f"train.episodes must be > 0, got {t.episodes}")
    _check(t.max_steps is None or t.max_steps > 0, f"train.max_steps must be > 0 or null, got {t.max_steps}")
    _check(t.model_save_period > 0, f"train.model_save_period must be > 0, got {t.model_save_period}")
    _check(t.keep_checkpoints >= 0, f"train.keep_checkpoints must be >= 0, got {t.keep_checkpoints}")
    _check(e.every_episodes >= 0, f"eval.every_episodes must be >= 0, got {e.every_episodes}")
    _check(e.episodes > 0, f"eval.episodes must be > 0, got {e.episodes}")
    _check(e.num_envs > 0, f"eval.num_envs must be > 0, got {e.num_envs}")
    _check(cfg.env.get("num_envs", 1) >= 1, f"env.num_envs must be >= 1, got {cfg.env.get('num_envs')}")
    _check(not (cfg.env.get("batched", False) and a.supervised_episodes > 0),
           "agent.supervised_episodes needs env.batched=false (the experts read the facade's info)")
    _check(cfg.num_threads >= 0, f"num_threads must be >= 0, got {cfg.num_threads}")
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
