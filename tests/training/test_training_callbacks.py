"""The callbacks of a training run, on their own (the training runs are in test_training.py)."""

from hunting_env import HuntingConfig
from hunting_env.envs.vec_env import HuntingVecEnv
from hunting_env.training.backends.sb3.callbacks import TimedEvalCallback


def test_validation_keeps_each_scenarios_success_rate():
    configs = [HuntingConfig(prey_mode="straight"), HuntingConfig(prey_mode="reactive")]
    venv = HuntingVecEnv(configs, num_episodes=2)
    callback = TimedEvalCallback(
        venv, slot_scenarios=["straight"] * 6 + ["reactive"] * 6, n_eval_episodes=12
    )
    # SB3 reports each episode as it ends, in whatever order the slots finish
    reports = [(7, True), (0, False), (11, True), (3, True), (6, False), (1, False)]
    reports += [(2, False), (8, True), (4, False), (9, True), (5, False), (10, True)]
    for slot, success in reports:
        info = {"is_success": success}
        callback._log_success_callback({"i": slot, "done": True, "info": info}, {})
    callback._log_success_callback({"i": 0, "done": False, "info": {"is_success": True}}, {})
    rates = callback.scenario_rates(callback._is_success_buffer, callback._success_slots)
    assert callback.scenarios == ["straight", "reactive"]
    assert rates == [1 / 6, 5 / 6]
