"""The configuration's sections: every field declared once in one section, with its bounds,
and checked once when a configuration is made."""

import dataclasses

import pytest

from hunting_env import HuntingConfig
from hunting_env.config import SECTIONS, fields
from hunting_env.config.sections import PreyConfig, TeamConfig, WorldConfig


def test_the_fields_are_the_sections_fields_in_order():
    names = [spec.name for cls in SECTIONS.values() for spec in dataclasses.fields(cls)]
    assert names == [spec.name for spec in dataclasses.fields(HuntingConfig)]
    assert len(names) == len(set(names))  # each field in one section only


def test_a_configuration_is_rebuilt_from_its_sections():
    cfg = HuntingConfig(
        n_pursuers=4, a_max=(5.0, 6.0, 7.0, 8.0), prey_speed=12.0, obstacle_count=3,
        sensing_delay=2, comm_graph="ring",
    )  # fmt: skip
    parts = {name: getattr(cfg, name) for name in SECTIONS}
    assert all(isinstance(parts[name], cls) for name, cls in SECTIONS.items())
    assert parts["prey"].prey_speed == 12.0 and parts["team"].a_max == (5.0, 6.0, 7.0, 8.0)
    flat = {k: v for part in parts.values() for k, v in dataclasses.asdict(part).items()}
    assert HuntingConfig(**flat) == cfg


def test_every_field_is_checked_once(monkeypatch):
    # each check a field declares runs once per configuration; nothing is checked twice
    checked: list[str] = []
    for name in ("require_int", "require_float", "require_limit", "require_choice"):
        original = getattr(fields, name)

        def counting(cfg, field, *args, _original=original, **kwargs):
            checked.append(field)
            return _original(cfg, field, *args, **kwargs)

        monkeypatch.setattr(fields, name, counting)
    HuntingConfig(n_pursuers=4, obstacle_count=2, arena_half_width=80.0)
    declared = [
        spec.name
        for spec in dataclasses.fields(HuntingConfig)
        if spec.metadata["check"] is not None
    ]
    assert sorted(checked) == sorted(declared)
    free = {spec.name for spec in dataclasses.fields(HuntingConfig)} - set(declared)
    assert free == {"initial_pursuers", "initial_prey", "sensing_noise"}  # checked as relations


@pytest.mark.parametrize(
    ("section", "changes", "fragment"),
    [
        (PreyConfig, {"prey_speed": -1.0}, "prey_speed=-1.0"),
        (TeamConfig, {"v_min": 5.0, "v_max": 4.0}, "v_max=4.0 is invalid; allowed: .* in (5.0,"),
        (TeamConfig, {"a_max": (1.0, 2.0)}, "a_max=(1.0, 2.0) has 2 values"),
        (WorldConfig, {"obstacle_radius_min": 3.0, "obstacle_radius_max": 2.0}, "max=2.0 .* [3.0,"),
    ],
)  # fmt: skip
def test_a_section_checks_its_bounds_on_its_own_and_in_the_configuration(
    section, changes, fragment
):
    # a bound may name another field of the section: it is worked out, and the message says it
    pattern = fragment.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")
    with pytest.raises(ValueError, match=pattern):
        section(**changes)
    with pytest.raises(ValueError, match=pattern):
        HuntingConfig(**changes)


def test_the_compiled_steps_derived_values_are_read_by_name():
    cfg = HuntingConfig(reward_sharing="team", comm_graph="ring")
    assert cfg.team_reward and not HuntingConfig().team_reward
    assert cfg.comm_code != HuntingConfig().comm_code
