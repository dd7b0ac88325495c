"""Every report_* experiment carries the values of the report's appendix table it cites.

The tables below are the report's (section 7.6, Tables 1-5, as quoted to us); each experiment file cites its table in a comment. Values the
report leaves open are not listed here: the files say what they chose.
"""

import pytest
from omegaconf import OmegaConf

from tests.test_config import compose_train

TOY = {"agent.policy.gamma": 0.99, "agent.batch_size": 128, "optim.lr": 1e-4, "schedule.start": 0.95,
       "schedule.end": 0.01, "schedule.decay": 40000, "agent.target_update_period": 5,
       "train.model_save_period": 50, "replay.capacity": 2_000_000, "train.episodes": 3000,
       "eval.every_episodes": 300, "eval.episodes": 50}
TABLES = {
    "report/cartpole": (1, TOY),
    "report/acrobot": (1, TOY),
    "report/pendulum": (1, TOY),
    "report/compass_m2b": (2, {"agent.batch_size": 32, "optim.lr": 2e-4, "schedule.start": 0.95, "schedule.end": 0.05,
                               "schedule.decay": 80000, "replay.capacity": 1_000_000, "train.episodes": 2000,
                               "eval.every_episodes": 200}),
    "report/grid_m2b": (3, {"agent.batch_size": 32, "optim.lr": 1e-4, "schedule.start": 0.95, "schedule.end": 0.05,
                            "schedule.decay": 80000, "replay.capacity": 1_500_000, "train.episodes": 30000,
                            "eval.every_episodes": 3000, "train.model_save_period": 50, "env.step_mul": 32,
                            "action_space.rows": 64, "action_space.cols": 84}),
    "report/grid_cms": (4, {"agent.batch_size": 128, "optim.lr": 1e-4, "schedule.start": 1.0, "schedule.end": 0.1,
                            "schedule.decay": 1_000_000, "train.model_save_period": 500, "replay.capacity": 1_500_000,
                            "action_space.rows": 20, "action_space.cols": 20}),
    "report/grid_dr": (5, {"agent.policy.gamma": 0.99, "agent.batch_size": 32, "optim.lr": 1e-4, "schedule.start": 1.0,
                           "schedule.end": 0.1, "schedule.decay": 80000, "agent.target_update_period": 5,
                           "train.model_save_period": 50, "replay.capacity": 1_500_000,
                           "action_space.rows": 20, "action_space.cols": 20, "action_space.function": "Attack_screen"}),
}


@pytest.mark.parametrize("name", sorted(TABLES))
def test_report_experiment_equals_its_table(name):
    table, values = TABLES[name]
    cfg = compose_train(f"experiment={name}")
    for key, want in values.items():
        assert OmegaConf.select(cfg, key) == want, f"{name}: {key} is {OmegaConf.select(cfg, key)}, Table {table}: {want}"
    # the report's learning rule in every run: plain DQN, squared TD error, no clipping,
    # the target copied every N episodes, epsilon decaying exponentially with the step count
    policy = cfg.agent.policy
    assert (policy.double_dqn, str(policy.loss.value if hasattr(policy.loss, "value") else policy.loss),
            policy.grad_clip) == (False, "mse", 0.0)
    assert str(getattr(cfg.agent.target_update_unit, "value", cfg.agent.target_update_unit)) == "episodes"
    assert cfg.schedule._target_ == "sc2hrl.learning.schedules.ExponentialEpsilon"
    text = open(f"conf/experiment/{name}.yaml").read()
    assert f"Table {table}" in text  # the file cites its table


@pytest.mark.parametrize("name", ["report/compass_m2b", "report/grid_m2b", "report/grid_cms", "report/grid_dr"])
def test_report_minigame_runs_use_the_reports_one_network_on_one_unit_layer(name):
    cfg = compose_train(f"experiment={name}")
    assert cfg.network._target_ == "sc2hrl.networks.ReportConvNet"
    assert cfg.env.observation._target_.endswith("UnitLayer")


def test_report_compass_pays_the_reports_diff_scale():
    cfg = compose_train("experiment=report/compass_m2b")
    assert cfg.reward._target_.endswith("rewards.diff") and cfg.reward.normaliser == 3.0
    assert (cfg.action_space.directions, cfg.env.step_mul, cfg.env.screen_size) == (4, 8, 64)
