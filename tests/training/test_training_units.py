"""Small pieces of training: the learning-rate schedule and atomic files."""

import pytest


def test_the_learning_rate_schedule_stays_between_its_ends():
    from hunting_env.training.recipes.hyperparams import LinearSchedule

    schedule = LinearSchedule(3e-4, 1.5e-5)
    assert schedule(1.0) == pytest.approx(3e-4) and schedule(0.0) == pytest.approx(1.5e-5)
    assert schedule(0.5) == pytest.approx(1.575e-4)
    # a run shorter than one rollout: SB3's progress goes far below zero
    assert schedule(-73727.0) == pytest.approx(1.5e-5) and schedule(1.5) == pytest.approx(3e-4)


def test_written_files_respect_the_umask(tmp_path):
    import os

    from hunting_env.training.runs.atomic import write_text

    old = os.umask(0o022)
    try:
        path = write_text(tmp_path / "table.md", "| a |\n")
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644


def test_the_tolerance_curriculum_shrinks_linearly_to_the_tasks_own():
    from hunting_env.training.recipes.curriculum import ToleranceCurriculum

    curriculum = ToleranceCurriculum(start_factor=3.0, until=1000)
    assert curriculum.factor(0) == 3.0 and curriculum.factor(500) == pytest.approx(2.0)
    assert curriculum.factor(1000) == 1.0 and curriculum.factor(10**9) == 1.0


@pytest.mark.parametrize(
    "value",
    [
        {"start_factor": 0.5, "until": 100},
        {"start_factor": 3.0, "until": 0},
        {"start_factor": 3.0, "until": True},
        {"start_factor": 3.0},
        [3.0, 100],
    ],
)
def test_a_bad_tolerance_curriculum_is_refused_by_name(tmp_path, value):
    import yaml

    from hunting_env.training.recipes.hyperparams import HyperparamError, load_hyperparams

    path = tmp_path / "ppo.yml"
    path.write_text(
        yaml.safe_dump({"default": {"n_timesteps": 10, "n_envs": 1, "tolerance_curriculum": value}})
    )
    with pytest.raises(HyperparamError, match="tolerance_curriculum=.*allowed"):
        load_hyperparams("ppo", "straight", path)


def test_the_curriculum_sets_the_training_envs_tolerances_before_each_rollout():
    import stable_baselines3 as sb3

    from hunting_env import HuntingConfig
    from hunting_env.envs.vec_env import HuntingVecEnv
    from hunting_env.training.backends.sb3.callbacks import ToleranceCurriculumCallback
    from hunting_env.training.recipes.curriculum import ToleranceCurriculum

    venv = HuntingVecEnv([HuntingConfig(n_pursuers=3), HuntingConfig(n_pursuers=4)], num_episodes=1)
    model = sb3.PPO("MlpPolicy", venv, n_steps=8, batch_size=56, n_epochs=1, seed=0)
    callback = ToleranceCurriculumCallback(
        ToleranceCurriculum(start_factor=3.0, until=7 * 8 * 4),
        {"capture_tol_r": 1.0, "capture_tol_beta": 0.1},
    )
    model.learn(total_timesteps=7 * 8 * 2, callback=callback)  # two rollouts of 56 agent-steps
    # the second rollout started at agent-step 56 of 224: factor 1 + 2 * (1 - 56 / 224) = 2.5
    assert venv.get_attr("capture_tol_r") == [pytest.approx(2.5)] * 7
    assert venv.get_attr("capture_tol_beta") == [pytest.approx(0.25)] * 7
    model.learn(total_timesteps=7 * 8 * 4, callback=callback, reset_num_timesteps=False)
    assert venv.get_attr("capture_tol_r") == [1.0] * 7  # the task's own from `until` on


def test_the_recipe_has_the_curriculum_and_its_ablation_row_drops_it():
    from hunting_env.training.ablate import row_hyperparams
    from hunting_env.training.recipes.curriculum import ToleranceCurriculum

    recipe = row_hyperparams("recipe")["tolerance_curriculum"]
    assert ToleranceCurriculum.from_hyperparams(recipe, "recipe").factor(0) == 3.0
    assert row_hyperparams("no_curriculum")["tolerance_curriculum"] is None


def test_the_ablation_table_reads_finished_evaluations_and_skips_runs_without_one(tmp_path):
    import numpy as np

    from hunting_env.training.ablate import row_scores

    done, running = tmp_path / "ppo_s0", tmp_path / "ppo_s1"
    (done / "eval").mkdir(parents=True)
    running.mkdir()  # started, not yet evaluated
    successes = np.array([[0, 1, 0, 1], [1, 1, 1, 0], [1, 1, 1, 1]])
    np.savez(done / "eval" / "evaluations.npz", timesteps=[10, 20, 30], successes=successes)
    scores = row_scores([str(done), str(running)], budget=25)
    assert scores == {"runs": 1, "final": [0.75], "best": [0.75]}
    assert row_scores([str(done)], budget=30)["final"] == [1.0]
