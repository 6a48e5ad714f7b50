"""Every claim can fail on real outputs (issue 24 §2).

Each of the 19 claims of the registry is measured on the smoke study's stores, return maps
and force table, at coordinates the smoke study has (its speeds 5-10 m/s, its 8-point k~
grid, configurations whose smoke maps differ). Against its own measured value it holds;
a named, realistic perturbation of those outputs (a stable cell lost, a fixed point
raised, ...) then flips its verdict. No map here is made up: each perturbation edits a
real one.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from paper_checks.claims import measure
from paper_checks.providers import ResultsProvider
from paper_checks.verdicts import evaluate
from springlegs.pipeline.config import load_yaml

ROOT = Path(__file__).resolve().parents[1]
REGISTRY = load_yaml(ROOT / "paper_checks" / "claims.yaml")
NAMES = ["slip", "constant-115", "constant-165", "jcurve-115", "jcurve-165"]
MAPS = ["fig7a", "fig7b", "fig8", "fig7b-bound-0.35", "fig8-alpha0-50-58"]


class Perturbed:
    """A provider over real outputs with some of them edited: ``stable`` maps per
    (configuration, v0), return maps, the force table."""

    def __init__(self, real, stable=None, returnmap=None, forces=None, unswept=()):
        self.real = real
        self._stable = stable or {}
        self._rm = returnmap or {}
        self._forces = forces
        self._unswept = {float(v) for v in unswept}

    def protocol(self, name):
        return self.real.protocol(name)

    def speeds(self, name):
        """The real sweep's speeds less ``unswept``: a study that sweeps fewer speeds has
        the same cells at the others (each cell is its own simulation)."""
        return [v for v in self.real.speeds(name) if v not in self._unswept]

    def k_tilde(self):
        return self.real.k_tilde()

    def alpha0(self):
        return self.real.alpha0()

    def d_alpha(self):
        return self.real.d_alpha()

    def _stable_map(self, name, v0):
        """The real stable map, before the edits (a subclass counts it otherwise)."""
        return self.real.stable(name, v0).copy()

    def stable(self, name, v0, rows=None):
        st = self._stable_map(name, v0)
        edit = self._stable.get((name, float(v0)))
        if edit is not None:
            st = edit(st)
        return st if rows is None else st[list(rows)]

    def returnmap(self, name):
        rm = self.real.returnmap(name)
        return self._rm[name](copy.deepcopy(rm)) if name in self._rm else rm

    def forces(self):
        f = self.real.forces()
        return self._forces(f) if self._forces else f


# ------------------------------------------------------------------ realistic perturbations
def lose_cells(n):
    """The ``n`` stable cells of highest k~ row and alpha0 become unstable."""

    def edit(st):
        idx = np.flatnonzero(st.ravel())[::-1][:n]
        assert idx.size == n, "the real map has fewer stable cells than the perturbation"
        st.ravel()[idx] = False
        return st

    return edit


def lose_row(row):
    def edit(st):
        assert st[row].any()
        st[row] = False
        return st

    return edit


def lose_all(st):
    assert st.any()
    return np.zeros_like(st)


def lose_lowest_row(st):
    rows = np.flatnonzero(st.any(axis=1))
    st[rows[0]] = False
    return st


def lose_last_column(st):
    cols = np.flatnonzero(st.any(axis=0))
    st[:, cols[-1]] = False
    return st


def raise_fixed_point(alpha_or_beta, key, dy):
    def edit(rm):
        for c in rm["curves"]:
            if c[key] == alpha_or_beta:
                for fp in c["fixed_points"]:
                    fp["y"] += dy
        return rm

    return edit


def add_fixed_points(rm):
    """Each Fig. 7b curve without a fixed point gains a stable one where it is defined, the
    lower the speed the higher (the map the paper reports)."""
    curves = sorted(rm["curves"], key=lambda c: c["v0"])
    assert any(not c["fixed_points"] for c in curves)
    for rank, c in enumerate(curves):
        if not c["fixed_points"]:
            i = next(i for i, v in enumerate(c["y_next"]) if v is not None)
            y = c["y"][i] + 1e-3 * (len(curves) - rank)
            c["fixed_points"] = [{"y": y, "slope": 0.5, "stable": True, "stable_paper": True}]
    return rm


def raise_map(alpha0, dy):
    """One Fig. 8 curve's y_i+1 raised by ``dy`` [m] where it is defined."""

    def edit(rm):
        for c in rm["curves"]:
            if c["alpha0"] == alpha0:
                c["y_next"] = [None if v is None else v + dy for v in c["y_next"]]
        return rm

    return edit


