"""What a training run is made of: the hyperparameter files' reader (``hyperparams.py``; the
files are ``hunting_env/training/hyperparams/*.yml``), the ``train`` command's options
(``arguments.py``), the tolerance curriculum (``curriculum.py``), where a run starts
(``starting_points.py``: a checkpoint or another run; ``imitate.py``: a clone of a scripted team)
and several seeds side by side (``side_by_side.py``)."""
