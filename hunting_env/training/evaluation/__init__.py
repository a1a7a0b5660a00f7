"""Evaluation: the scenario suite's scores and intervals (``scoring.py``, ``stats.py``), its
reports and learning curves (``report.py``, ``curves.py``), cross-play (``crossplay.py``) and
worst-case capture by best response (``best_response.py``). The ``evaluate`` command is
:mod:`hunting_env.training.evaluate`. Runs are played through the run loader only."""
