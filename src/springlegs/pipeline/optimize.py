"""The spring search (`snakemake -j2 optimize`, docs/methods.md §9): a seeded
multi-objective Optuna search over monotone springs, resumable and shared by workers.

A design is a spring curve given as data, ``pchip`` through (0, 0), points at the fixed
``interior_x`` and (1, 1), and for the knee family its knee angle beta0 [deg]:

* ``knee``: the knee spring of model ``segmented`` (the two-segment leg);
* ``leg``: the leg spring of model ``slip``.

The interior y values are monotone by construction: the trial draws one increment per
piece, ``dy1 .. dy(n+1)`` in [0, 1], and y_i is their running sum over their total (so the
curve ends at exactly 1). The objectives are ``springlegs.objectives``, on the study's
grid, integrator and fall bound, on the search's speeds (``optimize.speeds``, by default the
study's), at ``optimize.k_tilde`` and ``optimize.v0``.

Trials are slots 0 .. trials-1, run in rounds of ``round_size`` slots; worker w of W
runs the slots s of a round with s % W == w, one Snakemake job per round and worker, and
a round's jobs start when the round before is complete. The draw of slot s is a function
of the seed, s and the trials of a history fixed by slots, never by timing: every slot of
the earlier rounds and the worker's own earlier slots of the round (:func:`history`). So a
search is the same, trial for trial, run to run, for any number of workers and however
they interleave, and a rerun (after a killed job, or with more trials) continues exactly
as a search never interrupted. A trial is recorded in the storage only once complete.
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import sys
import time
from pathlib import Path

import numpy as np

from ..objectives import check_objectives, leg_objectives
from ..simulate import Grid
from .config import (
    SEARCH_ROUND_SIZE,
    ConfigError,
    check_speeds,
    leg_sweep_params,
    search_jobs,
    speed_values,
    speeds,
)

#: search family -> the model whose spring it draws
FAMILIES = {"knee": "segmented", "leg": "slip"}
#: the paper's reference leg of a family, compared at the design's own beta0
REFERENCE_MODEL = {"knee": "jcurve", "leg": "slip"}
#: the default storage: an SQLite file in the study's own results directory
DEFAULT_STORAGE = "sqlite:///results/optimize/search.db"
#: a JournalStorage with a file backend: ``journal:PATH`` (a shared filesystem's file)
JOURNAL_PREFIX = "journal:"
#: the columns of trials.csv before the parameters: ``trial`` is the slot (Optuna's own
#: trial number follows the order trials end in; it and a trial's time stay in the storage,
#: so the table is the same bytes for the same search)
TRIAL_COLUMNS = ("trial", "round", "worker")


def _hash(obj) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:12]


def settings(config: dict) -> dict:
    """The config's ``optimize`` section checked and completed (objectives in their
    canonical order, ``speeds`` the search's speeds [m/s] as a list, the storage's
    default); ConfigError naming the key otherwise."""
    s = dict(config["optimize"])
    key = "config key optimize."
    # the schema has the family and at least one interior x
    xs = [float(x) for x in s["interior_x"]]
    if not all(a < b for a, b in zip([0.0, *xs], [*xs, 1.0], strict=True)):
        raise ConfigError(
            f"{key}interior_x: must be one or more increasing x strictly inside (0, 1), got {xs}"
        )
    s["interior_x"] = xs
    if s["family"] == "knee":
        b = s.get("beta0")
        if not b or not 0 < b["low"] < b["high"] < 180:
            raise ConfigError(
                f"{key}beta0: family knee needs 0 < low < high < 180 [deg], got {b!r}"
            )
    try:
        s["objectives"] = list(check_objectives(s["objectives"]))
    except ValueError as e:
        raise ConfigError(f"{key}objectives: {e}") from None
    s.setdefault("round_size", SEARCH_ROUND_SIZE)
    for k in ("trials", "workers", "round_size"):
        if s[k] < 1:
            raise ConfigError(f"{key}{k}: must be >= 1, got {s[k]}")
    own = s.get("speeds")
    if own:
        check_speeds(own, "optimize.speeds")
    s["speeds"] = speed_values(own) if own else speeds(config)
    if "stable_cells" in s["objectives"] and float(s["v0"]) not in s["speeds"]:
        raise ConfigError(
            f"{key}v0: {s['v0']:g} m/s is not one of the search's speeds "
            f"(key {'optimize.speeds' if own else 'speeds'})"
        )
    if "speed_range" in s["objectives"]:
        from .. import metrics

        try:
            metrics.grid_row(Grid(**config["grid"]).k_tilde, s["k_tilde"])
        except ValueError as e:
            raise ConfigError(f"{key}k_tilde: {e} of config key grid") from None
    s["storage"] = s.get("storage") or DEFAULT_STORAGE
    check_storage(s["storage"])
    return s


def check_storage(spec: str) -> None:
    """A storage that cannot be opened, named before any work: a journal file or SQLite
    database whose directory cannot be made, or a URL SQLAlchemy cannot read."""
    key = "config key optimize.storage"
    if spec.startswith(JOURNAL_PREFIX) or spec.startswith("sqlite:///"):
        path = spec[len(JOURNAL_PREFIX) :] if spec.startswith(JOURNAL_PREFIX) else spec[10:]
        if not path:
            raise ConfigError(f"{key}: {spec!r} names no file")
        parent = Path(path).parent
        while not parent.exists():
            parent = parent.parent
        if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
            raise ConfigError(f"{key}: {spec!r} cannot be opened: {str(parent)!r} is not writable")
        return
    from sqlalchemy.engine import make_url
    from sqlalchemy.exc import ArgumentError

    try:
        make_url(spec)
    except ArgumentError:
        raise ConfigError(
            f"{key}: {spec!r} is neither {JOURNAL_PREFIX}PATH nor a database URL "
            "(sqlite:///FILE, postgresql://..., mysql://...)"
        ) from None


def study_name(config: dict, s: dict) -> str:
    """The Optuna study of a search: its family and a hash of everything a trial's values
    and draws depend on (so another space, grid, seed or job layout is another study, and
    ``trials``, the storage, or a coordinate no objective reads, can change and the
    search continue). With one worker a slot's history is every slot before it, whatever
    the rounds, so ``round_size`` is hashed only with two or more workers."""
    # the study's sweep settings (grid, steps, y0, integrator, fall bound), less the leg
    sweep = leg_sweep_params(config, {"model": "slip"})
    del sweep["model"], sweep["beta0"]
    keys = (
        "family",
        "interior_x",
        "beta0",
        "objectives",
        "k_tilde",
        "v0",
        "seed",
        "startup_trials",
    )
    # the row and speed of the coordinates only their objective reads (the highest speed
    # is the same from any row: objectives.leg_objectives)
    unread = {"k_tilde": "speed_range", "v0": "stable_cells"}
    keys = [k for k in keys if k not in unread or unread[k] in s["objectives"]]
    what = {k: s.get(k) for k in keys} | {"sweep": sweep, "speeds": s["speeds"]}
    what["record"] = ["values", "bounds"]  # what a trial records (user attribute "bounds")
    # a slot's draw: seeded by (seed, slot), from the history of :func:`history`
    what["draw"] = "slot"
    if s["workers"] > 1:
        what["layout"] = [s["workers"], s["round_size"]]
    return f"{s['family']}-{_hash(what)}"


def history(slot: int, s: dict) -> list[int]:
    """The slots whose trials slot ``slot``'s draw sees, in order: every slot of the rounds
    before its own, and its worker's own earlier slots of its round (with one worker,
    every slot before it); the rounds and workers are ``config.search_jobs``'s."""
    jobs = search_jobs(s)
    r, _, own = next(j for j in jobs if slot in j[2])
    return sorted([*(k for q, _, ks in jobs if q < r for k in ks), *(k for k in own if k < slot)])


