"""Scripted pursuer policies for hunting-env: the paper's Lyapunov laws and lower references.

Every policy maps observations ``(..., d)`` (either version) to normalised actions
``(..., 2)`` in one batched call and reads nothing but the observation, so it is compared
with learned policies on equal terms. :class:`DictPolicy` drives a PettingZoo environment
dict-to-dict.
"""

from hunting_env.baselines.adapter import DictPolicy
from hunting_env.baselines.lyapunov import (
    CooperativeLyapunovPolicy,
    FeedforwardLyapunovPolicy,
    IndividualLyapunovPolicy,
    LyapunovGains,
    LyapunovPolicy,
)
from hunting_env.baselines.policies import PurePursuitPolicy, RandomPolicy
from hunting_env.baselines.registry import POLICIES, make_policy, policy_factory
from hunting_env.baselines.safe import SafeCooperativePolicy, SafetyLayer

__all__ = [
    "POLICIES",
    "CooperativeLyapunovPolicy",
    "DictPolicy",
    "FeedforwardLyapunovPolicy",
    "IndividualLyapunovPolicy",
    "LyapunovGains",
    "LyapunovPolicy",
    "PurePursuitPolicy",
    "RandomPolicy",
    "SafeCooperativePolicy",
    "SafetyLayer",
    "make_policy",
    "policy_factory",
]
