"""A team's first policy cloned from a scripted one: DAgger before PPO (a recipe's ``clone``).

A recipe with a ``clone`` section starts its fresh PPO policy as the scripted team it names
(``cooperative_feedforward``, say) instead of at random. Behaviour cloning by DAgger (Ross et
al., 2011): the first round's episodes are driven by the scripted team, every later round's by
the policy as it stands (its mean action), and every step of every round is labelled with the
scripted team's action; after each round the policy's mean (clipped to the action range, as the
environment clips it) is fitted to the labels of all rounds so far by least squares, and its
critic to the discounted returns of that round's episodes (the rewards as PPO sees them,
normalised), so that PPO's first updates start from a critic of the policy they change. The
policy's spread stays the recipe's ``log_std_init``. The episodes are the run's own training
episodes, so the clone sees the mixture PPO then trains on.

``imitation`` (the ecosystem's library for this) pins gymnasium 0.29 and Stable-Baselines3 2.2,
which this package is past; the loop is short enough to keep here.

Recipe keys, all but ``policy`` optional::

    clone: {policy: cooperative_feedforward, rounds: 8, steps: 256, epochs: 10,
            batch_size: 4096, learning_rate: 1.0e-3}
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from hunting_env.baselines.registry import make_policy

DEFAULTS = {"rounds": 8, "steps": 256, "epochs": 10, "batch_size": 4096, "learning_rate": 1e-3}


@dataclass(frozen=True)
class CloneSettings:
    """A recipe's ``clone`` section, checked."""

    policy: str
    """The scripted team, by name (``hunting_env.baselines.POLICIES``) or ``MODULE:CALLABLE``."""
    rounds: int = DEFAULTS["rounds"]
    """DAgger rounds; the first is driven by the scripted team, the others by the policy."""
    steps: int = DEFAULTS["steps"]
    """Steps of every training episode slot per round."""
    epochs: int = DEFAULTS["epochs"]
    """Passes over all the labels so far after each round."""
    batch_size: int = DEFAULTS["batch_size"]
    learning_rate: float = DEFAULTS["learning_rate"]

    @classmethod
    def from_hyperparams(cls, section, where: str) -> CloneSettings | None:
        """The settings of a recipe's ``clone`` (``None`` for none); a ``ValueError`` naming
        ``where`` and what is allowed if it is malformed."""
        if section is None:
            return None
        allowed = f"allowed: {{policy: NAME, {', '.join(f'{k}: ...' for k in DEFAULTS)}}}"
        if not isinstance(section, dict) or not isinstance(section.get("policy"), str):
            raise ValueError(f"{where} clone={section!r}; {allowed} with NAME a scripted policy")
        unknown = set(section) - {"policy", *DEFAULTS}
        if unknown:
            raise ValueError(f"{where} clone has unknown keys {sorted(unknown)}; {allowed}")
        for key, value in section.items():
            if key == "policy":
                continue
            kind = float if key == "learning_rate" else int
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value <= 0:
                raise ValueError(f"{where} clone.{key}={value!r}; allowed: a number > 0")
            if kind is int and value != int(value):
                raise ValueError(f"{where} clone.{key}={value!r}; allowed: an integer >= 1")
        typed = {k: v if k == "policy" else type(DEFAULTS[k])(v) for k, v in section.items()}
        return cls(**typed)


class ScriptedLabels:
    """The scripted team's actions for the rows of a training env: each row labelled by the
    team made for its own configuration (the scales of the observation differ between the
    configurations of a mixture)."""

    def __init__(self, name: str, configs: list, config_index: np.ndarray) -> None:
        self.teams = [make_policy(name, config) for config in configs]
        self.rows = [np.flatnonzero(config_index == k) for k in range(len(configs))]

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        labels = np.empty((len(obs), 2), dtype=np.float32)
        for team, rows in zip(self.teams, self.rows):
            if rows.size:
                labels[rows] = team(obs[rows])
        return labels


def discounted_returns(rewards, dones, last_values, gamma: float) -> np.ndarray:
    """``G_t = r_t + gamma (1 - done_t) G_{t+1}`` over ``(T, N)`` rewards, with the critic's
    values of the observations after the last step as ``G_T``."""
    returns = np.empty_like(rewards)
    following = last_values
    for t in range(len(rewards) - 1, -1, -1):
        following = rewards[t] + gamma * (1.0 - dones[t]) * following
        returns[t] = following
    return returns


