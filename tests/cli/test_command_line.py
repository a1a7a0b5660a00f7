"""One convention for every command's mistakes: ``hunting-env <command>: error: ...`` on one
line of stderr and exit status 2, checked before any work; options with help and defaults."""

from pathlib import Path

import pytest

from hunting_env.cli import main


def _run(capsys, *args):
    try:
        status = main(list(args))
    except SystemExit as exc:  # argparse's own exit
        status = exc.code
    return status, capsys.readouterr()


@pytest.mark.parametrize(
    ("command", "extra"),
    [
        ("reproduce", []),
        ("evaluate", ["--policy", "cooperative"]),
        ("train", []),
        ("speed", ["--quick"]),
        ("demo", []),
    ],
)
def test_an_output_folder_that_cannot_be_written_is_refused_before_any_work(
    capsys, tmp_path, command, extra
):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    status, out = _run(capsys, command, *extra, "--out", str(blocker / "sub"))
    assert status == 2
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"hunting-env {command}: error: --out")
    assert "cannot write there" in lines[0] and out.out == ""  # nothing ran


def test_render_refuses_a_video_in_a_folder_that_cannot_be_written(capsys, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    status, out = _run(capsys, "render", "--out", str(blocker / "video.gif"))
    assert status == 2 and out.err.startswith("hunting-env render: error:")


@pytest.mark.parametrize(
    ("args", "prefix"),
    [
        (["reproduce", "--dt", "0"], "hunting-env reproduce: error: --dt"),
        (["evaluate", "--episodes", "0"], "hunting-env evaluate: error: --episodes"),
        (["evaluate", "--scenario", "nope"], "hunting-env evaluate: error: unknown scenario"),
        (["train", "--seed", "-1"], "hunting-env train: error: --seed -1"),
        (["train", "--backend", "jax"], "hunting-env train: error: --backend 'jax'"),
        (["speed", "--bogus"], "hunting-env speed: error: unrecognized arguments"),
        (["demo", "--seed", "-1"], "hunting-env demo: error: --every"),
        (["render", "--scenario", "nope"], "hunting-env render: error: unknown scenario"),
        (["render", "--format", "avi"], "hunting-env render: error: argument --format"),
    ],
)
def test_every_mistake_is_one_line_with_the_commands_name(capsys, args, prefix):
    status, out = _run(capsys, *args)
    assert status == 2
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(prefix), out.err


@pytest.mark.parametrize("command", ["reproduce", "evaluate", "train", "speed", "demo", "render"])
def test_usage_names_the_subcommand_and_every_option_has_help(capsys, command):
    status, out = _run(capsys, command, "--help")
    assert status == 0 and out.out.startswith(f"usage: hunting-env {command}")
    blocks = out.out.split("options:")[1].split("\n  -")[1:]  # one per option
    assert blocks and blocks[0].startswith("h, --help")
    for block in blocks[1:]:
        assert "(default:" in block, f"{command}: an option without help and default: {block}"


USER_POLICY = """
import numpy as np


def make(config):
    def act(obs):
        return np.zeros(obs.shape[:-1] + (2,), dtype=np.float32)

    return act


NOT_A_FACTORY = 3


def returns_nothing(config):
    return None
"""


@pytest.fixture
def user_module(tmp_path, monkeypatch):
    (tmp_path / "my_pursuers.py").write_text(USER_POLICY)
    monkeypatch.syspath_prepend(str(tmp_path))
    return "my_pursuers"


def test_evaluate_and_render_take_a_policy_of_the_users_own(capsys, tmp_path, user_module):
    out = tmp_path / "eval"
    args = ["--scenario", "straight", "--episodes", "2", "--out", str(out)]
    status, printed = _run(capsys, "evaluate", "--policy", f"{user_module}:make", *args)
    assert status in (0, None), printed.err
    # reported as MODULE.CALLABLE, the name a results file can carry (hunting-env benchmark)
    assert f"| straight | {user_module}.make | 0% |" in (out / "results.md").read_text()
    video = tmp_path / "mine.gif"
    status, printed = _run(
        capsys,
        "render",
        "--policy",
        f"{user_module}:make",
        "--scenario",
        "straight",
        "--every",
        "100",
        "--size",
        "64",
        "--out",
        str(video),
    )
    assert status == 0 and video.stat().st_size > 0, printed.err


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("teleport", "unknown policy 'teleport'"),
        ("no_such_module_here:make", "cannot import 'no_such_module_here'"),
        ("my_pursuers:missing", "has no callable 'missing'"),
        ("my_pursuers:NOT_A_FACTORY", "has no callable 'NOT_A_FACTORY'"),
        ("my_pursuers:returns_nothing", "returned NoneType, not a callable"),
    ],
)
def test_a_bad_policy_name_is_one_line(capsys, tmp_path, user_module, spec, message):
    status, out = _run(
        capsys,
        "evaluate",
        "--policy",
        spec,
        "--scenario",
        "straight",
        "--episodes",
        "1",
        "--out",
        str(tmp_path / "e"),
    )
    assert status == 2 and message in out.err and len(out.err.strip().splitlines()) == 1


