"""Speed measurements (``hunting-env speed``): the environment's throughput against its
anchors in one process on one core (``throughput.py``), and the pieces it measures
(TorchRL collection, the world's costs, PPO's share of the environment, a soak run). Not the
benchmark of learned policies, which is :mod:`hunting_env.benchmark`."""
