import math
import pickle

import pytest

from hunting_env import SCENARIOS, HuntingConfig


def test_defaults_are_valid_and_hashable():
    cfg = HuntingConfig()
    assert hash(cfg) == hash(HuntingConfig())
    assert cfg == pickle.loads(pickle.dumps(cfg))
    assert cfg.episode_duration == pytest.approx(50.0)
    assert cfg.slot_spacing == pytest.approx(2 * math.pi / 3)


@pytest.mark.parametrize(
    ("field", "value", "fragment"),
    [
        ("n_pursuers", 1, "n_pursuers=1"),
        ("n_pursuers", 2.5, "n_pursuers=2.5"),
        ("n_pursuers", True, "n_pursuers=True"),
        ("dt", 0.0, "dt=0.0"),
        ("dt", math.nan, "dt=nan"),
        ("a_max", -1.0, "a_max=-1.0"),
        ("omega_max", math.inf, "omega_max=inf"),
        ("v_max", -5.0, "v_max=-5.0"),
        ("r0", 0, "r0=0"),
        ("prey_mode", "teleport", "prey_mode='teleport'"),
        ("slot_assignment", "greedy", "slot_assignment='greedy'"),
        ("reward_sharing", "all", "reward_sharing='all'"),
        ("capture_tol_beta", 4.0, "capture_tol_beta=4.0"),
        ("start_distance_max", 1.0, "start_distance_max=1.0"),
        ("max_cycles", 0, "max_cycles=0"),
        ("prey_speed", "fast", "prey_speed='fast'"),
        ("obs_distance_clip", 0.5, "obs_distance_clip=0.5"),
    ],
)
def test_invalid_field_names_field_value_and_allowed(field, value, fragment):
    with pytest.raises(ValueError) as info:
        HuntingConfig(**{field: value})
    message = str(info.value)
    assert fragment in message
    assert "allowed" in message


def test_v_max_must_exceed_v_min():
    with pytest.raises(ValueError, match="v_max=1.0"):
        HuntingConfig(v_min=2.0, v_max=1.0)


def test_fixed_start_needs_matching_initial_pursuers():
    with pytest.raises(ValueError, match="initial_pursuers"):
        HuntingConfig(start="fixed")
    with pytest.raises(ValueError, match="n_pursuers=3"):
        HuntingConfig(start="fixed", initial_pursuers=((0, 0, 0, 0),))
    with pytest.raises(ValueError, match="finite"):
        HuntingConfig(start="fixed", initial_pursuers=((0, 0, 0, 0),) * 2 + ((math.nan, 0, 0, 0),))
    with pytest.raises(ValueError, match="speeds"):
        HuntingConfig(start="fixed", initial_pursuers=((0, 0, 0, 99.0),) * 3)


def test_lists_become_tuples():
    cfg = HuntingConfig(start="fixed", initial_pursuers=[[1, 2, 0, 0]] * 3, initial_prey=[0, 0, 1])
    assert cfg.initial_pursuers == ((1, 2, 0, 0),) * 3
    assert isinstance(cfg.initial_prey, tuple)
    hash(cfg)


def test_replace_rejects_unknown_fields_and_lists_allowed():
    with pytest.raises(ValueError, match="unknown HuntingConfig field.*'speed'.*allowed"):
        HuntingConfig().replace(speed=3)


def test_replace_guards_team_size_of_fixed_starts():
    with pytest.raises(ValueError, match="initial_pursuers"):
        HuntingConfig.paper_case_a().replace(n_pursuers=4)


def test_paper_cases_match_section_iv():
    a, b = HuntingConfig.paper_case_a(), HuntingConfig.paper_case_b()
    assert a.prey_mode == "straight" and b.prey_mode == "reactive"
    assert a.initial_pursuers == ((-30, 40, 0, 0), (0, 50, 0, 0), (50, 0, math.pi, 0))
    assert a.initial_prey == pytest.approx((0, 0, math.pi / 3))
    assert a.prey_speed == 10.0


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_every_scenario_builds(name):
    assert isinstance(HuntingConfig.from_scenario(name), HuntingConfig)


def test_unknown_scenario():
    with pytest.raises(ValueError, match="unknown scenario 'nope'.*allowed"):
        HuntingConfig.from_scenario("nope")


def test_hold_steps_count_the_first_step_plus_the_hold_time():
    assert HuntingConfig(dt=0.1, capture_hold_time=1.0).capture_hold_steps == 11
    assert HuntingConfig(dt=0.1, capture_hold_time=0.0).capture_hold_steps == 1


def test_a_bounded_field_names_both_of_its_bounds():
    with pytest.raises(ValueError, match=r"capture_tol_beta=3\.2 is invalid; .* \(0\.0, 3\.14159"):
        HuntingConfig(capture_tol_beta=3.2)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("obs_version", 1.0),
        ("reward_version", 2.0),
        ("prey_obs_version", 0.0),
        ("terminate_on_capture", 1),
    ],
)
def test_a_choice_is_a_value_of_its_own_type(field, value):
    # 1.0 == 1 and 1 == True: an integer field given a float would be stored as one
    with pytest.raises(ValueError, match=f"HuntingConfig.{field}={value!r} is invalid"):
        HuntingConfig(**{field: value})
