"""Stable-Baselines3: PPO, SAC and RecurrentPPO over ``HuntingVecEnv`` (``train.py``), the
algorithms by name (``algorithms.py``) and the callbacks of a run (``callbacks.py``)."""
