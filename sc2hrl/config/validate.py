"""Semantic checks of a composed config: one-line errors naming the key.

Types are checked by the schemas at composition; what is checked here are values that parse but
make no sense. The checks are keyed by path and apply wherever the chosen options have that key
(an agent without a replay has no ``replay.capacity`` to check).
"""

from __future__ import annotations

import inspect
import math
import types
import typing
from collections.abc import Callable, Sequence
from pathlib import Path

import torch
from hydra.utils import get_method
from omegaconf import DictConfig, OmegaConf

from sc2hrl.config.distill_schema import DistillConfig
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.schemas import EvaluateConfig, TrainConfig


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise ConfigError(message)


POSITIVE, NON_NEGATIVE = (lambda v: v > 0, "> 0"), (lambda v: v >= 0, ">= 0")
UNIT = (lambda v: 0.0 <= v <= 1.0, "in [0, 1]")
NON_EMPTY = (lambda v: not OmegaConf.is_list(v) or len(v) > 0, "a non-empty list")  # SmallConv.hidden is one int
SCREEN = (lambda v: 16 <= v <= 512, "in [16, 512] pixels")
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
    "agent.pretrain_steps": NON_NEGATIVE,
    "agent.rollout_steps": POSITIVE,
    "agent.epochs": POSITIVE,
    "agent.minibatches": POSITIVE,
    "agent.gamma": (lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
    "agent.gae_lambda": UNIT,
    "agent.clip": POSITIVE,
    "agent.value_coef": NON_NEGATIVE,
    "agent.entropy_coef": NON_NEGATIVE,
    "agent.max_grad_norm": NON_NEGATIVE,
    "agent.anneal_steps": POSITIVE,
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
    "eval.every_steps": NON_NEGATIVE,
    "eval.episodes": POSITIVE,
    "eval.num_envs": POSITIVE,
    "env.num_envs": POSITIVE,
    "env.screen_size": SCREEN,
    "env.minimap_size": SCREEN,
    "env.step_mul": POSITIVE,
    "env.select_step_mul": POSITIVE,
    "env.game_steps_per_episode": POSITIVE,
    "env.max_episode_steps": POSITIVE,
    "env.observation.height": POSITIVE,
    "env.observation.width": POSITIVE,
    "env.observation.span": POSITIVE,
    "action_space.length": POSITIVE,
    "action_space.rows": POSITIVE,
    "action_space.cols": POSITIVE,
    "network.input_scale": POSITIVE,
    "network.hidden": NON_EMPTY,
    "network.channels": NON_EMPTY,
    "network.kernels": NON_EMPTY,
    "num_threads": NON_NEGATIVE,
}
EVALUATE_CHECKS: dict[str, tuple[Callable, str]] = {
    "episodes": POSITIVE, "num_envs": POSITIVE, "gif": NON_NEGATIVE, "num_threads": NON_NEGATIVE}
DISTILL_CHECKS: dict[str, tuple[Callable, str]] = {
    "optim.lr": POSITIVE, "distill.tau": POSITIVE, "distill.states_per_teacher": POSITIVE,
    "distill.collect_epsilon": UNIT, "distill.steps": POSITIVE, "distill.batch_size": POSITIVE, "distill.switch_every": POSITIVE, "distill.save_every": POSITIVE,
    "distill.test_episodes": POSITIVE, "distill.agreement_states": POSITIVE, "num_threads": NON_NEGATIVE,
    "network.channels": NON_EMPTY, "network.kernels": NON_EMPTY, "network.hidden": NON_EMPTY}


def check_known(cfg: DictConfig, schema: type) -> None:
    """Every top-level key is a field of ``schema``: a ``+key=value`` override that adds a key
    nothing reads is an error, not silence."""
    unknown = sorted(set(cfg) - set(schema.__dataclass_fields__) - {"hydra"})
    if unknown:
        raise ConfigError(f"{unknown[0]}: no such key (a '+' override added it, but nothing reads it)")


def check_finite(cfg: DictConfig, prefix: str = "") -> None:
    """No number anywhere in the config is NaN or infinite (no key means anything by them)."""
    for key in cfg:
        if key == "hydra":
            continue
        node = cfg._get_node(key)
        if OmegaConf.is_config(node):
            if OmegaConf.is_dict(node):
                check_finite(node, f"{prefix}{key}.")
            continue
        value = node._value()
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(f"{prefix}{key} must be a finite number, got {value}")


# the groups whose options are plain _target_ nodes (no schema): their values are checked against
# the target's signature (Hydra checks only the names)
SIGNATURE_CHECKED = ("network", "action_space", "reward", "env.observation")


