"""The library's refusal of a parameter's value, carrying the parameter's name, so that the
CLI can name the option that sets it and the workflow the config key (no message parsing)."""

from __future__ import annotations


class ParameterError(ValueError):
    """Parameter ``name`` (the library's keyword: ``y_max``, ``spring_points``, ``grid``...)
    has a value the library refuses; ``message`` says why, without the name. ``str()`` is
    the name, ``sep`` and the message: ``"y_max must be ..."``, ``"out: the directory ..."``.
    """

    def __init__(self, name: str, message: str, sep: str = " "):
        super().__init__(f"{name}{sep}{message}")
        self.name = name
        self.message = message