def jcurve_scaled_below(split, factor):
    """The J-curve legs' forces below dl/l0 = ``split`` scaled by ``factor``."""

    def edit(f):
        x = np.asarray(f["compression"])
        for k in f:
            if k.startswith("jcurve-"):
                f[k] = list(np.where(x < split, np.asarray(f[k]) * factor, f[k]))
        return f

    return edit


#: the smoke study's grid: the claims counted on a grid are moved to it as to its speeds
SMOKE_GRID = load_yaml(ROOT / "config" / "smoke.yaml")["grid"]

# cid -> (the entry's fields moved to the smoke study's coordinates, the perturbation)
SMOKE = {
    "C1": ({"k_tilde": 28.5714, "paper_sweep": [5, 9]}, {("jcurve-115", 9.0): lose_row(4)}),
    "C2": ({"k_tilde": 42.8571, "paper_sweep": [5, 9]}, {("slip", 9.0): lose_row(6)}),
    "C3": ({"k_tilde": 42.8571, "paper_sweep": [5, 9]}, {("constant-115", 5.0): lose_row(6)}),
    "C4": ({}, {("jcurve-165", 9.0): lose_all}),
    "C5": ({}, {("jcurve-115", 7.0): lose_all}),
    "C6": ({"v0": 9, "grid": SMOKE_GRID}, {("constant-115", 9.0): lose_last_column}),
    "C7": ({"v0": 9, "grid": SMOKE_GRID}, {("jcurve-165", 9.0): lose_last_column}),
    "C8": ({"v0": 9, "grid": SMOKE_GRID}, {("slip", 9.0): lose_cells(1)}),
    "C9": ({"v0": 7, "grid": SMOKE_GRID}, {("jcurve-165", 7.0): lose_cells(1)}),
    "C10": ({"v0": 9, "grid": SMOKE_GRID}, {("slip", 9.0): lose_lowest_row}),
    "Q1": ({"beta0": [115]}, {"forces": jcurve_scaled_below(0.1, 5.0)}),
    "Q2": ({"speeds": [5, 9]}, {("jcurve-115", 7.0): lose_cells(1)}),
    "Q3": (
        {"speeds": [5, 9], "configurations": ["constant-165", "slip"]},
        {("constant-165", 9.0): lose_cells(2)},
    ),
    "Q4": (
        {"speeds": [7, 10], "configurations": ["constant-115", "constant-165"]},
        {("constant-115", 9.0): lose_lowest_row},
    ),
    "Q5": (
        {"speeds": [5, 9], "configurations": ["constant-165", "constant-115"]},
        {("constant-165", 7.0): lose_last_column},
    ),
    "Q6": (
        {"v0": 9, "configurations": ["constant-115", "jcurve-165"]},
        {("constant-115", 9.0): lose_cells(2)},
    ),
    "Q7": ({}, {"fig7a": raise_fixed_point(140.0, "beta0", 0.1)}),
    "Q8": ({}, {"fig7b": add_fixed_points}),
    "Q9": ({}, {"fig8": raise_map(52.0, 0.5)}),
}


#: cid -> the real outputs a claim is read on, where the smoke study's are censored for it:
#: every smoke leg is stable at its top speed, 10 m/s, where a highest stable speed is only a
#: lower bound (C4 is not evaluated there: see test_a_speed_claim_is_not_judged_where_...),
#: so C4 is read where both its legs fall at 10 m/s
SMOKE_BASE = {"C4": {("jcurve-115", 10.0): lose_all, ("jcurve-165", 10.0): lose_all}}


@pytest.fixture(scope="module")
def real(smoke_workflow):
    res = smoke_workflow.workdir / "results"
    return ResultsProvider(
        {n: res / "sweeps" / f"{n}.zarr" for n in NAMES},
        {m: res / "returnmaps" / f"{m}.json" for m in MAPS},
        res / "metrics" / "fig4_forces.csv",
    )


def perturbed(real, edits):
    stable = {k: v for k, v in edits.items() if isinstance(k, tuple)}
    rms = {k: v for k, v in edits.items() if isinstance(k, str) and k != "forces"}
    return Perturbed(real, stable, rms, edits.get("forces"))


def test_every_claim_has_a_perturbation():
    assert set(SMOKE) == set(REGISTRY)


