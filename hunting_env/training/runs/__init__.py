"""A training run's files and a run as a policy: the record ``run.json`` (``record.py``), files
written whole (``atomic.py``), plain torch actors (``weights.py``), a recurrent policy's memory
(``episode_memory.py``), a run of any backend loaded as a batched policy (``policy.py``) and
opponents or teammates by name or run folder (``resolve.py``)."""
