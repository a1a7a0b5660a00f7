"""The versions of the environment, as data."""

from __future__ import annotations

ENV_VERSIONS: dict[int, dict[str, int]] = {
    0: {"obs_version": 0, "reward_version": 1},
    1: {"obs_version": 1, "reward_version": 1},
    2: {"obs_version": 1, "reward_version": 2},
}
"""What each version of the environment fixes (CHANGELOG.md, "Version policy"): version 1 the
observation of ``obs_version=1``, version 2 also the reward of ``reward_version=2``. The modules
``hunting_v0``, ``hunting_v1``, ``hunting_v2``, the PettingZoo ids and the Gymnasium ids are
made from this table."""