@pytest.mark.parametrize("cid", sorted(SMOKE, key=lambda c: (c[0], int(c[1:]))))
def test_each_claim_holds_on_real_outputs_and_a_realistic_perturbation_flips_it(real, cid):
    fields, edits = SMOKE[cid]
    base_edits = SMOKE_BASE.get(cid, {})
    base = perturbed(real, base_edits)
    e = {**REGISTRY[cid], **fields}
    m = measure(base, cid, e)
    assert "not_evaluated" not in m, m.get("not_evaluated")
    # the claim as the smoke study measures it: published = measured
    e["published"] = m["measured"]
    if isinstance(e["published"], dict):
        e["rounding"] = 0
    assert evaluate({cid: e}, base, [])[cid]["verdict"] == "reproduced"
    after = evaluate({cid: e}, perturbed(real, {**base_edits, **edits}), [])[cid]
    assert after["verdict"] == "not reproduced", (m["measured"], after["measured"])
    assert after["finding"]


def test_an_exploration_is_judged_on_its_own_real_map_and_never_moves_the_verdict(real):
    """Q9's exploration (Fig. 8's map at steeper angles of attack): on the real smoke map
    the claim holds there; one of its curves raised by 5 cm, the exploration's statement
    flips and the finding says so, while the verdict, read on fig8 alone, stays."""
    e = {**REGISTRY["Q9"], "published": False}  # the smoke fig8 holds: "not reproduced"
    key = "the claim under exploration fig8-alpha0-50-58"
    base = evaluate({"Q9": e}, real, [])["Q9"]
    assert base["details"][key] == "holds"
    edited = perturbed(real, {"fig8-alpha0-50-58": raise_map(56.0, 0.05)})
    after = evaluate({"Q9": e}, edited, [])["Q9"]
    assert after["details"][key].startswith("does not hold (y_i+1 not lower on alpha0 = 56 ")
    assert after["verdict"] == base["verdict"] == "not reproduced"
    assert after["measured"] == base["measured"] is True
    assert "exploration fig8-alpha0-50-58: the claim does not hold" in after["finding"]
    assert "exploration fig8-alpha0-50-58: the claim holds" in base["finding"]


def test_a_claim_counted_on_the_paper_grid_is_not_judged_on_another(real):
    """C6-C10 count cells or spacings of the grid their published values were read on: on
    the smoke study's 8 x 8 grid they are not evaluated, naming both grids (C8 compared
    8 x 8 counts with the paper's 247 cells and said "not reproduced"); moved to the smoke
    grid they are measured (above), and so are they in grid-free units (the readings)."""
    for cid in ("C6", "C7", "C8", "C9", "C10"):
        e = {**REGISTRY[cid], "v0": SMOKE[cid][0]["v0"]}
        c = evaluate({cid: e}, real, [])[cid]
        assert c["verdict"] == "not evaluated", (cid, c["measured"])
        assert c["why"] == (
            "counted on this run's grid (8 k~ rows 0–50 x 8 alpha0 columns 30–90 deg), not "
            "on the one its published value was read on (64 k~ rows 0–50 x 64 alpha0 "
            "columns 30–90 deg)"
        )
        assert "not_evaluated" not in measure(real, cid, e, grid_free=True)


SPEED_CLAIMS = ("C1", "C2", "C3", "C4", "C5")


def _ends(cid, e, value):
    """The whole speeds [m/s] where a measured speed value's ends lie, low end first."""
    if value is None:
        return []
    return list(value) if e["kind"] == "speed_range" else [value]


@pytest.mark.parametrize("cid", SPEED_CLAIMS)
def test_a_speed_claim_is_not_judged_where_the_sweep_skips_the_speed_of_its_end(real, cid):
    """C1-C5 are whole m/s read on whole speeds: a study that does not sweep the speed where
    an end lies measures the next one swept instead. That value was judged against the
    published one ("not reproduced", a verdict about the study's step, not about the leg);
    now the claim is not evaluated, naming the speeds it skips, unless every speed they
    leave possible has the same verdict. An end at the sweep's top or bottom is censored
    (as before; a range has the paper's sweep, whose skipped speeds are open). C4 is read
    where both its legs fall at the smoke's top, 10 m/s (SMOKE_BASE): its ends are 9 m/s."""
    base = Perturbed(real, SMOKE_BASE.get(cid))
    e = {**REGISTRY[cid], **SMOKE[cid][0]}
    m = measure(base, cid, e)
    e["published"], e["rounding"] = m["measured"], 0
    interior = 0
    for name, value in m["measured"].items():
        swept = base.speeds(name)
        for end in _ends(cid, e, value):
            fewer = Perturbed(real, base._stable, unswept=[end])
            after = evaluate({cid: e}, fewer, [])[cid]
            assert after["verdict"] == "not evaluated", (name, end, after["measured"])
            if e["kind"] != "speed_range" and end in (swept[0], swept[-1]):
                assert "(censored)" in after["censored"][name]
                continue
            interior += 1
            assert after["measured"][name] != value  # the old rule's "not reproduced"
            assert f"not swept: {end:g} m/s, where the " in after["censored"][name]
            assert after["censored"][name].endswith(
                "is reproduced by some of them and not by others"
            )
    assert interior, "no end of the claim inside the sweep"


