"""Training and evaluation of learned pursuers with Stable-Baselines3 (the ``train`` extra).

``SHIPPED_POLICY`` is the folder of the trained PPO run that ships with the package (observation
version 1, recipe version 5, any team size); ``SHIPPED_POLICY_V1`` is the one shipped before it
(observation version 1, recipe version 3) and ``SHIPPED_POLICY_V0`` the first release's
(observation version 0, three pursuers), both kept loadable so that their published results can
be checked. ``SHIPPED_PREY``
is a prey trained against the cooperative law (``train --side prey``; three pursuers), and
``SHIPPED_SELFPLAY_TEAM`` and ``SHIPPED_SELFPLAY_PREY`` are the two sides of a self-play run
(``train --side both``; three pursuers), and ``SHIPPED_FAST_PREY`` a prey as fast as the team
that plays every team size; ``SHIPPED_SPEED_PREY`` is a prey that controls its speed and
``SHIPPED_SELFPLAY_SPEED_TEAM`` a self-play team trained against such preys;
``SHIPPED_PSRO_TEAM`` is a team cloned from the law for a turning prey and trained against a pool
of the preys that beat earlier teams (steps of PSRO), the team with the highest worst case.
``SHIPPED_MEMORY_TEAM`` is a PPO team that observes
its last four observations and was trained on late and lost measurements (recipe
``ppo_memory.yml``, any team size).
"""

from pathlib import Path

SHIPPED_DIR = Path(__file__).parent / "shipped"
"""Where the shipped runs are, each in a folder of its name (a task's ``prey`` names one)."""
SHIPPED_POLICY = SHIPPED_DIR / "ppo_v5"
"""The shipped PPO run (``model.zip``, ``vecnormalize.pkl``, ``run.json``); load it with
``hunting_env.training.runs.policy.LearnedPolicy(SHIPPED_POLICY)``."""
SHIPPED_POLICY_V1 = SHIPPED_DIR / "ppo_v1"
"""The PPO run shipped before version 5 of the recipe (recipe version 3, seed 4)."""
SHIPPED_POLICY_V0 = SHIPPED_DIR / "ppo_mixed"
"""The first release's PPO run, trained on ``Hunting-v0`` observations."""
SHIPPED_PREY = SHIPPED_DIR / "prey_v1"
"""The shipped prey's run, trained against the cooperative law (the prey as ``prey_0``)."""
SHIPPED_SELFPLAY_TEAM = SHIPPED_DIR / "selfplay_team_v1"
"""The pursuer team of the shipped self-play run (its last round), started from
``SHIPPED_POLICY``."""
SHIPPED_SELFPLAY_PREY = SHIPPED_DIR / "selfplay_prey_v1"
"""The prey of the shipped self-play run (its last round), started from ``SHIPPED_PREY``."""
SHIPPED_FAST_PREY = SHIPPED_DIR / "prey_fast_v1"
"""A prey as fast as the team (20 m/s, ``prey_action="turn_and_speed"``) trained in the walled
arena against ``SHIPPED_SELFPLAY_TEAM`` (``evaluate --best-response``, 3 M prey steps); it
observes ``prey_obs_version=1``, so it plays every team size."""
SHIPPED_SPEED_PREY = SHIPPED_DIR / "prey_speed_v1"
"""A prey that controls its speed (``prey_action="turn_and_speed"``, up to the default
10 m/s; ``prey_obs_version=1``), trained on ``reactive`` as the best response to
``SHIPPED_POLICY`` (``evaluate --best-response``, 10 M prey steps): it escapes by stopping."""
SHIPPED_SELFPLAY_SPEED_TEAM = SHIPPED_DIR / "selfplay_team_speed_v1"
"""A self-play team (three pursuers) against preys that control their speed
(``prey_action="turn_and_speed"``, ``prey_obs_version=1``): started from ``SHIPPED_POLICY``
retrained on the recipe ``ppo_stopping.yml`` (preys that stand and crawl besides the moving
ones), then rounds of self-play against learned preys started from ``SHIPPED_SPEED_PREY`` and
the four scripted ones (docs/environments/prey.md)."""
SHIPPED_PSRO_TEAM = SHIPPED_DIR / "psro_team_v1"
"""A team against preys that control their speed (``prey_action="turn_and_speed"``,
``prey_obs_version=1``; any team size) from no trained team: cloned from
``cooperative_feedforward``, then trained by PPO (recipe ``ppo_clone_pool.yml``) against a pool
of the scripted preys and the best-response preys of earlier teams (steps of PSRO,
docs/environments/prey.md): the best worst-case capture measured."""
SHIPPED_MEMORY_TEAM = SHIPPED_DIR / "ppo_memory_v1"
"""The shipped team with memory (recipe ``ppo_memory.yml`` version 1: ``obs_history`` 4, sensing
delay 0-3 periods and dropout 0-0.5 drawn per training episode)."""
