"""Study configuration: validation (JSON schema + cross-field rules) and helpers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from ..errors import ParameterError
from ..metrics import grid_row
from ..models import BETA0_DEFAULT, check_leg
from ..simulate import Grid, Integrator, check_cells_fit, sweep_parameters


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


_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(path: str | Path) -> dict:
    """Parse a YAML file; ConfigError naming the file (and line) when it cannot."""
    try:
        with open(path) as fh:
            # libyaml's loader where PyYAML has it: the same documents, read faster at
            # every Snakemake start (BENCHMARKS.md)
            return yaml.load(fh, Loader=_LOADER)
    except OSError as e:
        raise ConfigError(f"{path}: cannot read ({e.strerror})") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise ConfigError(f"{path}: not valid YAML{where}: {problem}") from None


def _non_finite(obj, where=""):
    """Path of the first float in ``obj`` that is NaN or infinite, else None."""
    if isinstance(obj, float):
        return None if math.isfinite(obj) else (where or "(top level)", obj)
    items = (
        obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, list) else ()
    )
    for k, v in items:
        r = _non_finite(v, f"{where}.{k}" if where else str(k))
        if r:
            return r
    return None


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
    if "variants" in config:  # the key of earlier versions: say where it went
        raise ConfigError(
            "config key variants: now readings.noise (the tolerances) and readings.explain "
            "(the readings a finding tries), knob -> values one at a time, as the readings' "
            "own knobs (config/config.yaml)"
        )
    bad = _non_finite(config)  # YAML's .nan/.inf pass the schema's numeric bounds
    if bad:
        raise ConfigError(f"config key {bad[0]}: must be a finite number, got {bad[1]!r}")
    errors = sorted(validator.iter_errors(config), key=lambda e: (len(e.path), str(e.path)))
    if errors:
        # the deepest, most specific error first
        best = jsonschema.exceptions.best_match(errors)
        raise ConfigError(_describe(best))
    check_speeds(config["speeds"], "speeds")
    g = config["grid"]
    try:  # the bounds between keys are Grid's own checks, named after their key here
        Grid(**g)
    except ParameterError as e:
        raise _as_key("grid.", e) from None
    _library_checks(config)
    n_grid, n_speeds_all = g["n_k"] * g["n_alpha"], len(speeds(config))
    for key, n_speeds, what in (
        ("speeds_per_job", min(config["speeds_per_job"], n_speeds_all), "a sweep job"),
        ("speeds", n_speeds_all, "a merged sweep store"),
    ):
        try:
            check_cells_fit(n_speeds * n_grid, what)
        except ParameterError as e:
            raise ConfigError(
                f"config key {key} with grid.n_k x grid.n_alpha: {e.message}"
            ) from None
    if "design" in config:
        for leg_name in config["design"]["legs"]:
            c = config["configurations"].get(leg_name)
            if c is None and leg_name not in ("constant", "jcurve"):
                raise ConfigError(
                    f"config key design.legs: {leg_name!r} is neither a knee model (constant, "
                    "jcurve) nor a configuration"
                )
            if c is not None and c["model"] != "segmented":
                raise ConfigError(
                    f"config key design.legs: configuration {leg_name!r} has no knee spring "
                    "given as data (model segmented); name its model instead"
                )
        for b in design_beta0s(config):
            try:
                check_leg("jcurve", 1.0, b)
            except ParameterError as e:
                raise _as_key("design.", e) from None
    if config["claims_registry"] is not None:  # null: a study that checks no claims
        reg = Path(root) / config["claims_registry"]
        if not reg.is_file():
            raise ConfigError(f"config key claims_registry: no such file {str(reg)!r}")
    return config


#: library parameter names whose config key differs
_KEY_OF = {"spring_points": "spring.points", "interpolation": "spring.interpolation"}


def _as_key(prefix: str, err: ParameterError) -> ConfigError:
    """The library's 'NAME must be ...' as 'config key PREFIX.NAME: must be ...'."""
    return ConfigError(f"config key {prefix}{_KEY_OF.get(err.name, err.name)}: {err.message}")


def _library_checks(config: dict) -> None:
    """Build what the config describes (legs, integrators), so that the library's own
    checks apply, named after the config key."""
    try:
        Integrator(**config["integrator"])
    except ParameterError as e:
        raise _as_key("integrator.", e) from None
    readings = config.get("readings", {})
    for where, section in (("", readings), *((f"{g}.", readings.get(g, {})) for g in GROUPS)):
        for name, v in section.get("integrator", {}).items():
            try:
                Integrator(**v)
            except ParameterError as e:
                raise _as_key(f"readings.{where}integrator.{name}.", e) from None
    for section in ("configurations", "returnmaps"):
        for name, c in config[section].items():
            if c["model"] != "slip" and "beta0" not in c:
                # the library would take its default; a study names every knee angle
                raise ConfigError(
                    f"config key {section}.{name}.beta0: required for model "
                    f"{c['model']!r} (an angle in (0, 180) deg)"
                )
            beta0s = c.get("beta0")
            beta0s = beta0s if isinstance(beta0s, list) else [beta0s]
            mc = c.get("max_compression", config["max_compression"])
            for b in beta0s:
                try:
                    check_leg(
                        c["model"], c.get("k_tilde", 1.0), b, c.get("spring"), max_compression=mc
                    )
                except ParameterError as e:
                    raise _as_key(f"{section}.{name}.", e) from None