def test_a_highest_stable_speed_at_the_sweeps_top_is_not_judged_equal_to_a_published_one(real):
    """The paper's 92 m/s is the highest speed it found the J leg stable at (§2.4), not the
    top of a sweep, and a sweep that stops where the leg is still stable cannot confirm it:
    the leg may run faster. Every smoke leg is stable at its top speed, 10 m/s; C4
    published as 10 m/s was judged reproduced there ("censored alike"), and is now not
    evaluated. Where the legs fall at 10 m/s (SMOKE_BASE) a published 9 m/s is decided."""
    e = {**REGISTRY["C4"], "published": {"jcurve-115": 10.0, "jcurve-165": 10.0}}
    c = evaluate({"C4": e}, real, [])["C4"]
    assert c["measured"] == {"jcurve-115": 10.0, "jcurve-165": 10.0}
    assert c["verdict"] == "not evaluated"
    for name in e["published"]:
        assert c["censored"][name] == (
            "stable at the sweep's top, 10 m/s: the highest stable speed is at least that, "
            "and the published 10 m/s holds only if the leg is unstable above it, which the "
            "sweep does not reach (censored)"
        )
    e["published"] = {"jcurve-115": 9.0, "jcurve-165": 9.0}
    assert evaluate({"C4": e}, real, [])["C4"]["verdict"] == "not reproduced"  # at least 10
    assert evaluate({"C4": e}, Perturbed(real, SMOKE_BASE["C4"]), [])["C4"]["verdict"] == (
        "reproduced"
    )


@pytest.mark.parametrize("cid", SPEED_CLAIMS)
def test_a_speed_claim_still_fails_on_a_sweep_that_skips_speeds_it_does_not_depend_on(real, cid):
    """The same claims on a sweep without a speed none of their ends depends on (inside a
    range or beyond the paper's sweep, below a highest or above a lowest speed): judged as
    on the whole sweep, and the realistic perturbation of each still flips it (C5's: the
    lowest speed moves to one the sweep skips, and every speed left open is as far from the
    published one, so the verdict is decided all the same)."""
    fields, edits = SMOKE[cid]
    base_edits = SMOKE_BASE.get(cid, {})
    e = {**REGISTRY[cid], **fields}
    m = measure(Perturbed(real, base_edits), cid, e)
    e["published"], e["rounding"] = m["measured"], 0
    edited = {k[1] for k in edits if isinstance(k, tuple)}
    spare = []
    for name, value in m["measured"].items():
        ends = _ends(cid, e, value)
        swept = real.speeds(name)
        if e["kind"] == "speed_range":
            a, b = e["paper_sweep"]
            spare += [v for v in swept if ends[0] < v < ends[1] or not a <= v <= b]
        elif e["kind"] == "highest_speed":
            spare += [v for v in swept if v < ends[0]]
        else:
            spare += [v for v in swept if v > ends[0]]
    spare = sorted(set(spare) - edited)
    assert spare, f"{cid}: no speed to leave out"
    fewer = Perturbed(real, base_edits, unswept=spare[:1])
    assert evaluate({cid: e}, fewer, [])[cid]["verdict"] == "reproduced"
    stable = {k: v for k, v in edits.items() if isinstance(k, tuple)}
    after = Perturbed(real, {**base_edits, **stable}, unswept=spare[:1])
    after = evaluate({cid: e}, after, [])[cid]
    assert after["verdict"] == "not reproduced", after