def suggest(trial, s: dict) -> None:
    """Draw a trial's parameters (their names are the columns of trials.csv)."""
    if s["family"] == "knee":
        b = s["beta0"]
        trial.suggest_float("beta0", b["low"], b["high"], step=b.get("step"))
    for i in range(len(s["interior_x"]) + 1):
        trial.suggest_float(f"dy{i + 1}", 0.0, 1.0)


def design_of(params: dict, s: dict) -> dict:
    """A configuration (``model``, ``beta0``, ``spring``) from a trial's parameters."""
    dy = np.array([params[f"dy{i + 1}"] for i in range(len(s["interior_x"]) + 1)])
    total = float(dy.sum())
    y = np.cumsum(dy) / total if total > 0 else np.linspace(0, 1, dy.size + 1)[1:]
    pts = [
        [0.0, 0.0],
        *([x, float(v)] for x, v in zip(s["interior_x"], y[:-1], strict=True)),
        [1.0, 1.0],
    ]
    c = {"model": FAMILIES[s["family"]]}
    if s["family"] == "knee":
        c["beta0"] = round(float(params["beta0"]), 10)
    c["spring"] = {"points": pts, "interpolation": "pchip"}
    return c


def evaluate(
    config: dict, s: dict, configuration: dict, threads: int | None = None
) -> tuple[dict, tuple[str, ...]]:
    """The objectives of a leg (a configuration mapping) in this study, and those of them
    whose value is a lower bound (``objectives.leg_objectives``)."""
    return leg_objectives(
        leg_sweep_params(config, configuration),
        s["speeds"],
        s["k_tilde"],
        s["v0"],
        s["objectives"],
        threads,
    )


