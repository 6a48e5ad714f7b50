"""An independent reference of the apex-to-apex step with scipy's solve_ivp.

Written from docs/methods.md §1-2 without using springlegs' equations: the
knee angle by the law of cosines (paper eq. 13-14), the J polynomial fitted
through Table 1, the force by eq. 10 in its l/(L^2 sin beta) form, and every
fall as a solve_ivp event function.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

M, G, L0 = 80.0, 9.81, 1.0

#: Table 1 of the paper: elongation and force as fractions of their maxima
TABLE1 = np.array([[0.0, 0.0], [0.25, 0.04], [0.5, 0.17], [0.75, 0.48], [1.0, 1.0]])
J_COEFFS = np.polyfit(TABLE1[:, 0], TABLE1[:, 1], 4)

FALLS = {"apex": 1, "compression": 2, "vx": 3, "ground": 4, "no_flight": 5}


class RefLeg:
    def __init__(self, model, k_tilde, beta0=115.0, max_compression=0.3):
        self.model = model
        self.max_compression = max_compression
        b0 = math.radians(115.0 if beta0 is None else beta0)  # SLIP: geometry unused
        self.b0 = b0
        self.L = L0 / math.sqrt(2.0 - 2.0 * math.cos(b0))  # eq. 13 at dl = 0
        self.db30 = b0 - self.beta(0.7 * L0)  # eq. 14
        self.scale = 1.0
        target = k_tilde * M * G / L0 * 0.1 * L0  # eq. 17-19
        self.scale = target / self.raw(0.9 * L0) if k_tilde > 0 else 0.0

    def beta(self, l):
        # clipped: only trial stages far past lift-off (l > 2L) reach the bound
        return math.acos(max(-1.0, (2 * self.L**2 - l * l) / (2 * self.L**2)))

    def raw(self, l):
        if self.model == "slip":
            return L0 - l
        b = self.beta(l)
        db = self.b0 - b
        tau = db if self.model == "constant" else np.polyval(J_COEFFS, db / self.db30)
        return l * tau / (self.L**2 * math.sin(b))  # eq. 10

    def force(self, l):
        return self.scale * self.raw(l)


def ref_step(leg: RefLeg, y_apex, vx, alpha0_deg, rtol=1e-10, atol=1e-12, method="DOP853"):
    """Return (fall_code, y_next, vx_next) for one apex-to-apex step (``method``: solve_ivp's)."""
    a = math.radians(alpha0_deg)
    y_td = L0 * math.sin(a)
    if y_apex < y_td:
        return FALLS["apex"], math.nan, math.nan
    s0 = [-L0 * math.cos(a), y_td, vx, -math.sqrt(2 * G * (y_apex - y_td))]

    def rhs(t, s):
        x, y, u, w = s
        l = math.hypot(x, y)
        f = leg.force(l) / (M * l)
        return [u, w, f * x, f * y - G]

    def liftoff(t, s):
        return math.hypot(s[0], s[1]) - L0

    liftoff.terminal, liftoff.direction = True, 1

    def too_short(t, s):
        return math.hypot(s[0], s[1]) - (1 - leg.max_compression) * L0

    too_short.terminal, too_short.direction = True, -1

    def radial(t, s):  # l' = 0 from below: maximum compression (checked after)
        return s[0] * s[2] + s[1] * s[3]

    radial.terminal, radial.direction = False, 1

    def reverse(t, s):
        return s[2]

    reverse.terminal, reverse.direction = True, -1

    def ground(t, s):
        return s[1]

    ground.terminal, ground.direction = True, -1

    events = [liftoff, too_short, radial, reverse, ground]
    sol = solve_ivp(rhs, (0.0, 10.0), s0, method=method, rtol=rtol, atol=atol, events=events)
    # the earliest terminal event; a compression minimum below the bound counts too
    cand = []
    for name, idx in (("liftoff", 0), ("compression", 1), ("vx", 3), ("ground", 4)):
        if sol.t_events[idx].size:
            cand.append((sol.t_events[idx][0], name, sol.y_events[idx][0]))
    for t, s in zip(sol.t_events[2], sol.y_events[2], strict=True):
        if math.hypot(s[0], s[1]) < (1 - leg.max_compression) * L0:
            cand.append((t, "compression", s))
    if not cand:
        raise RuntimeError("reference stance did not end")
    t, name, s = min(cand, key=lambda c: c[0])
    if name != "liftoff":
        return FALLS[name], math.nan, math.nan
    if s[2] <= 0:
        return FALLS["vx"], math.nan, math.nan
    if s[3] <= 0:
        return FALLS["no_flight"], math.nan, math.nan
    return 0, s[1] + s[3] ** 2 / (2 * G), s[2]


def ref_steps_to_fall(leg: RefLeg, v0, alpha0_deg, max_steps=50, y0=1.0, **kw):
    """Return (steps, fall_code, apex_heights)."""
    ys = [y0]
    y, vx = y0, v0
    for i in range(max_steps):
        f, y, vx = ref_step(leg, y, vx, alpha0_deg, **kw)
        if f:
            return i, f, np.array(ys)
        ys.append(y)
    return max_steps, 0, np.array(ys)
