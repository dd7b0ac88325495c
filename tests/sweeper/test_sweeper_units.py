"""Unit tests of the sweeper's parts: search space, trial handle, budget, storage URLs."""

import time

import optuna
import pytest
from optuna.distributions import CategoricalDistribution, FloatDistribution, IntDistribution

from hydra_plugins.sc2hrl_optuna_sweeper import budget, search_space
from hydra_plugins.sc2hrl_optuna_sweeper._impl import storage_url
from hydra_plugins.sc2hrl_optuna_sweeper.reports import _redact
from sc2hrl.sweeps import trial

pytestmark = [pytest.mark.filterwarnings("ignore::optuna.exceptions.ExperimentalWarning"),
              pytest.mark.filterwarnings("ignore:Heartbeat of storage:UserWarning")]


def test_override_sweeps_become_optuna_distributions():
    space, fixed = search_space.parse([
        "optim.lr=tag(log, interval(1e-5, 1e-2))", "schedule.decay=tag(log, interval(1000, 100000))",
        "a=interval(0, 1)", "b=range(1, 10, 3)", "c=choice(x, y)", "d=range(0.0, 1.0, 0.25)",
        "train.episodes=3", "+e=choice(1, 2)", "c=5",
    ])
    assert space == {
        "optim.lr": FloatDistribution(1e-5, 1e-2, log=True),
        "schedule.decay": FloatDistribution(1000, 100000, log=True),  # Hydra's interval is float
        "a": FloatDistribution(0, 1),
        "b": IntDistribution(1, 7, step=3),  # range's stop is exclusive, as in Hydra
        "d": FloatDistribution(0.0, 0.75, step=0.25),
        "+e": CategoricalDistribution([1, 2]),
    }
    assert fixed == ["train.episodes=3", "c=5"]  # a later plain override wins over a sweep


def test_values_are_written_as_overrides_the_grammar_reads_back():
    assert search_space.format_value(1e-05) == "1e-05"
    assert search_space.format_value(True) == "true"
    assert search_space.format_value("a b,c") == "'a b,c'"
    assert search_space.quote("postgresql://u:p@h/db") == "'postgresql://u:p@h/db'"


def test_report_outside_a_sweep_is_a_no_op(monkeypatch):
    monkeypatch.delenv(trial.ENV_TRIAL, raising=False)
    assert trial.report(1.0, 1) is False and trial.current() is None and not trial.active()
    trial.stop_requested()  # no sweep: nothing raised


def test_report_reaches_the_trial_and_its_pruner(monkeypatch):
    url = "inmemory:test-report"
    storage = optuna.storages.InMemoryStorage()
    trial.register_storage(url, storage)
    study = optuna.create_study(storage=storage, study_name="s", direction="maximize")
    pruner = {"_target_": "optuna.pruners.MedianPruner", "n_startup_trials": 1, "n_warmup_steps": 0}
    study.set_user_attr(trial.PRUNER_ATTR, pruner)
    study.add_trial(optuna.trial.create_trial(value=1.0, intermediate_values={1: 1.0}))
    running = study.ask()
    for key, value in ((trial.ENV_STORAGE, url), (trial.ENV_STUDY, "s"), (trial.ENV_TRIAL, str(running.number))):
        monkeypatch.setenv(key, value)
    assert trial.report(-5.0, 1) is True  # worse than the median of the finished trial
    assert study.trials[running.number].intermediate_values == {1: -5.0}
    with pytest.raises(KeyboardInterrupt):
        trial.stop_requested()


def test_pruner_specs_from_storage_are_limited_to_optuna_pruners():
    assert isinstance(trial.build_pruner(None), optuna.pruners.NopPruner)
    assert isinstance(trial.build_pruner({"_target_": "optuna.pruners.HyperbandPruner"}), optuna.pruners.HyperbandPruner)
    with pytest.raises(ValueError):
        trial.build_pruner({"_target_": "os.system", "command": "true"})


def test_a_trial_asked_in_a_race_beyond_n_trials_is_discarded_not_spent():
    study = optuna.create_study()
    real_ask = study.ask

    def racing_ask():  # another process asks between our count and our ask
        real_ask()
        return real_ask()

    study.ask = racing_ask
    assert budget.ask(study, n_trials=1, batch=1) == []
    assert [t.state.name for t in study.trials] == ["RUNNING", "FAIL"]
    assert study.trials[1].user_attrs["discarded"].startswith("surplus")
    assert budget.n_spent(study) == 1


def test_running_trials_of_a_dead_process_are_failed_by_heartbeat_and_redone(tmp_path):
    storage = optuna.storages.RDBStorage(f"sqlite:///{tmp_path / 'hb.db'}", heartbeat_interval=1, grace_period=1)
    study = optuna.create_study(storage=storage)
    beat = budget.Heartbeat(storage, 1)
    beat.beat_for([study.ask()])
    beat.stop()  # the process "dies": no more heartbeats
    time.sleep(2.2)
    trials = budget.ask(study, n_trials=1, batch=1)
    assert [t.state.name for t in study.trials] == ["FAIL", "RUNNING"] and len(trials) == 1


def test_storage_urls_are_made_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert storage_url(None, "sweep") == f"sqlite:///{tmp_path}/sweep/optuna.db"
    assert storage_url("sqlite:///a.db", "s") == f"sqlite:///{tmp_path}/a.db"
    assert storage_url("journal:j.log", "s") == f"journal:{tmp_path}/j.log"
    assert storage_url("journal:///x/j.log", "s") == "journal:/x/j.log"
    assert storage_url("postgresql://u@h/db", "s") == "postgresql://u@h/db"
    assert storage_url("inmemory", "s").startswith("inmemory:")
    assert _redact("postgresql://u:secret@h:5432/db") == "postgresql://u:***@h:5432/db"
