"""Checks of what users and learning algorithms pass in, with errors that say what was wrong."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hunting_env.model.prey import AGENT, prey_action_size
from hunting_env.observe.observation import obs_fields

ACTION_SHAPE = (2,)
"""A pursuer's action: normalised acceleration and turn rate."""
PREY_ACTION_SHAPE = (1,)
"""An agent prey's action: its normalised turn rate (``prey_action="turn"``); with
``prey_action="turn_and_speed"`` it is :data:`ACTION_SHAPE`, as a pursuer's
(:func:`prey_action_shape`)."""
_MEANING = {
    ACTION_SHAPE: "normalised acceleration and turn rate",
    PREY_ACTION_SHAPE: "normalised turn rate",
}


def prey_action_shape(prey_action: str) -> tuple[int]:
    """The shape of an agent prey's action under ``HuntingConfig.prey_action``."""
    return (prey_action_size(prey_action),)


def slot_indices(indices: Any, num_envs: int) -> np.ndarray:
    """Slots to reset as ``int64`` indices: integers, or a boolean mask of ``num_envs``
    (its true slots); ``ValueError`` for anything else (1.7 is no slot)."""
    array = np.asarray(indices)
    if array.dtype == bool:
        if array.shape != (num_envs,):
            raise ValueError(
                f"reset(indices=...) got a boolean mask of shape {array.shape}; allowed: a "
                f"mask of shape ({num_envs},) or slot indices"
            )
        return np.flatnonzero(array)
    if array.size and not np.issubdtype(array.dtype, np.integer):
        raise ValueError(
            f"reset(indices=...) got {indices!r}; allowed: integer slot indices 0..{num_envs - 1} "
            f"or a boolean mask of shape ({num_envs},)"
        )
    return array.astype(np.int64).reshape(-1)