def open_storage(spec: str):
    """The Optuna storage of ``spec`` (:func:`settings`): a JournalStorage for
    ``journal:PATH``, else an RDBStorage."""
    import optuna

    if spec.startswith(JOURNAL_PREFIX):
        from optuna.storages.journal import JournalFileBackend

        path = Path(spec[len(JOURNAL_PREFIX) :])
        path.parent.mkdir(parents=True, exist_ok=True)
        return optuna.storages.JournalStorage(JournalFileBackend(str(path)))
    kw = {}
    if spec.startswith("sqlite:///"):
        Path(spec[10:]).parent.mkdir(parents=True, exist_ok=True)
        kw["engine_kwargs"] = {"connect_args": {"timeout": 120}}  # workers share one file
    return optuna.storages.RDBStorage(spec, **kw)


def _study(config: dict, s: dict, storage):
    import optuna

    return optuna.create_study(
        study_name=study_name(config, s),
        storage=storage,
        directions=["maximize"] * len(s["objectives"]),
        load_if_exists=True,
    )


def create_study(config: dict) -> dict:
    """Make the search's study in its storage (or load it, on a rerun) before any worker
    starts (two workers making one SQLite schema at once would collide). Returns its
    record: study name, storage, trials complete."""
    _quiet_optuna()
    s = settings(config)
    study = _study(config, s, open_storage(s["storage"]))
    return {"study": study.study_name, "storage": s["storage"], "complete": len(_by_slot(study))}


def _quiet_optuna() -> None:
    """Optuna's log at warnings only (no line per trial)."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)


def _by_slot(study) -> dict:
    """slot -> the study's first complete trial of that slot (FrozenTrial)."""
    from optuna.trial import TrialState

    out = {}
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        out.setdefault(t.user_attrs.get("slot"), t)
    return out


def draw(slot: int, s: dict, seen: list) -> tuple[dict, dict]:
    """The parameters of slot ``slot`` and their distributions: one ask of Optuna's TPE
    sampler (multi-objective; random for the first ``startup_trials`` of the history),
    seeded by (seed, slot), on an in-memory study of ``seen``, the complete trials of
    :func:`history` in slot order. A pure function of its inputs."""
    import optuna

    seed = int(np.random.SeedSequence([s["seed"], slot]).generate_state(1)[0])
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=s["startup_trials"])
    study = optuna.create_study(sampler=sampler, directions=["maximize"] * len(s["objectives"]))
    study.add_trials(seen)
    trial = study.ask()
    suggest(trial, s)
    return dict(trial.params), dict(trial.distributions)


