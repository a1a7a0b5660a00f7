"""TorchRL: MAPPO and IPPO over the native batched environment (``train.py``), the networks
(``networks.py``, ``memory.py`` for the GRU), a run as a policy (``models.py``), the settings
read from a recipe (``settings.py``) and a run's files (``files.py``)."""
