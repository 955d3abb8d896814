"""Offline tool of the salamander project: `python -m salamander_train <command>`."""
