"""Training and evaluation of learned pursuers with Stable-Baselines3 (the ``train`` extra).

``SHIPPED_POLICY`` is the folder of the trained PPO run that ships with the package.
"""

from pathlib import Path

SHIPPED_POLICY = Path(__file__).parent / "shipped" / "ppo_mixed"
"""The shipped PPO run (``model.zip``, ``vecnormalize.pkl``, ``run.json``); load it with
``training.policy.LearnedPolicy(SHIPPED_POLICY)``."""
