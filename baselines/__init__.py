"""Scripted pursuer policies for hunting-env: the paper's Lyapunov laws and lower references.

Every policy maps observations ``(..., 12)`` to normalised actions ``(..., 2)`` in one batched
call and reads nothing but the observation, so it is compared with learned policies on equal
terms. :class:`DictPolicy` drives a PettingZoo environment dict-to-dict.
"""

from baselines.adapter import DictPolicy
from baselines.lyapunov import (
    CooperativeLyapunovPolicy,
    IndividualLyapunovPolicy,
    LyapunovGains,
    LyapunovPolicy,
)
from baselines.policies import PurePursuitPolicy, RandomPolicy

POLICIES = {
    "cooperative": CooperativeLyapunovPolicy,
    "individual": IndividualLyapunovPolicy,
    "pure_pursuit": PurePursuitPolicy,
    "random": lambda config, seed=None: RandomPolicy(seed=seed),
}
"""Scripted policies by name: each takes the task's ``HuntingConfig``."""

__all__ = [
    "POLICIES",
    "CooperativeLyapunovPolicy",
    "DictPolicy",
    "IndividualLyapunovPolicy",
    "LyapunovGains",
    "LyapunovPolicy",
    "PurePursuitPolicy",
    "RandomPolicy",
]