def check_seed(value: Any, who: str = "seed") -> int | None:
    """A seed as a Python ``int`` (or ``None``); raises ``ValueError`` for anything else
    (floats, strings and booleans are not seeds, even when they look like one)."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{who}={value!r} is invalid; allowed: a non-negative integer or None")
    return int(value)


def slot_seeds(seed: Any, num_envs: int) -> list[int | None]:
    """One seed per slot of a batch: an int ``s`` gives slot ``k`` the seed ``s + k``; a
    sequence gives one seed (or ``None``) per slot; ``None`` gives fresh entropy to all."""
    if seed is None or isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
        first = check_seed(seed)
        return [None if first is None else first + k for k in range(num_envs)]
    if isinstance(seed, Sequence) and not isinstance(seed, str):
        seeds = [check_seed(value) for value in seed]
        if len(seeds) != num_envs:
            raise ValueError(f"got {len(seeds)} seeds for {num_envs} episodes")
        return seeds
    check_seed(seed)  # raises, naming the value
    return []


def _refuse_masked(value: Any, who: str) -> None:
    if isinstance(value, np.ma.MaskedArray):
        raise ValueError(
            f"{who}: a masked array; allowed: plain numbers (a mask would be silently dropped)"
        )


def action_array(value: Any, who: str, shape: tuple[int, ...] = ACTION_SHAPE) -> np.ndarray:
    """One agent's action as float64 of ``shape`` (a pursuer's :data:`ACTION_SHAPE`, or the
    prey's :data:`PREY_ACTION_SHAPE`); raises ``ValueError`` naming ``who``.

    Accepts anything numeric that numpy reads as that many numbers (lists, tuples, int or float
    arrays of any precision). Finite values out of ``[-1, 1]`` are allowed here and clipped
    later.
    """
    _refuse_masked(value, f"action for {who}")
    try:
        raw = np.asarray(value)
    except Exception as exc:  # numpy can raise almost anything on ragged or odd input
        raise ValueError(f"action for {who} cannot be read as numbers: {value!r} ({exc})") from None
    if raw.dtype.kind not in "iuf":
        raise ValueError(
            f"action for {who} has dtype {raw.dtype}; allowed: integer or floating numbers "
            f"of shape {shape}"
        )
    if raw.shape != shape:
        raise ValueError(
            f"action for {who} has shape {raw.shape}; allowed: {shape} ({_MEANING[shape]})"
        )
    action = raw.astype(np.float64)
    if not np.isfinite(action).all():
        raise ValueError(
            f"action for {who} is {action.tolist()}; allowed: finite numbers "
            "(values outside [-1, 1] are clipped)"
        )
    return action


def actions_by_agent(
    actions: Any,
    live_agents: Sequence[str],
    possible_agents: Sequence[str],
    prey_agent: str | None = None,
    prey_shape: tuple[int, ...] = PREY_ACTION_SHAPE,
) -> tuple[np.ndarray, np.ndarray | None]:
    """A dict of actions, one per live agent, as the pursuers' float64 ``(n, 2)`` and, when
    ``prey_agent`` (the last of ``possible_agents``) names an agent prey, its float64 action
    of ``prey_shape`` (:func:`prey_action_shape`; else ``None``)."""
    if prey_agent is None:
        batch = _every_agent_acts_with_an_array(actions, live_agents, possible_agents)
        if batch is not None:
            return batch, None
    _check_names(actions, live_agents, possible_agents)
    pursuers = [agent for agent in possible_agents if agent != prey_agent]
    out = np.zeros((len(pursuers), 2))
    for index, agent in enumerate(pursuers):
        if agent in actions:
            out[index] = action_array(actions[agent], repr(agent))
    if prey_agent is None:
        return out, None
    return out, action_array(actions[prey_agent], repr(prey_agent), prey_shape)


def _check_names(actions: Any, live_agents: Sequence[str], possible_agents: Sequence[str]) -> None:
    """``ValueError`` unless ``actions`` maps every live agent, and only live agents."""
    if not isinstance(actions, Mapping):
        raise ValueError(
            f"actions must be a dict from agent name to action, got {type(actions).__name__}"
        )
    live = set(live_agents)
    for agent in actions:
        if agent not in possible_agents:
            raise ValueError(f"unknown agent {agent!r}; agents are {list(possible_agents)}")
        if agent not in live:
            raise ValueError(f"agent {agent!r} has finished its episode; call reset()")
    if not live_agents:
        raise ValueError("the episode has ended (no live agents): call reset() before step()")
    missing = [agent for agent in live_agents if agent not in actions]
    if missing:
        raise ValueError(f"no action for agent(s) {missing}; every live agent must act")


def _every_agent_acts_with_an_array(
    actions: Any, live_agents: Sequence[str], possible_agents: Sequence[str]
) -> np.ndarray | None:
    """What learners pass, checked at once for the team: a dict with a numeric ``(2,)`` array
    for every agent, all live, all finite. ``None`` for anything else, which the per-agent
    checks then accept or refuse by name."""
    count = len(possible_agents)
    if type(actions) is not dict or len(actions) != count or len(live_agents) != count:
        return None
    values = [actions.get(agent) for agent in possible_agents]
    if not all(
        type(v) is np.ndarray and v.dtype.kind in "fiu" and v.shape == ACTION_SHAPE for v in values
    ):
        return None  # a missing agent (None) also lands here
    batch = np.array(values, dtype=np.float64)
    if not all(map(math.isfinite, batch.ravel().tolist())):
        return None
    return batch


def batch_actions(actions: Any, shape: tuple[int, ...], who: str = "actions") -> np.ndarray:
    """A whole batch of actions as float64 of ``shape``; raises ``ValueError`` if impossible."""
    _refuse_masked(actions, who)
    try:
        raw = np.asarray(actions)
    except Exception as exc:
        raise ValueError(f"{who} cannot be read as numbers ({exc})") from None
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"{who} have dtype {raw.dtype}; allowed: integer or floating numbers")
    if raw.size != int(np.prod(shape)):
        raise ValueError(f"{who} have shape {raw.shape}; allowed: {shape} (or that many numbers)")
    out = raw.astype(np.float64).reshape(shape)
    if not np.isfinite(out).all():
        bad = np.argwhere(~np.isfinite(out))[0].tolist()
        raise ValueError(
            f"{who} contain a non-finite value at index {bad}; allowed: finite numbers"
        )
    return out


def prey_action_batch(prey_actions: Any, num_envs: int, cfg: Any) -> np.ndarray | None:
    """A batch's prey actions as float64 ``(num_envs, 2)``, ``(acceleration, turn rate)``
    (the acceleration 0 where the prey only turns, ``cfg.prey_action="turn"``), or ``None``
    where the prey is scripted; ``ValueError`` for prey actions given to a scripted prey,
    missing for an agent prey, or of a wrong shape, dtype or value."""
    if cfg.prey_mode != AGENT:
        if prey_actions is not None:
            raise ValueError(
                f"prey_actions given, but the prey is scripted (prey_mode={cfg.prey_mode!r}); "
                "allowed: None, or prey_mode='agent'"
            )
        return None
    if cfg.prey_controls_speed:
        allowed = (
            f"({num_envs}, 2), one normalised (acceleration, turn rate) per episode "
            "(prey_action='turn_and_speed')"
        )
        shapes = ((num_envs, 2),)
    else:
        allowed = f"({num_envs},) or ({num_envs}, 1), one normalised turn rate per episode"
        shapes = ((num_envs,), (num_envs, 1))
    if prey_actions is None:
        raise ValueError(
            f"the prey is an agent (prey_mode='agent'): prey_actions are needed, {allowed}"
        )
    shape = np.shape(prey_actions)
    if shape not in shapes:
        raise ValueError(f"prey_actions have shape {shape}; allowed: {allowed}")
    if cfg.prey_controls_speed:
        return batch_actions(prey_actions, (num_envs, 2), "prey_actions")
    out = np.zeros((num_envs, 2))
    out[:, 1] = batch_actions(prey_actions, (num_envs,), "prey_actions")
    return out


def refuse_agent_prey(prey_mode: str, who: str) -> None:
    """``ValueError`` for an entry point ``who`` that drives the pursuers alone, when the prey
    is an agent and so needs actions of its own."""
    if prey_mode == AGENT:
        raise ValueError(
            f"{who} steps the pursuers only, but prey_mode='agent' makes the prey an agent "
            "that needs actions of its own: use hunting_env.envs.parallel_env (agent 'prey_0') or "
            "BatchedHunting.step(actions, prey_actions=...)"
        )


def check_render_mode(render_mode: str | None, allowed: list[str]) -> None:
    """``ValueError`` naming the allowed modes unless ``render_mode`` is one of them or None."""
    if render_mode is not None and render_mode not in allowed:
        raise ValueError(f"render_mode={render_mode!r} is invalid; allowed: {allowed} or None")


def check_num_envs(num_envs: Any, largest: int) -> None:
    """A batch size: an integer from 1 to ``largest``."""
    if (
        isinstance(num_envs, bool)
        or not isinstance(num_envs, (int, np.integer))
        or not 1 <= num_envs <= largest
    ):
        raise ValueError(
            f"num_envs={num_envs!r} is invalid; allowed: an integer from 1 to {largest:,} (each "
            "episode owns a random generator; for more, step several batches)"
        )


def check_one_layout(configs: Sequence, who: str, with_state: bool = False) -> None:
    """Configurations stepped as one batch observe the same fields in the same places (one
    policy reads them by position); ``with_state``, their global states have one size too
    (the communication graph's adjacency is in it unless it is all-to-all)."""
    layouts = list(dict.fromkeys(obs_fields(c) for c in configs))
    if len(layouts) > 1:
        differ = sorted(set(layouts[0]) ^ set(layouts[1])) or "their order"
        raise ValueError(
            f"{who}: the configurations observe different fields ({differ}); configurations of "
            "one batch need one layout: the same obs_version, obs_obstacles, arena or none, "
            "mixed team or not, obs_history and obs_last_actions"
        )
    if with_state and len({c.comm_graph == "all" for c in configs}) > 1:
        raise ValueError(
            f"{who}: the configurations' global states differ in size (comm_graph "
            f"{sorted({c.comm_graph for c in configs})}: the adjacency is in the state unless "
            "the graph is 'all'); give every configuration all-to-all or none of them"
        )


def check_reconfiguration(old, new) -> None:
    """What ``BatchedHunting.reconfigure`` may not change between configurations ``old`` and
    ``new``: the shapes of its arrays, its observation and whether the prey is an agent. The
    error names the fields that would change them."""
    fixed = {  # what must stay, each with the fields it is read from
        "n_pursuers": new.n_pursuers != old.n_pursuers,
        "obs_distance_clip": new.obs_distance_clip != old.obs_distance_clip,
        "whether the prey is an agent (prey_mode='agent')": (new.prey_mode == AGENT)
        != (old.prey_mode == AGENT),
        "what the prey controls (prey_action)": new.prey_action != old.prey_action,
        "what the prey observes (prey_obs_version)": new.prey_obs_version != old.prey_obs_version,
        "what the prey observes (prey_obs_nearest)": new.prey_obs_nearest != old.prey_obs_nearest,
        # The world's geometry is fixed for running episodes: a smaller arena or larger
        # bodies would leave bodies inside a wall or an obstacle placed for the old one.
        "the world's geometry (obstacle_count)": new.obstacle_count != old.obstacle_count,
        "the world's geometry (arena_half_width)": new.arena_half_width != old.arena_half_width,
        "the world's geometry (robot_radius)": new.robot_radius != old.robot_radius,
        "the longest sensing delay (sensing_delay, sensing_delay_max)": (
            new.sensing_delay_range[1] != old.sensing_delay_range[1]
        ),
        "whether comm_graph is 'all' (the global state's size)": (
            (new.comm_graph == "all") != (old.comm_graph == "all")
        ),
    }
    changed = [what for what, differs in fixed.items() if differs]
    if obs_fields(new) != obs_fields(old):
        fields = [f for f in old.__dataclass_fields__ if getattr(old, f) != getattr(new, f)]
        changed.append(f"the observed fields (through {', '.join(fields)})")
    if changed:
        raise ValueError(
            f"reconfigure() cannot change {'; '.join(changed)}: they fix the shapes of the "
            "running episodes' arrays, their observation or their world; make a new "
            "environment for those"
        )
