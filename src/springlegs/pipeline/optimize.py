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

Trials are slots 0 .. trials-1; worker w of W runs the slots s with s % W == w that have
no complete trial (so every run, of any number of workers, ends with exactly ``trials``
complete trials, and a rerun continues). A slot whose trial is still RUNNING when its
worker starts belonged to a worker that died (Snakemake never runs one worker twice at a
time): the trial is told FAIL and its parameters are queued again. A database storage
also has Optuna's heartbeat, which fails and requeues a dead worker's trial while the
others run.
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
from .config import ConfigError, check_speeds, leg_sweep_params, speed_values, speeds

#: search family -> the model whose spring it draws
FAMILIES = {"knee": "segmented", "leg": "slip"}
#: the paper's reference leg of a family, compared at the design's own beta0
REFERENCE_MODEL = {"knee": "jcurve", "leg": "slip"}
#: the default storage: an SQLite file in the study's own results directory
DEFAULT_STORAGE = "sqlite:///results/optimize/search.db"
#: a JournalStorage with a file backend: ``journal:PATH`` (a shared filesystem's file)
JOURNAL_PREFIX = "journal:"
#: Optuna's heartbeat on a database storage [s]: a trial whose worker has not beaten for
#: GRACE seconds is failed and queued again by the next trial of any worker
HEARTBEAT, GRACE = 20, 60
#: the columns of trials.csv before the parameters (a trial's time stays in the storage:
#: the table is the same bytes for the same trials)
TRIAL_COLUMNS = ("trial", "slot", "worker", "retry_of")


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
    for k in ("trials", "workers"):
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
    and the sampler's draws depend on (so another space, grid or seed is another study,
    and ``trials``, ``workers``, the storage, or a coordinate no objective reads, can change
    and the search continue)."""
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
    return f"{s['family']}-{_hash(what)}"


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
    ``journal:PATH``, else an RDBStorage with the heartbeat (HEARTBEAT, GRACE), whose
    stale trials are queued again."""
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
    return optuna.storages.RDBStorage(
        spec,
        heartbeat_interval=HEARTBEAT,
        grace_period=GRACE,
        heartbeat_stale_trial_callback=optuna.storages.RetryHeartbeatStaleTrialCallback(),
        **kw,
    )


def _study(config: dict, s: dict, storage, sampler=None):
    import optuna

    return optuna.create_study(
        study_name=study_name(config, s),
        storage=storage,
        sampler=sampler,
        directions=["maximize"] * len(s["objectives"]),
        load_if_exists=True,
    )


def create_study(config: dict) -> dict:
    """Make the search's study in its storage (or load it, on a rerun) before any worker
    starts (two workers making one SQLite schema at once would collide). Returns its
    record: study name, storage, trials complete."""
    from optuna.trial import TrialState

    _quiet_optuna()
    s = settings(config)
    study = _study(config, s, open_storage(s["storage"]))
    done = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    return {"study": study.study_name, "storage": s["storage"], "complete": len(done)}


def _quiet_optuna() -> None:
    import warnings

    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    # the heartbeat and its retry callback are marked experimental: said in the docs
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)


def run_worker(config: dict, worker: int, threads: int | None = None, progress=True) -> dict:
    """Worker ``worker`` of the search: recovers its slots' dead trials, then runs a trial
    for each of its slots with no complete one. Returns its record (study, storage, the
    trials it ran, the threads its maps ran on: None, all)."""
    import optuna
    from optuna.trial import TrialState
    from tqdm import tqdm

    _quiet_optuna()
    s = settings(config)
    n, w = s["trials"], s["workers"]
    storage = open_storage(s["storage"])
    study = _study(config, s, storage)
    mine = {k for k in range(n) if k % w == worker}
    done, retried = set(), []
    for t in study.get_trials(deepcopy=False):
        slot = t.user_attrs.get("slot")
        if t.state == TrialState.COMPLETE:
            done.add(slot)
        elif t.state == TrialState.RUNNING and slot in mine:  # its worker died
            study.tell(t.number, state=TrialState.FAIL, skip_if_finished=True)
            study.enqueue_trial(t.params, user_attrs={"retry_of": t.number})
            retried.append(t.number)
    todo = sorted(mine - done)
    # a worker's draws depend on the seed, its index and the trials already complete, so
    # that a rerun never repeats the draws of the run it continues
    seed = int(np.random.SeedSequence([s["seed"], worker, len(done)]).generate_state(1)[0])
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=s["startup_trials"])
    study = _study(config, s, storage, sampler)
    who = {"worker": worker, "host": socket.gethostname(), "pid": os.getpid()}
    ran = []

    def objective(trial, slot):
        for k, v in {**who, "slot": slot}.items():
            trial.set_user_attr(k, v)
        ran.append(trial.number)
        suggest(trial, s)
        t0 = time.perf_counter()
        values, bounds = evaluate(config, s, design_of(trial.params, s), threads)
        trial.set_user_attr("seconds", round(time.perf_counter() - t0, 3))
        trial.set_user_attr("bounds", list(bounds))
        return [values[o] for o in s["objectives"]]

    bar = tqdm(todo, f"search worker {worker}", unit="trial", file=sys.stderr, disable=not progress)
    for slot in bar:
        study.optimize(lambda t, slot=slot: objective(t, slot), n_trials=1, gc_after_trial=False)
    return {
        "study": study.study_name,
        "storage": s["storage"],
        "worker": worker,
        "threads": threads,
        "slots": todo,
        "trials": ran,
        "recovered": retried,
    }


def complete_trials(config: dict, s: dict) -> list[dict]:
    """The search's complete trials of slots 0 .. trials-1, by trial number: ``trial``,
    ``slot``, ``worker``, ``retry_of``, ``params``, ``values`` (objective -> value;
    stable cells as int) and ``bounds`` (the objectives whose value is a lower bound)."""
    from optuna.trial import TrialState

    _quiet_optuna()
    study = _study(config, s, open_storage(s["storage"]))
    out = []
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        slot = t.user_attrs.get("slot")
        if slot is None or slot >= s["trials"]:
            continue
        values = dict(zip(s["objectives"], t.values, strict=True))
        if "stable_cells" in values:
            values["stable_cells"] = int(values["stable_cells"])
        out.append(
            {
                "trial": t.number,
                "slot": slot,
                "worker": t.user_attrs.get("worker"),
                # requeued by a worker's recovery, or by the heartbeat's callback
                "retry_of": t.user_attrs.get("retry_of", retried(t)),
                "params": dict(t.params),
                "values": values,
                "bounds": tuple(t.user_attrs["bounds"]),
            }
        )
    return sorted(out, key=lambda r: r["trial"])


def retried(trial) -> int | None:
    """The trial a heartbeat-stale retry runs again (Optuna's record of it), or None."""
    from optuna.storages import RetryHeartbeatStaleTrialCallback

    return RetryHeartbeatStaleTrialCallback.retried_trial_number(trial)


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