def _accepts(hint, value) -> bool:
    """Whether ``value`` (a config leaf) fits the annotation ``hint``; unknown hints accept."""
    if hint in (inspect.Parameter.empty, typing.Any):
        return True
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_accepts(h, value) for h in typing.get_args(hint))
    if hint is type(None):
        return value is None
    if hint is bool:
        return isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if hint is str:
        return isinstance(value, str)
    if origin in (list, tuple, Sequence, typing.Sequence) or hint in (list, tuple):
        args = typing.get_args(hint)
        if isinstance(value, str) or not OmegaConf.is_list(value) and not isinstance(value, (list, tuple)):
            return False
        return not args or all(_accepts(args[0], v) for v in value)
    return True


def check_signature_types(cfg: DictConfig, keys: Sequence[str] = SIGNATURE_CHECKED) -> None:
    """Each value of these ``_target_`` nodes fits its constructor parameter's annotation."""

    for key in keys:
        node = OmegaConf.select(cfg, key, default=None)
        if not OmegaConf.is_dict(node) or "_target_" not in node:
            continue
        try:
            target = get_method(node._target_)
            hints = typing.get_type_hints(target.__init__ if inspect.isclass(target) else target)
        except Exception:  # an unimportable target fails at instantiation with its own message
            continue
        for name in node:
            if name.startswith("_") or name not in hints or OmegaConf.is_interpolation(node, name):
                continue
            value = node[name]
            if not _accepts(hints[name], value):
                shown = list(value) if OmegaConf.is_list(value) else value
                raise ConfigError(f"{key}.{name} must be {_describe(hints[name])}, got {shown!r}")


def _describe(hint) -> str:
    return getattr(hint, "__name__", None) or str(hint).replace("typing.", "").replace("collections.abc.", "")


def check_values(cfg: DictConfig, checks: dict[str, tuple[Callable, str]] = CHECKS) -> None:
    """No number is NaN or infinite; every key of ``checks`` present in ``cfg`` (and not null)
    satisfies its rule."""
    check_finite(cfg)
    for key, (ok, what) in checks.items():
        value = OmegaConf.select(cfg, key, default=None)
        if value is None or isinstance(value, bool):
            continue
        if OmegaConf.is_list(value):
            _check(ok(value), f"{key} must be {what}, got {list(value)}")
            continue
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(f"{key} must be a finite number {what}, got {value}")
        _check(ok(value), f"{key} must be {what}, got {value}")


def validate_evaluate(cfg: DictConfig) -> None:
    """``evaluate.py``'s values."""

    check_known(cfg, EvaluateConfig)
    check_values(cfg, EVALUATE_CHECKS)
    resolve_device(cfg.device)


def validate_distill(cfg: DictConfig) -> None:
    """``distill.py``'s values."""

    check_known(cfg, DistillConfig)
    check_values(cfg, DISTILL_CHECKS)
    skills = [str(Path(str(s)).expanduser().resolve()) for s in (cfg.get("skills") or [])]
    twice = sorted({s for s in skills if skills.count(s) > 1})
    _check(not twice, f"skills: {', '.join(twice)} named twice (one head per teacher)")
    resolve_device(cfg.device)


def validate_train(cfg: DictConfig) -> None:
    """Reject values that make no sense before any work is done."""

    check_known(cfg, TrainConfig)
    check_signature_types(cfg)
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
    _check(a.get("pretrain_steps", 0) == 0 or supervised > 0,
           "agent.pretrain_steps > 0 needs agent.supervised_episodes > 0 (the demonstrations it trains on)")
    margin = OmegaConf.select(a, "policy.margin", default=0) or 0
    _check(margin == 0 or supervised > 0,
           "agent.policy.margin > 0 needs agent.supervised_episodes > 0 (the demonstrations it imitates)")
    n_envs = cfg.env.get("num_envs", 1)
    _check(n_envs <= MAX_ENVS or (cfg.env.get("batched", False) and n_envs <= MAX_WORLDS),
           f"env.num_envs={n_envs}: at most {MAX_ENVS} envs (each its own object, built one by one"
           f"{'' if cfg.env.get('batched', False) else '; env.batched=true holds up to ' + str(MAX_WORLDS) + ' worlds'})"
           if not cfg.env.get("batched", False) else
           f"env.num_envs={n_envs}: at most {MAX_WORLDS} worlds in one batched core")
    _check(not (cfg.train.save_replay and cfg.env.get("num_envs", 1) > 1),
           "train.save_replay=true needs env.num_envs=1: an exact resume would need every env's "
           "unfinished episode, and the other envs' are not in the checkpoint")
    resolve_device(cfg.device)


MAX_ENVS = 1024  # vector envs of separate env objects: more takes minutes to build and cannot be stopped meanwhile
MAX_WORLDS = 16384  # worlds of one batched engine core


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