def run_worker(
    config: dict, round_: int, worker: int, threads: int | None = None, progress=True
) -> dict:
    """Worker ``worker`` of round ``round_`` (``config.search_jobs``): a trial for each of its slots
    with none complete, each drawn (:func:`draw`) from its history, evaluated, and added
    to the storage complete. The rounds before must be complete. Returns its record
    (study, storage, round, worker, its slots, the slots it ran, the threads its maps ran
    on: None, all)."""
    import optuna
    from tqdm import tqdm

    _quiet_optuna()
    s = settings(config)
    mine = next((k for r, w, k in search_jobs(s) if (r, w) == (round_, worker)), [])
    study = _study(config, s, open_storage(s["storage"]))
    done = _by_slot(study)
    todo = [k for k in mine if k not in done]
    who = {"round": round_, "worker": worker, "host": socket.gethostname(), "pid": os.getpid()}
    bar = tqdm(
        todo, f"search round {round_} worker {worker}", unit="trial", file=sys.stderr,
        disable=not progress,
    )  # fmt: skip
    for slot in bar:
        seen = history(slot, s)
        missing = [k for k in seen if k not in done]
        if missing:
            raise RuntimeError(
                f"slot {slot}'s history has no complete trial of slot(s) {missing[:5]} in "
                f"{s['storage']} (study {study.study_name}): run the rounds before round "
                f"{round_} first (snakemake optimize does); if their records in "
                "results/optimize/workers/ say they ran, the storage was removed or replaced "
                "under them: remove results/optimize/ to run the search anew"
            )
        params, dists = draw(slot, s, [done[k] for k in seen])
        t0 = time.perf_counter()
        values, bounds = evaluate(config, s, design_of(params, s), threads)
        attrs = who | {
            "slot": slot,
            "seconds": round(time.perf_counter() - t0, 3),
            "bounds": list(bounds),
        }
        trial = optuna.trial.create_trial(
            params=params,
            distributions=dists,
            # floats, as the storage gives them back: a rerun's history is this one's
            values=[float(values[o]) for o in s["objectives"]],
            user_attrs=attrs,
        )
        study.add_trial(trial)
        done[slot] = trial
    return {
        "study": study.study_name,
        "storage": s["storage"],
        "round": round_,
        "worker": worker,
        "threads": threads,
        "slots": mine,
        "ran": todo,
    }


def complete_trials(config: dict, s: dict) -> list[dict]:
    """The search's complete trials of slots 0 .. trials-1, by slot: ``trial`` (the slot),
    ``round``, ``worker``, ``params``, ``values`` (objective -> value; stable cells as int)
    and ``bounds`` (the objectives whose value is a lower bound)."""
    _quiet_optuna()
    study = _study(config, s, open_storage(s["storage"]))
    out = []
    for slot, t in sorted((k, t) for k, t in _by_slot(study).items() if k is not None):
        if slot >= s["trials"]:
            continue
        values = dict(zip(s["objectives"], t.values, strict=True))
        if "stable_cells" in values:
            values["stable_cells"] = int(values["stable_cells"])
        out.append(
            {
                "trial": slot,
                "round": t.user_attrs["round"],
                "worker": t.user_attrs["worker"],
                "params": dict(t.params),
                "values": values,
                "bounds": tuple(t.user_attrs["bounds"]),
            }
        )
    return out


def dominates(a: dict, b: dict, objectives, b_bounds=()) -> bool:
    """Objective values ``a`` are surely at least ``b``'s in every objective and above in
    one. ``b_bounds``: the objectives where ``b``'s value is a lower bound (the sweep
    censors it), so that no value is surely at least ``b``'s there; ``a``'s own bounds
    only make ``a`` larger."""
    return (
        not set(b_bounds) & set(objectives)
        and all(a[o] >= b[o] for o in objectives)
        and any(a[o] > b[o] for o in objectives)
    )


def pareto_front(rows: list[dict], objectives) -> list[dict]:
    """The rows (each with ``values`` and ``bounds``) no other row surely dominates, in
    their order."""
    return [
        r
        for r in rows
        if not any(
            dominates(q["values"], r["values"], objectives, r["bounds"]) for q in rows if q is not r
        )
    ]