def speeds(config: dict) -> list[float]:
    """The sweep speeds v0 [m/s], start..stop inclusive."""
    return speed_values(config["speeds"])


def check_speeds(s: dict, key: str) -> None:
    """ConfigError naming config key ``key`` unless its speeds mapping ends at or above its
    start (the schema checks each value alone)."""
    if s["stop"] < s["start"]:
        raise ConfigError(
            f"config key {key}.stop: must be >= {key}.start ({s['start']}), got {s['stop']}"
        )


def speed_values(s: dict) -> list[float]:
    """The speeds v0 [m/s] of a speeds mapping (start, stop, step), start..stop inclusive."""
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


def batches(config: dict, names: list[str]) -> dict[str, list[str]]:
    """The configurations ``names`` in sweep jobs of at most ``configurations_per_job``
    (default 1) each, in their order: batch id -> names.

    A batch's id is its configuration's name, or ``first..last`` for several (on a
    cluster, where a job costs seconds of scheduling and two Snakemake starts, a few
    configurations per job finish sooner than one each; see profiles/slurm).
    """
    k = int(config.get("configurations_per_job", 1))
    out = {}
    for i in range(0, len(names), k):
        b = list(names[i : i + k])
        out[b[0] if len(b) == 1 else f"{b[0]}..{b[-1]}"] = b
    return out


#: trials a round of the spring search when ``optimize.round_size`` is not given
SEARCH_ROUND_SIZE = 50


def search_jobs(search: dict) -> list[tuple[int, int, list[int]]]:
    """The spring search's jobs (a config's ``optimize`` section): (round, worker, its
    trials) for every worker with trials in a round. Round r holds trials r * round_size ..
    (r + 1) * round_size - 1, and its worker w the trials s with s % workers == w."""
    n, workers = search["trials"], search["workers"]
    size = search.get("round_size", SEARCH_ROUND_SIZE)
    out = []
    for r in range(math.ceil(n / size)):
        span = range(r * size, min((r + 1) * size, n))
        for w in range(workers):
            slots = [k for k in span if k % workers == w]
            if slots:
                out.append((r, w, slots))
    return out


#: config keys that change no claim: how the work is split into jobs (never a result),
#: the design map, the readings study and the spring search (their own targets, which the
#: claims do not read;
#: the readings' ``noise`` and ``explain``, which check_claims reads, stay: :func:`study_of`)
JOB_LAYOUT_KEYS = (
    "speeds_per_job",
    "configurations_per_job",
    "design",
    "readings",
    "optimize",
)


#: keys of ``figures`` that only a figure reads (Fig. 6's speeds); Fig. 4's knee angles
#: stay in the study: they are the force table that Q1 reads
FIGURE_ONLY_KEYS = ("fig6_speeds",)


#: the readings the default run computes for check_claims (config ``readings``): ``noise``
#: sets the tolerances, ``explain`` the readings a finding tries
GROUPS = ("noise", "explain")


def study_of(config: dict) -> dict:
    """The study whose claims the report checks: the config less :data:`JOB_LAYOUT_KEYS`
    and :data:`FIGURE_ONLY_KEYS` (the report's config hash is this one's, so reruns with
    another job size, another design map or another Fig. 6 give the same report, and the
    drift check still compares it with the baseline)."""
    out = {k: v for k, v in config.items() if k not in JOB_LAYOUT_KEYS}
    groups = {g: config["readings"][g] for g in GROUPS if g in config.get("readings", {})}
    if groups:  # the readings check_claims computes stay (the readings study's do not)
        out["readings"] = groups
    if isinstance(out.get("figures"), dict):
        out["figures"] = {k: v for k, v in out["figures"].items() if k not in FIGURE_ONLY_KEYS}
    return out


def check_design(config: dict) -> None:
    """``design.k_tilde`` is a node of the study's k~ grid (the speed range is measured on
    that row, never the nearest) and ``design.v0`` [m/s] one of its speeds (the stable
    cells are counted there); ConfigError naming the key otherwise. Checked when the
    design map is asked for, so that a study's grid or speeds edit never fails on it."""
    try:
        grid_row(Grid(**config["grid"]).k_tilde, config["design"]["k_tilde"])
    except ValueError as e:
        raise ConfigError(f"config key design.k_tilde: {e} of config key grid") from None
    v0 = config["design"]["v0"]
    if float(v0) not in speeds(config):
        raise ConfigError(
            f"config key design.v0: {v0:g} m/s is not one of the swept speeds (config key speeds)"
        )


