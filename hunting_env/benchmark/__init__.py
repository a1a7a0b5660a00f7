"""The benchmark (``hunting-env benchmark``): a suite played by one method under the one
protocol (:mod:`.play`), the results files and their schema (:mod:`.results`), and the
leaderboard built from results files with rliable's interval estimates (:mod:`.report`).

The suites and tasks themselves are data, in ``hunting_env.config.tasks``; docs/benchmark/README.md
describes the tiers, the protocol and how to report a result.
"""
