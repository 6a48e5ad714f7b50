"""Study configuration: validation (JSON schema + cross-field rules) and helpers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml


class ConfigError(ValueError):
    """A configuration (or claims registry) that cannot run; the message names the key."""


def _path(err) -> str:
    parts = [str(p) for p in err.absolute_path]
    return ".".join(parts) if parts else "(top level)"


def _describe(err) -> str:
    v = err.validator
    where = _path(err)
    if v == "additionalProperties":
        allowed = sorted(err.schema.get("properties", {}))
        extra = sorted(set(err.instance) - set(allowed))
        return (
            f"config key {where}: unknown key(s) {', '.join(map(repr, extra))}; "
            f"allowed: {', '.join(allowed) or '(none)'}"
        )
    if v == "enum":
        return f"config key {where}: {err.instance!r} is not one of {err.validator_value}"
    if v == "required":
        return f"config key {where}: {err.message}"
    desc = err.schema.get("description")
    hint = f" ({desc})" if desc else ""
    return f"config key {where}: {err.message}{hint}"


def load_yaml(path: str | Path) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def validate(config: dict, root: str | Path = ".", schema: str | Path | None = None) -> dict:
    """Validate ``config`` against the schema and the rules a schema cannot say.

    Raises ConfigError with a one-line message naming the key. Returns config.
    The claims registry is checked by ``paper_checks.claims.check_registry``.
    """
    import jsonschema

    if not isinstance(config, dict):
        raise ConfigError("config: expected a mapping of keys (is the file empty?)")
    schema = load_yaml(schema or Path(root) / "workflow" / "schemas" / "config.schema.yaml")
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: (len(e.path), str(e.path)))
    if errors:
        # the deepest, most specific error first
        best = jsonschema.exceptions.best_match(errors)
        raise ConfigError(_describe(best))
    for key in ("start", "stop", "step"):
        if not math.isfinite(config["speeds"][key]):
            raise ConfigError(
                f"config key speeds.{key}: must be finite, got {config['speeds'][key]!r}"
            )
    if config["speeds"]["stop"] < config["speeds"]["start"]:
        raise ConfigError(
            "config key speeds.stop: must be >= speeds.start "
            f"({config['speeds']['start']}), got {config['speeds']['stop']}"
        )
    g = config["grid"]
    if g["k_max"] <= g["k_min"]:
        raise ConfigError(
            f"config key grid.k_max: must be > grid.k_min ({g['k_min']}), got {g['k_max']}"
        )
    if g["alpha_max"] <= g["alpha_min"]:
        raise ConfigError(
            f"config key grid.alpha_max: must be > grid.alpha_min "
            f"({g['alpha_min']}), got {g['alpha_max']}"
        )
    for name, c in config["configurations"].items():
        if c["model"] != "slip" and "beta0" not in c:
            raise ConfigError(
                f"config key configurations.{name}.beta0: required for model "
                f"{c['model']!r} (an angle in (0, 180) deg)"
            )
    reg = Path(root) / config["claims_registry"]
    if not reg.is_file():
        raise ConfigError(f"config key claims_registry: no such file {str(reg)!r}")
    return config


def speeds(config: dict) -> list[float]:
    """The sweep speeds v0 [m/s], start..stop inclusive."""
    s = config["speeds"]
    n = int(math.floor((s["stop"] - s["start"]) / s["step"] + 1e-9)) + 1
    return [float(v) for v in np.round(s["start"] + s["step"] * np.arange(n), 10)]


def chunks(config: dict) -> list[list[float]]:
    """Speeds split into jobs of at most ``speeds_per_job``, interleaved.

    Job i takes every n-th speed from the i-th, so that slow (low) and fast (high)
    speeds mix and the jobs cost about the same.
    """
    v = speeds(config)
    n = -(-len(v) // config["speeds_per_job"])  # number of jobs
    return [v[i::n] for i in range(n)]


def sweep_params(config: dict, name: str) -> dict:
    """Everything a sweep job of configuration ``name`` depends on (its ``params``)."""
    c = config["configurations"][name]
    return {
        "model": c["model"],
        "beta0": c.get("beta0"),
        "max_compression": c.get("max_compression", config["max_compression"]),
        "grid": dict(config["grid"]),
        "max_steps": config["max_steps"],
        "y0": config["y0"],
        "integrator": dict(config["integrator"]),
    }
