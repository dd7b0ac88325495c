"""What a sweep leaves in its sweep dir: best parameters, trials table, plots, TensorBoard HParams.

- ``optimization_results.yaml``: study, storage, trial counts by state, best parameters and value;
- ``trials.csv``: one row per trial (number, state, value, params_*, user_attrs_*, durations);
- ``plots/*.png``: optimization history, parameter importances, contour of the first two params;
- ``tb/trial_<n>/``: HParams of every finished trial (TensorBoard's HPARAMS tab).
"""

from __future__ import annotations

import logging
import re
import warnings
from collections import Counter
from pathlib import Path
from typing import Any

import optuna
from omegaconf import OmegaConf
from optuna.trial import TrialState
from torch.utils.tensorboard import SummaryWriter

from sc2hrl.runs.results import pyplot

log = logging.getLogger(__name__)


def _redact(url: str) -> str:
    """The storage URL without a password."""
    return re.sub(r"://([^:/@]+):[^@]*@", r"://\1:***@", url)


def write(study: optuna.Study, sweep_dir: str, url: str, plots: bool = True) -> None:
    """Write the results files of ``study`` (all its trials, from every process) into ``sweep_dir``."""
    out = Path(sweep_dir)
    trials = study.get_trials(deepcopy=False)
    counts = Counter(t.state.name for t in trials)
    complete = [t for t in trials if t.state == TrialState.COMPLETE]
    best = study.best_trial if complete else None
    summary = {
        "name": "optuna",
        "study_name": study.study_name,
        "storage": _redact(url),
        "direction": study.direction.name.lower(),
        "n_trials": dict(counts),
        "best_trial": best.number if best else None,
        "best_value": best.value if best else None,
        "best_params": dict(best.params) if best else {},
    }
    OmegaConf.save(OmegaConf.create(summary), out / "optimization_results.yaml")
    if trials:
        study.trials_dataframe().to_csv(out / "trials.csv", index=False)
    if best:
        log.info("Best trial %d: value %s, params %s", best.number, best.value, best.params)
    if plots:
        try:
            _plots(study, complete, out / "plots")
        except Exception as e:  # plots are a convenience: never lose the results for them
            log.warning("Could not draw the study's plots: %s", e)


def _plots(study: optuna.Study, complete: list, out: Path) -> None:
    plt = pyplot()
    from optuna.visualization import matplotlib as vis  # it imports pyplot: after the backend is chosen

    if not complete:
        return
    out.mkdir(parents=True, exist_ok=True)
    names = list(dict.fromkeys(k for t in complete for k in t.params))  # search-space order
    figures: dict[str, Any] = {"optimization_history": lambda: vis.plot_optimization_history(study)}
    if len(complete) >= 2 and names:
        figures["param_importances"] = lambda: vis.plot_param_importances(study)
    if len(complete) >= 2 and len(names) >= 2:
        figures["contour"] = lambda: vis.plot_contour(study, params=names[:2])
    for name, draw in figures.items():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                axes = draw()
            fig = getattr(axes, "figure", None) or axes.flat[0].figure
            fig.savefig(out / f"{name}.png", dpi=100, bbox_inches="tight")
            plt.close(fig)
        except Exception as e:
            log.warning("Plot %s skipped: %s", name, e)


def hparams_writer(sweep_dir: str) -> Any:
    """A TensorBoard writer for the HParams of the sweep's trials, in ``<sweep dir>/tb``."""

    return SummaryWriter(log_dir=str(Path(sweep_dir) / "tb"))


def hparams(writer: Any, study: optuna.Study, number: int) -> None:
    """Add one finished trial's parameters and final value to the HParams view."""
    if writer is None:
        return
    t = study.get_trials(deepcopy=False)[number]
    if t.state not in (TrialState.COMPLETE, TrialState.PRUNED) or t.value is None:
        return
    params = {k: (v if isinstance(v, (int, float, str, bool)) else str(v)) for k, v in t.params.items()}
    params["state"] = t.state.name
    writer.add_hparams(params, {"hparam/objective": t.value}, run_name=f"trial_{number:04d}")
    writer.flush()
