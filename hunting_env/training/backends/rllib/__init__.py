"""RLlib (its own virtual environment, since ``ray[rllib]`` pins gymnasium 1.2.2): PPO with one
shared module (``train.py``), the samplers' environments (``env.py``) and the exported actor
(``actor.py``), which the benchmark plays without Ray."""