def check_own_directory(config: dict, repo, workdir) -> None:
    """A study that is not the repository's own (``config/config.yaml``, compared as
    :func:`study_of` sees it) does not run in the repository itself: its results would
    rewrite the paper's ``results/``. ConfigError with the command that gives it a
    directory of its own."""
    repo, workdir = Path(repo).resolve(), Path(workdir).resolve()
    paper = repo / "config" / "config.yaml"
    if workdir != repo or not paper.is_file():
        return
    if study_of(config) != study_of(load_yaml(paper)):
        raise ConfigError(
            "this config is not the paper's study (config/config.yaml) and would rewrite "
            "its results/: run it in a directory of its own, e.g. `snakemake -j2 -s "
            f"{repo / 'Snakefile'} -d studies/NAME --configfile FILE`"
        )


def study_beta0s(config: dict) -> list[float]:
    """Every knee angle [deg] the study draws (configurations, return maps, Fig. 4), sorted:
    the figures give each its own colour (``pipeline.styles.beta0_colors``)."""
    found = {float(b) for b in config["figures"]["fig4_beta0"]}
    found |= {float(c["beta0"]) for c in config["configurations"].values() if "beta0" in c}
    for rm in config["returnmaps"].values():
        found |= {float(b) for b in rm.get("beta0", [])}
    return sorted(found)


#: the leg keys that decide a Fig. 4 curve (not the compression bound or the integrator)
FIG4_LEG_KEYS = ("model", "beta0", "spring")


def fig4_extra_legs(config: dict) -> dict[str, dict]:
    """The configurations Fig. 4's model x ``figures.fig4_beta0`` curves do not draw: a
    spring given as data, or a built-in knee leg at another beta0. Name -> the keys of
    :data:`FIG4_LEG_KEYS` it sets (so that only an edit of those redraws Fig. 4)."""
    shown = {float(b) for b in config["figures"]["fig4_beta0"]}
    out = {}
    for name, c in config["configurations"].items():
        builtin = c["model"] in ("slip", "constant", "jcurve") and "spring" not in c
        if builtin and (c["model"] == "slip" or float(c.get("beta0", BETA0_DEFAULT)) in shown):
            continue
        out[name] = {k: c[k] for k in FIG4_LEG_KEYS if k in c}
    return out


def sweep_params(config: dict, name: str) -> dict:
    """Everything the values of configuration ``name``'s sweep depend on (the ``params``
    of its jobs, and what its store is checked against), as
    :func:`springlegs.simulate.sweep_parameters` gives it."""
    return leg_sweep_params(config, config["configurations"][name])


def leg_sweep_params(config: dict, c: dict) -> dict:
    """:func:`sweep_params` of a leg ``c`` (a configuration's mapping) in this study."""
    return sweep_parameters(
        c["model"],
        c.get("beta0"),
        Grid(**config["grid"]),
        config["max_steps"],
        config["y0"],
        Integrator(**config["integrator"]),
        c.get("max_compression", config["max_compression"]),
        c.get("spring"),
    )


def study_work(config: dict) -> list[tuple[str, dict, list[float]]]:
    """The study's steps-to-fall work: (name, :func:`sweep_params`, speeds [m/s]) per
    configuration, in the config's order (what the sweep jobs compute between them)."""
    v = speeds(config)
    return [(name, sweep_params(config, name), v) for name in config["configurations"]]


def design_beta0s(config: dict) -> list[float]:
    """The knee angles [deg] of the design map, start..stop inclusive."""
    b = config["design"]["beta0"]
    n = int(math.floor((b["stop"] - b["start"]) / b["step"] + 1e-9)) + 1
    return [float(v) for v in np.round(b["start"] + b["step"] * np.arange(n), 10)]


#: the name prefix of a design-map point's own sweep (``design-<spring>-<beta0>``)
DESIGN_PREFIX = "design-"


def design_points(config: dict) -> list[dict]:
    """The design map's sweeps: per knee spring of ``design.legs`` (a model, or the name of
    a configuration whose spring is given as data) and per knee angle, a dict with
    ``leg``, ``beta0`` [deg], ``name`` (the sweep's configuration name) and ``params``.

    A point whose sweep parameters equal a configuration of the study reuses that
    configuration (and its store): the main study's legs are the map's points at their
    knee angles, computed once.
    """
    if "design" not in config:
        return []
    import json

    known = {
        json.dumps(sweep_params(config, n), sort_keys=True): n for n in config["configurations"]
    }
    out = []
    for leg_name in config["design"]["legs"]:
        if leg_name in config["configurations"]:
            base = dict(config["configurations"][leg_name])
        else:
            base = {"model": leg_name}
        for b in design_beta0s(config):
            c = {**base, "beta0": b}
            params = leg_sweep_params(config, c)
            name = f"{DESIGN_PREFIX}{leg_name}-{b:g}".replace(".", "p")
            name = known.get(json.dumps(params, sort_keys=True), name)
            out.append({"leg": leg_name, "beta0": b, "name": name, "params": params})
    return out
