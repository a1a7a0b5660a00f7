"""Small pieces of training: the learning-rate schedule and atomic files."""

import pytest


def test_the_learning_rate_schedule_stays_between_its_ends():
    from hunting_env.training.hyperparams import LinearSchedule

    schedule = LinearSchedule(3e-4, 1.5e-5)
    assert schedule(1.0) == pytest.approx(3e-4) and schedule(0.0) == pytest.approx(1.5e-5)
    assert schedule(0.5) == pytest.approx(1.575e-4)
    # a run shorter than one rollout: SB3's progress goes far below zero
    assert schedule(-73727.0) == pytest.approx(1.5e-5) and schedule(1.5) == pytest.approx(3e-4)


def test_written_files_respect_the_umask(tmp_path):
    import os

    from hunting_env.training.atomic import write_text

    old = os.umask(0o022)
    try:
        path = write_text(tmp_path / "table.md", "| a |\n")
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644