def test_the_random_policy_is_seeded(tmp_path, capsys):
    tables = []
    for run in ("a", "b"):
        out = tmp_path / run
        args = ["--policy", "random", "--scenario", "random", "--episodes", "3", "--out", str(out)]
        assert _run(capsys, "evaluate", *args)[0] in (0, None)
        tables.append((out / "results.csv").read_text())
    assert tables[0] == tables[1]


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        (["prey_speed=[1,"], "the value is not YAML"),
        (
            ["prey_speed=12", "prey_speed=14"],
            "--set prey_speed is given twice; allowed: once per field",
        ),
    ],
)
def test_a_set_that_is_not_yaml_or_given_twice_is_one_line_before_any_work(
    capsys, tmp_path, settings, message
):
    from hunting_env.cli import main

    for command in ("train", "evaluate"):
        argv = [
            command,
            *(x for s in settings for x in ("--set", s)),
            "--out",
            str(tmp_path / command),
        ]
        if command == "evaluate":
            argv += ["--policy", "cooperative", "--episodes", "1"]
        with pytest.raises(SystemExit) as stop:
            code = main(argv)
            raise SystemExit(code)
        assert stop.value.code == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err and err.count("\n") == 1, err
        assert not (tmp_path / command).exists()


def test_train_help_names_each_backend_by_its_file(capsys):
    from hunting_env.cli import main

    with pytest.raises(SystemExit):
        main(["train", "--help"])
    out = capsys.readouterr().out
    assert "this module" not in out and "backends/sb3/train.py" in out


def refused_in_one_line(capsys, argv: list[str]) -> str:
    """Run ``hunting-env ARGV``; assert exit 2 with one line on stderr, no traceback; the line."""
    from hunting_env.cli import main

    with pytest.raises(SystemExit) as stop:
        raise SystemExit(main(argv))
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 1, err
    return err


UNMAKEABLE = "/proc/hunting-env-out"  # root may write anywhere, yet no folder can be made here


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize(
    "argv",
    [
        ["evaluate", "--policy", "cooperative", "--episodes", "1"],
        ["benchmark", "--tier", "easy", "--episodes", "1"],
        ["train", "--timesteps", "1"],
        ["evaluate", "--best-response", "law=cooperative"],
    ],
)
def test_an_output_folder_that_cannot_be_made_is_refused_before_any_work(capsys, argv):
    err = refused_in_one_line(capsys, [*argv, "--out", UNMAKEABLE])
    assert f"--out '{UNMAKEABLE}': cannot write there (no folder can be made in /proc" in err


PREY_RUN = "hunting_env/training/shipped/prey_speed_v1"


@pytest.mark.parametrize(
    ("teams", "message"),
    [
        (["law=nonesuch"], "--best-response law=nonesuch: unknown policy 'nonesuch'"),
        ([f"law={PREY_RUN}"], "is a run that trained the prey, not a pursuer team"),
        (["a=cooperative", "a=random"], "--best-response a=... is given twice"),
        (["a=cooperative", "--seeds", "-1"], "--seeds -1: allowed integers >= 0"),
    ],
)
def test_best_response_refuses_its_teams_and_seeds_before_any_training(
    capsys, tmp_path, monkeypatch, teams, message
):
    monkeypatch.chdir(Path(__file__).resolve().parents[2])
    argv = ["evaluate"]
    for team in teams:
        argv += [team] if team.startswith("-") or team == "-1" else ["--best-response", team]
    err = refused_in_one_line(capsys, [*argv, "--out", str(tmp_path / "out")])
    assert message in err
    assert not (tmp_path / "out").exists()