def clone_into(model, env, configs: list, settings: CloneSettings, seed: int) -> dict:
    """Fit ``model``'s policy (SB3 PPO) to ``settings.policy`` by DAgger on ``env`` (the run's
    training env, whose rows play ``configs``); returns the record of the cloning."""
    import torch

    policy = model.policy
    labels = ScriptedLabels(settings.policy, configs, np.asarray(env.get_attr("config_index")))
    optimiser = torch.optim.Adam(policy.parameters(), lr=settings.learning_rate)
    generator = torch.Generator().manual_seed(seed)
    # the scripted team reads the observations as they are; the policy reads them as PPO
    # gives them (normalised where the recipe normalises them), with the statistics of the fit
    original = getattr(env, "get_original_obs", None)
    normalise = getattr(env, "normalize_obs", lambda obs: obs)
    env.seed(seed)
    obs = env.reset()
    raw_inputs, targets, history = [], [], []
    began = time.perf_counter()
    for k in range(settings.rounds):
        seen, rewards, dones = [], [], []
        for _ in range(settings.steps):
            raw = original() if original is not None else obs
            label = labels(raw)
            seen.append(raw)
            targets.append(label)
            actions = label if k == 0 else mean_actions(policy, obs)
            obs, reward, done, _ = env.step(actions)
            rewards.append(reward)
            dones.append(done.astype(np.float64))
        raw_inputs += seen
        with torch.no_grad():
            last = policy.predict_values(torch.as_tensor(obs, dtype=torch.float32))
        last = last.numpy()[:, 0]
        returns = discounted_returns(np.array(rewards), np.array(dones), last, model.gamma)
        inputs = normalise(np.concatenate(raw_inputs))
        this_round = normalise(np.concatenate(seen))
        losses = fit(policy, optimiser, inputs, targets, this_round, returns, settings, generator)
        history.append({"round": k + 1, "labels": len(inputs), **losses})
    return {
        **dataclasses.asdict(settings),
        "rounds_fitted": history,
        "seconds": time.perf_counter() - began,
    }


def mean_actions(policy, obs: np.ndarray) -> np.ndarray:
    """The policy's mean action, clipped to the action range (what the environment plays)."""
    import torch

    with torch.no_grad():
        mean = policy.get_distribution(torch.as_tensor(obs, dtype=torch.float32)).distribution.mean
    return mean.clamp(-1.0, 1.0).numpy()


def fit(policy, optimiser, inputs, targets, seen, returns, settings, generator) -> dict:
    """``settings.epochs`` passes of least squares: the clipped mean action on every label so
    far (``inputs``, ``targets``), the critic on this round's returns (``seen``, ``returns``);
    the mean squared errors of the last pass."""
    import torch

    obs = torch.as_tensor(inputs, dtype=torch.float32)
    wanted = torch.as_tensor(np.concatenate(targets), dtype=torch.float32)
    value_obs = torch.as_tensor(seen, dtype=torch.float32)
    value_target = torch.as_tensor(returns.reshape(-1), dtype=torch.float32)
    batches = max(1, len(obs) // settings.batch_size)
    for _ in range(settings.epochs):
        action_batches = torch.randperm(len(obs), generator=generator).chunk(batches)
        value_batches = torch.randperm(len(value_obs), generator=generator).chunk(batches)
        action_total = value_total = 0.0
        for b, rows in enumerate(action_batches):
            value_rows = value_batches[b % len(value_batches)]
            mean = policy.get_distribution(obs[rows]).distribution.mean.clamp(-1.0, 1.0)
            action_loss = ((mean - wanted[rows]) ** 2).mean()
            values = policy.predict_values(value_obs[value_rows])[:, 0]
            value_loss = ((values - value_target[value_rows]) ** 2).mean()
            optimiser.zero_grad()
            (action_loss + value_loss).backward()
            optimiser.step()
            action_total += action_loss.item() / len(action_batches)
            value_total += value_loss.item() / len(action_batches)
    return {"action_mse": action_total, "value_mse": value_total}
