"""BenchMARL (its own virtual environment): hunting-env as a BenchMARL task (``task.py``), a
run's settings, callbacks and exported actor (``experiment.py``) and that actor played without
BenchMARL (``policy.py``). The runs' results on the evaluation suite are tabulated in the main
environment by :mod:`hunting_env.training.evaluation.benchmarl_runs`."""
