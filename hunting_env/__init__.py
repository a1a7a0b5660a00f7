"""hunting-env: cooperative hunting of a fleeing prey by car-like pursuers, as a PettingZoo and
Gymnasium benchmark, with the Lyapunov cooperative controller of the source paper as baseline.

>>> import hunting_env
>>> env = hunting_env.parallel_env(n_pursuers=3, prey_mode="reactive")
>>> observations, infos = env.reset(seed=0)
"""

from hunting_env import moved
from hunting_env.config import PREY_MODES, SCENARIOS, HuntingConfig
from hunting_env.core.batched import INFO_KEYS, BatchedHunting, BatchStep
from hunting_env.envs.constructors import (
    PETTINGZOO_ID,
    PETTINGZOO_ID_V1,
    PETTINGZOO_ID_V2,
    env,
    parallel_env,
    raw_env,
    register_pettingzoo,
)
from hunting_env.envs.gym_envs import (
    CentralizedHuntingEnv,
    PreyHuntingEnv,
    SinglePursuerHuntingEnv,
    register_envs,
)
from hunting_env.envs.parallel_env import PREY_AGENT, HuntingParallelEnv
from hunting_env.observe.observation import OBS_DIM, OBS_DIM_V1, OBS_FIELDS, OBS_FIELDS_V1

__version__ = "0.3.0"

register_envs()
register_pettingzoo()
moved.install()  # the module paths that 0.4 moved stay importable for one release

__all__ = [
    "INFO_KEYS",
    "PETTINGZOO_ID",
    "PETTINGZOO_ID_V1",
    "PETTINGZOO_ID_V2",
    "OBS_DIM",
    "OBS_DIM_V1",
    "OBS_FIELDS",
    "OBS_FIELDS_V1",
    "PREY_AGENT",
    "PREY_MODES",
    "SCENARIOS",
    "BatchStep",
    "BatchedHunting",
    "CentralizedHuntingEnv",
    "HuntingConfig",
    "HuntingParallelEnv",
    "PreyHuntingEnv",
    "SinglePursuerHuntingEnv",
    "env",
    "parallel_env",
    "raw_env",
    "register_envs",
    "register_pettingzoo",
]
