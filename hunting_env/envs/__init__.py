"""The faces of the batched core in each ecosystem's API: PettingZoo (parallel and AEC),
Gymnasium's single-agent views, Stable-Baselines3's ``VecEnv``, TorchRL's ``EnvBase``; and their
rendering (pygame frames, GIF/MP4 videos).

Environments take their opponents and teammates as batched callables (or the name of a scripted
policy of :mod:`hunting_env.baselines`); a trained run's folder is loaded above them
(:func:`hunting_env.training.runs.resolve.team_policy`, the command line).
"""
