"""Errors of the translation package."""


class ModelLoadError(RuntimeError):
    """A model folder, hub id or base model could not be loaded (the message says why)."""