class FewerSteps(Perturbed):
    """The smoke outputs as a study counting ``n`` steps (max_steps = n) would have them:
    a cell is stable when it survived ``n`` steps, the real stores' steps-to-fall >= n
    (the first n steps of a run are the same whatever it counts up to), then ``stable``'s
    edits as in :class:`Perturbed`."""

    def __init__(self, real, n, stable=None):
        super().__init__(real, stable)
        self.n = n

    def protocol(self, name):
        return {**self.real.protocol(name), "max_steps": self.n}

    def _stable_map(self, name, v0):
        return self.real.ds[name].steps.sel(v0=float(v0)).values >= self.n


PROTOCOL_CLAIMS = [c for c in SMOKE if "protocol" in REGISTRY[c]]


def test_a_claim_on_stable_cells_is_judged_only_under_the_papers_protocol(real):
    """Stable means 50 steps survived from a 1 m apex (§2.3). The smoke study counted to 10
    steps until now: judged against values counted to 50 (here the smoke's own at 50, moved
    to its coordinates), its claims on stable cells gave other verdicts; now each is not
    evaluated, naming both protocols. Q1 and Q7-Q9 read no stable cell and are judged."""
    assert real.protocol("slip") == {"max_steps": 50, "y0": 1.0} == REGISTRY["C1"]["protocol"]
    changed = []
    for cid in PROTOCOL_CLAIMS:
        base, ten = Perturbed(real, SMOKE_BASE.get(cid)), FewerSteps(real, 10, SMOKE_BASE.get(cid))
        e = {**REGISTRY[cid], **SMOKE[cid][0]}
        m = measure(base, cid, e)
        if "not_evaluated" in m:
            continue
        e["published"], e["rounding"] = m["measured"], 0
        assert evaluate({cid: e}, base, [])[cid]["verdict"] == "reproduced"
        c = evaluate({cid: e}, ten, [])[cid]
        assert c["verdict"] == "not evaluated", cid
        name = c["why"].split(":")[0]
        assert c["why"] == (
            f"{name}: a stable cell here is 10 steps survived from a 1 m apex, not the 50 "
            "steps survived from a 1 m apex its published value was counted with"
        )
        old = evaluate({cid: {k: v for k, v in e.items() if k != "protocol"}}, ten, [])[cid]
        if old["verdict"] != "reproduced":
            changed.append(cid)
    assert changed, "no claim judged otherwise on 10 steps"
    for cid in ("Q1", "Q7", "Q9"):
        e = {**REGISTRY[cid], **SMOKE[cid][0]}
        assert "protocol" not in e and "not_evaluated" not in measure(FewerSteps(real, 10), cid, e)


def fewer_curves(key, keep):
    """The map a study computing only the curves of ``key`` in ``keep`` would write (each
    curve is its own computation): the real map's other curves dropped, its spec so."""

    def edit(rm):
        rm["curves"] = [c for c in rm["curves"] if c[key] in keep]
        rm["spec"][key] = list(keep)
        return rm

    return edit


@pytest.mark.parametrize(
    "cid, edit, differs",
    [
        (
            "Q7",
            {"fig7a": fewer_curves("beta0", [115.0, 140.0])},
            "beta0 115/140, without the paper's 165",
        ),
        ("Q8", {"fig7b": fewer_curves("v0", [29.0])}, "v0 29, without the paper's 31"),
        ("Q9", {"fig8": fewer_curves("alpha0", [50.0, 52.0])}, None),
    ],
)
def test_a_return_map_claim_is_not_judged_on_a_map_without_the_papers_curves(
    real, cid, edit, differs
):
    """Q7-Q9 are about the maps of the paper's figures. The smoke study computed fig7a at
    two knee angles of the paper's three and fig7b at 29 m/s alone (the paper names 29 and
    31), and its Q7 and Q8 were judged on those; the same maps, cut out of the real ones,
    are now not evaluated, naming what they lack. Fig. 8 has "several alpha0": two are
    enough, and Q9 is judged on them."""
    e = {**REGISTRY[cid], **SMOKE[cid][0]}
    m = measure(real, cid, e)
    assert "not_evaluated" not in m
    fewer = Perturbed(real, returnmap=edit)
    after = measure(fewer, cid, e)
    if differs is None:
        assert "not_evaluated" not in after
        return
    assert after["not_evaluated"] == (
        f"{e['returnmap']} is computed at other coordinates than the paper's figure: {differs}"
    )
    old = measure(fewer, cid, {k: v for k, v in e.items() if k != "spec"})
    assert "not_evaluated" not in old  # what the old rule judged
