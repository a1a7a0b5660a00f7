"""The training backends, one folder each: a backend's trainer, its models and its run format
together (docs/architecture.md). They are independent of one another: the run loader
(:mod:`hunting_env.training.runs.policy`) is the one place that knows every backend's runs."""
