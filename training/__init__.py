"""Training and evaluation of learned pursuers (see training/README.md)."""
