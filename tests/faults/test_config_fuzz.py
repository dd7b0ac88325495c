"""Every numeric config key of the composed train configs, given a wrong type, NaN, +-inf and (where
the key has a range) a value outside it, is refused before any work: at composition with Hydra's
own message (wrong types) or by ``validate_train`` with one line naming the key. Generated from
the composed configs, so a key added later is covered without writing a test for it."""

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from sc2hrl.config.store import register_configs
from sc2hrl.config.validate import (
    CHECKS,
    DISTILL_CHECKS,
    EVALUATE_CHECKS,
    ConfigError,
    validate_distill,
    validate_evaluate,
    validate_train,
)
from tests.conftest import ROOT

pytestmark = pytest.mark.faults
register_configs()
# (config name, overrides, validator, range checks) per setup
SETUPS = {"toy": ("train", [], validate_train, CHECKS),
          "minigame": ("train", ["agent=compass", "env=move2beacon"], validate_train, CHECKS),
          "hdrln": ("train", ["agent=hdrln", "env=complex_domain", "agent.skills.kind=scripted"], validate_train, CHECKS),
          "ppo": ("train", ["agent=ppo"], validate_train, CHECKS),
          "evaluate": ("evaluate", ["run=some/run"], validate_evaluate, EVALUATE_CHECKS),
          "distill": ("distill", ["skills=[some/run]"], validate_distill, DISTILL_CHECKS)}
# a value outside each checked key's range
OUTSIDE = {"> 0": 0, ">= 0": -1, ">= 1": 0, "in [0, 1]": 1.5, "in (0, 1]": 0, "in [16, 512] pixels": 7}


def compose_cfg(name, overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose(name, overrides=list(overrides))


def numeric_leaves(cfg, prefix=""):
    for key in cfg:
        node = cfg._get_node(key)
        if OmegaConf.is_dict(node):
            yield from numeric_leaves(node, f"{prefix}{key}.")
        elif not OmegaConf.is_config(node):
            value = node._value()
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                yield f"{prefix}{key}"


def cases():
    for name, (config, base, _, checks) in SETUPS.items():
        cfg = compose_cfg(config, base)
        for key in numeric_leaves(cfg):
            for bad in ("abc", "nan", "inf", "-inf"):
                yield pytest.param(name, key, bad, id=f"{name}-{key}={bad}")
            if checks.get(key, (None, None))[1] in OUTSIDE:
                yield pytest.param(name, key, str(OUTSIDE[checks[key][1]]), id=f"{name}-{key}-outside")


COMPOSED = {}


def refused(name, key, bad) -> str:
    """The one-line message of the refusal: the typed update a ``key=value`` override makes (a
    wrong type: OmegaConf's message, as Hydra gives it), else the validator's line."""
    config, base, validate, _ = SETUPS[name]
    if name not in COMPOSED:
        COMPOSED[name] = compose_cfg(config, base)
    cfg = COMPOSED[name].copy()
    value = {"abc": "abc", "nan": float("nan"), "inf": float("inf"), "-inf": -float("inf")}.get(bad)
    value = float(bad) if value is None else value
    try:
        OmegaConf.update(cfg, key, value, merge=False)
    except (HydraException, OmegaConfBaseException) as e:
        return str(e)
    with pytest.raises(ConfigError) as info:
        validate(cfg)
    return str(info.value)


@pytest.mark.parametrize("config,override", [("train", "agent.batch_size=abc"), ("evaluate", "episodes=abc"),
                                             ("distill", "distill.steps=abc")])
def test_a_wrong_type_override_fails_at_composition_as_the_typed_update_does(config, override):
    base = {"train": [], "evaluate": ["run=r"], "distill": ["skills=[r]"]}[config]
    with pytest.raises(HydraException):
        compose_cfg(config, [*base, override])


@pytest.mark.parametrize("name,key,bad", list(cases()))
def test_a_bad_value_of_any_numeric_key_is_refused_naming_it(name, key, bad):
    message = refused(name, key, bad)
    assert key.split(".")[-1] in message, message
    if "\n" not in message:  # our own messages are one line
        assert message.startswith(key) or key in message
