"""The configuration layer: one frozen, validated :class:`HuntingConfig` made of the
:data:`SECTIONS`, the named scenarios, and the configuration as command-line options.

It stands above the model and the observation, whose vocabularies (the prey's behaviours, the
communication graphs, the observed fields) it checks its values against; the layers below read
a configuration by attribute and name its type only in annotations.
"""

from hunting_env.config.checks import COMM_GRAPHS, MAX_REWARD_WEIGHT
from hunting_env.config.hunting_config import HuntingConfig, field_names, make_config
from hunting_env.config.scenarios import PAPER_SETUP, PAPER_UNBOUNDED, SCENARIOS
from hunting_env.config.sections import (
    OBS_VERSIONS,
    REWARD_SHARING,
    SECTIONS,
    SLOT_ASSIGNMENTS,
    START_MODES,
)
from hunting_env.model.prey import PREY_MODES

__all__ = [
    "COMM_GRAPHS",
    "MAX_REWARD_WEIGHT",
    "OBS_VERSIONS",
    "PAPER_SETUP",
    "PAPER_UNBOUNDED",
    "PREY_MODES",
    "REWARD_SHARING",
    "SCENARIOS",
    "SECTIONS",
    "SLOT_ASSIGNMENTS",
    "START_MODES",
    "HuntingConfig",
    "field_names",
    "make_config",
]
