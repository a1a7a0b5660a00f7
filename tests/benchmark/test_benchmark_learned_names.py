"""``hunting-env benchmark --learned NAME=GLOB``: one results file per (method, seed), and a
name given again gathering the runs of both globs."""

from hunting_env.benchmark.command import main as benchmark


def test_two_instances_of_one_method_and_seed_are_refused_before_any_file(tmp_path, capsys):
    from tests.training.backends.test_benchmarl_policy import write_run

    for folder in ("a/mappo_s0", "b/mappo_s0"):
        write_run(tmp_path / folder)
    out = tmp_path / "out"
    argv = ["--tier", "easy", "--episodes", "1", "--out", str(out)]
    learned = ["--learned", f"x={tmp_path / 'a' / 'mappo_s0'}", "--learned"]
    assert benchmark([*argv, *learned, f"x={tmp_path / 'b' / 'mappo_s0'}"]) == 2
    assert "two instances of method 'x' with seed 0" in capsys.readouterr().err
    assert benchmark([*argv, "--learned", f"x={tmp_path}/*/mappo_s0"]) == 2
    assert "two instances of method 'x' with seed 0" in capsys.readouterr().err
    assert benchmark([*argv, *learned, f"x={tmp_path / 'a' / 'mappo_s0'}"]) == 2
    assert "of 'x' is given twice" in capsys.readouterr().err
    assert benchmark([*argv, "--policy", "x=cooperative", *learned[:2]]) == 2
    assert "the name 'x' is given twice" in capsys.readouterr().err
    assert not out.exists()


def test_a_learned_name_given_twice_gathers_the_runs_of_both(tmp_path):
    """As ``--references --learned ppo=MORE_SEEDS`` does: the shipped seed and the others are
    one method's instances, one results file each."""
    from tests.training.backends.test_benchmarl_policy import write_run

    write_run(tmp_path / "a" / "mappo_s0")
    write_run(tmp_path / "b" / "mappo_s1", seed=1)
    out = tmp_path / "out"
    learned = [f"x={tmp_path / 'a' / 'mappo_s0'}", f"x={tmp_path / 'b' / '*'}"]
    argv = ["--tier", "easy", "--episodes", "1", "--no-figures", "--out", str(out)]
    assert benchmark([*argv, "--learned", learned[0], "--learned", learned[1]]) == 0
    written = sorted(path.name for path in (out / "results").glob("*.json"))
    assert written == ["x_s0.json", "x_s1.json"]
