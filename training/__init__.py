"""Training and evaluation of learned pursuers with Stable-Baselines3 (the ``train`` extra).

``SHIPPED_POLICY`` is the folder of the trained PPO run that ships with the package (observation
version 1, any team size); ``SHIPPED_POLICY_V0`` is the first release's (observation version 0,
three pursuers), kept loadable so that its published results can be checked. ``SHIPPED_PREY``
is a prey trained against the cooperative law (``train --side prey``; three pursuers).
"""

from pathlib import Path

SHIPPED_POLICY = Path(__file__).parent / "shipped" / "ppo_v1"
"""The shipped PPO run (``model.zip``, ``vecnormalize.pkl``, ``run.json``); load it with
``hunting_env.training.policy.LearnedPolicy(SHIPPED_POLICY)``."""
SHIPPED_POLICY_V0 = Path(__file__).parent / "shipped" / "ppo_mixed"
"""The first release's PPO run, trained on ``Hunting-v0`` observations."""
SHIPPED_PREY = Path(__file__).parent / "shipped" / "prey_v1"
"""The shipped prey's run, trained against the cooperative law (the prey as ``prey_0``)."""
