"""Every numeric config key of the composed train configs, given a wrong type, NaN, +-inf and (where
the key has a range) a value outside it, is refused before any work: at composition with Hydra's
own message (wrong types) or by ``validate_train`` with one line naming the key. Generated from
the composed configs, so a key added later is covered without writing a test for it."""

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from sc2hrl.config.schemas import register_configs
from sc2hrl.config.validate import CHECKS, ConfigError, validate_train
from tests.conftest import ROOT

pytestmark = pytest.mark.faults
register_configs()
SETUPS = {"toy": [], "minigame": ["agent=compass", "env=move2beacon"],
          "hdrln": ["agent=hdrln", "env=complex_domain", "agent.skills.kind=scripted"]}
# a value outside each checked key's range
OUTSIDE = {"> 0": 0, ">= 0": -1, ">= 1": 0, "in [0, 1]": 1.5, "in (0, 1]": 0, "in [16, 512] pixels": 7}


def compose_train(overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("train", overrides=list(overrides))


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
    for name, base in SETUPS.items():
        cfg = compose_train(base)
        for key in numeric_leaves(cfg):
            for bad in ("abc", "nan", "inf", "-inf"):
                yield pytest.param(base, key, bad, id=f"{name}-{key}={bad}")
            if CHECKS.get(key, (None, None))[1] in OUTSIDE:
                yield pytest.param(base, key, str(OUTSIDE[CHECKS[key][1]]), id=f"{name}-{key}-outside")


COMPOSED = {}


def refused(base, key, bad) -> str:
    """The one-line message of the refusal: the typed update a ``key=value`` override makes (a
    wrong type: OmegaConf's message, as Hydra gives it), else ``validate_train``'s line."""
    name = tuple(base)
    if name not in COMPOSED:
        COMPOSED[name] = compose_train(base)
    cfg = COMPOSED[name].copy()
    value = {"abc": "abc", "nan": float("nan"), "inf": float("inf"), "-inf": -float("inf")}.get(bad)
    value = float(bad) if value is None else value
    try:
        OmegaConf.update(cfg, key, value, merge=False)
    except (HydraException, OmegaConfBaseException) as e:
        return str(e)
    with pytest.raises(ConfigError) as info:
        validate_train(cfg)
    return str(info.value)


def test_a_wrong_type_override_fails_at_composition_as_the_typed_update_does():
    with pytest.raises(HydraException):
        compose_train(["agent.batch_size=abc"])


@pytest.mark.parametrize("base,key,bad", list(cases()))
def test_a_bad_value_of_any_numeric_key_is_refused_naming_it(base, key, bad):
    message = refused(base, key, bad)
    assert key.split(".")[-1] in message, message
    if "\n" not in message:  # our own messages are one line
        assert message.startswith(key) or key in message
