"""Hydra override sweeps (interval, range, choice, tag(log, ...)) as Optuna distributions.

Adapted from Hydra's official optuna sweeper, with the same meaning of every sweep form:
``choice(a, b)`` and ``range(..., shuffle)`` are categorical, ``range(a, b, step)`` an int (or
float with a float bound) distribution with that step, ``interval(a, b)`` a continuous one, with
``tag(log, ...)`` on a log scale. A plain ``key=value`` is a fixed override of every trial.
"""

from __future__ import annotations

from typing import Any

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import IntervalSweep, Override, RangeSweep, Transformer
from optuna.distributions import (
    BaseDistribution,
    CategoricalDistribution,
    FloatDistribution,
    IntDistribution,
)


def _choices(override: Override) -> CategoricalDistribution:
    choices = list(override.sweep_iterator(transformer=Transformer.encode))
    for x in choices:
        if not isinstance(x, (str, int, float, bool, type(None))):
            raise TypeError(f"{override.input_line}: choices must be str, int, float, bool or null")
    return CategoricalDistribution(choices)


def distribution(override: Override) -> BaseDistribution | str:
    """The Optuna distribution of a sweep override, or the value string of a plain override."""
    if not override.is_sweep_override():
        return override.get_value_element_as_str()
    value = override.value()
    if override.is_choice_sweep():
        return _choices(override)
    if override.is_range_sweep():
        assert isinstance(value, RangeSweep)
        if value.shuffle:
            return _choices(override)
        if any(isinstance(v, float) for v in (value.start, value.stop, value.step)):
            step = float(value.step) if value.step else None
            # range's stop is exclusive, Optuna's high inclusive
            return FloatDistribution(float(value.start), float(value.stop) - (step or 0.0), step=step)
        return IntDistribution(int(value.start), int(value.stop) - int(value.step), step=int(value.step))
    if override.is_interval_sweep():
        assert isinstance(value, IntervalSweep)
        log = "log" in value.tags
        if isinstance(value.start, int) and isinstance(value.end, int):
            return IntDistribution(value.start, value.end, log=log)
        return FloatDistribution(float(value.start), float(value.end), log=log)
    raise NotImplementedError(f"{override.input_line} is not supported by the optuna sweeper")


def parse(arguments: list[str]) -> tuple[dict[str, BaseDistribution], list[str]]:
    """Split overrides into the search space (name -> distribution) and fixed override strings.

    Later arguments win over earlier ones for the same key (command line after ``params``).
    """
    space: dict[str, tuple[str, BaseDistribution]] = {}
    fixed: dict[str, str] = {}
    for override in OverridesParser.create().parse_overrides(arguments):
        key = override.get_key_element()
        space.pop(key, None)
        fixed.pop(key, None)
        try:
            value: Any = None if override.is_delete() else distribution(override)
        except ValueError as e:  # Optuna refuses the distribution: name the override
            raise ValueError(f"{override.input_line}: {e}") from e
        assert override.input_line is not None
        if isinstance(value, BaseDistribution):
            # the parameter is named as written, with a +/++ prefix if any, so that it can be set
            space[key] = (override.input_line.split("=", 1)[0].strip(), value)
        else:
            fixed[key] = override.input_line
    return dict(space.values()), list(fixed.values())


def describe(dist: BaseDistribution) -> str:
    """A short, stable text of a distribution: ``float [0.0001, 0.01] log``, ``choice(32, 64)``."""
    if isinstance(dist, CategoricalDistribution):
        return f"choice({', '.join(map(str, dist.choices))})"
    kind = "int" if isinstance(dist, IntDistribution) else "float"
    extra = (" log" if dist.log else "") + (f" step {dist.step}" if dist.step not in (None, 1) else "")
    return f"{kind} [{dist.low}, {dist.high}]{extra}"


def format_value(value: Any) -> str:
    """A sampled value as override text (strings quoted when the grammar would misread them)."""
    if isinstance(value, str):
        try:
            parsed = OverridesParser.create().parse_override(f"k={value}")
            if not parsed.is_sweep_override() and parsed.value() == value:
                return value
        except Exception:
            pass
        return quote(value)
    if value is None:
        return "null"
    return str(value).lower() if isinstance(value, bool) else repr(value)


def quote(text: str) -> str:
    """``text`` as a quoted string of Hydra's override grammar."""
    if "'" not in text:
        return f"'{text}'"
    if '"' not in text:
        return f'"{text}"'
    raise ValueError(f"cannot quote {text!r} for a Hydra override (contains both quote kinds)")
