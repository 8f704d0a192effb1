#!/usr/bin/env python3
"""JSBSim 1.3.3's rigid-body linear model of propeller aircraft at FGTrim's trims, with the
engines at steady state at every perturbed state, for fq's modes cross-check of the c310 and
the DHC6 (tests/jsbsim_linear.rs, `propeller_aircraft_modes_match_jsbsim_held`).

    .venv/bin/python scripts/jsbsim_held_linear_fixtures.py [--aircraft c310 DHC6] [--out DIR]

Writes tests/fixtures/jsbsim/held_linear/<aircraft>.json.

Why not FGLinearization
-----------------------
For these two aircraft FGLinearization takes 40-350 s per point and its propeller
derivatives are not those of a steady engine: FGStateSpace calls GetSteadyState after each
perturbation, whose explicit 0.5 s steps do not settle for a constant-speed propeller or a
turboprop at its torque limit (scripts/jsbsim_propeller_fixtures.py shows how far they end).

How the matrix is made
----------------------
The linearisation point is fq's trim, committed as tests/fixtures/jsbsim/held_linear/points/
<aircraft>-<k>.json (fq-trim/2, made by the commands in POINTS_MADE_BY below, run on
the JSBSim root's aircraft/<aircraft>/<aircraft>.xml; their model.source is written relative
to the JSBSim root, not as this machine's path). FGTrim's own
trims of these aircraft are no equilibrium with steady engines (it trims with GetSteadyState's
unsettled propeller: at the c310's 5000 ft, 200 ft/s trim the held engines leave u-dot at
-3.2 ft/s² with the blade at its 27° stop), while fq's engines agree with JSBSim's held steady
state to 5e-6 (scripts/jsbsim_propeller_fixtures.py): so at fq's trim JSBSim is in equilibrium
too, and the residual accelerations there are recorded (``residual_at_point``) to show it.
Both are trimmed with β held at 0: the DHC6's roll-moment table is even in β at low α (its
"Clb" table is V-shaped about β = 0), a kink at which only the central difference (JSBSim's
and fq's at β = 0 exactly) is defined. At the point and
at each state perturbed by ±h (u, w, v in ft/s; p, q, r in rad/s; θ, φ in rad) one FGFDMExec
(loaded once, engines started once, so the engines move continuously from one nearby
equilibrium to the next) is given the state through ``ic/`` and ``run_ic()``, the rigid-body
integrators are set to none (the airframe is held), fuel is frozen, and ``run()`` is repeated
in 1 s blocks until the engines' thrust and rpm and JSBSim's alpha-dot and beta-dot (computed
from the previous frame's accelerations) change by less than 1e-11 relative over a block:
then the body accelerations (``accelerations/{u,v,w,p,q,r}dot``) are those of the state with
its engines steady and alpha-dot, beta-dot consistent with them (the implicit form fq solves
with its E matrix). θ̇ and φ̇ are the kinematic relations. Central differences give the 8×8
matrix over u w q θ v p r φ (ψ and h dropped: the aircraft is not heading- or
altitude-sensitive to first order apart from density, which fq also omits in these modes);
its eigenvalues are recorded, with the step h and the eigenvalues at h/2 as a measure of the
truncation error.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import jsbsim  # noqa: E402
from jsbsim_common import (  # noqa: E402
    FIXTURES,
    engine_prop,
    indexed,
    load_fdm,
    model_file_for,
    out_dir,
    write_json,
)

DEFAULT_AIRCRAFT = ["c310", "DHC6"]
HOLD = [
    "simulation/integrator/rate/rotational",
    "simulation/integrator/rate/translational",
    "simulation/integrator/position/rotational",
    "simulation/integrator/position/translational",
]
STATES = ["u", "w", "q", "theta", "v", "p", "r", "phi"]
STEADY = 1e-11
MAX_BLOCKS = 300
# perturbation steps: ft/s for u, w, v; rad/s for p, q, r; rad for theta, phi
STEP = {"u": 0.2, "w": 0.2, "v": 0.2, "p": 2e-4, "q": 2e-4, "r": 2e-4, "theta": 2e-4, "phi": 2e-4}
IC = {"u": "ic/u-fps", "v": "ic/v-fps", "w": "ic/w-fps", "p": "ic/p-rad_sec",
      "q": "ic/q-rad_sec", "r": "ic/r-rad_sec", "theta": "ic/theta-rad", "phi": "ic/phi-rad"}


POINTS_MADE_BY = {
    "c310-0": "fq trim c310.xml --alt 5000ft --speed 200ft/s --hold-sideslip 0 --gravity jsbsim --json",
    "c310-1": "fq trim c310.xml --alt 3000ft --speed 200ft/s --gamma 3deg --hold-sideslip 0 --gravity jsbsim --json",
    "c310-2": "fq trim c310.xml --alt 5000ft --speed 260ft/s --hold-sideslip 0 --gravity jsbsim --json",
    "DHC6-0": "fq trim DHC6.xml --alt 8000ft --speed 250ft/s --hold-sideslip 0 --gravity jsbsim --json",
    "DHC6-1": "fq trim DHC6.xml --alt 3000ft --speed 200ft/s --gamma 3deg --hold-sideslip 0 --gravity jsbsim --json",
    "DHC6-2": "fq trim DHC6.xml --alt 6000ft --speed 120kcas --hold-sideslip 0 --gravity jsbsim --json",
}
FT = 0.3048


class Held:
    def __init__(self, aircraft: str, trim_doc: dict):
        t = trim_doc["trim"]
        st = dict(zip(t["state"]["names"], t["state"]["values"]))
        c = t["controls"]
        self.h_ft = st["h"] / FT
        self.psi = st["psi"]
        self.r = {
            "fcs/elevator-cmd-norm": c["elevator_cmd"],
            "fcs/aileron-cmd-norm": c["aileron_cmd"],
            "fcs/rudder-cmd-norm": c["rudder_cmd"],
            "fcs/pitch-trim-cmd-norm": c["pitch_trim_cmd"],
            "fcs/flap-cmd-norm": c["flap_cmd"],
            "fcs/speedbrake-cmd-norm": c["speedbrake_cmd"],
            "gear/gear-cmd-norm": c["gear_cmd"],
        }
        for i, e in enumerate(c["engines"]):
            self.r[indexed("fcs/throttle-cmd-norm", i)] = e["throttle_cmd"]
            self.r[indexed("fcs/mixture-cmd-norm", i)] = 1.0
        self.fdm = load_fdm(aircraft)
        self.n = self.fdm.get_propulsion().get_num_engines()
        self.base = {s: st[s] / FT if s in "uvw" else st[s] for s in STATES}
        self.started = False

    def derivative(self, x: dict) -> tuple[np.ndarray, int]:
        f = self.fdm
        f["ic/h-sl-ft"] = self.h_ft
        f["ic/psi-true-rad"] = self.psi
        for s in STATES:
            f[IC[s]] = x[s]
        f.run_ic()
        if not self.started:
            f["propulsion/set-running"] = -1
            self.started = True
        for k, v in self.r.items():
            f[k] = v
        for k in HOLD:
            f[k] = 0
        f["propulsion/fuel_freeze"] = 1
        watch = ["aero/alphadot-rad_sec", "aero/betadot-rad_sec"]
        for i in range(self.n):
            watch += [engine_prop(i, "thrust-lbs"), engine_prop(i, "propeller-rpm")]
        steps = round(1.0 / f.get_delta_t())
        prev = None
        blocks = 0
        while blocks < MAX_BLOCKS:
            for _ in range(steps):
                f.run()
            blocks += 1
            cur = [f[k] for k in watch]
            if prev is not None and max(
                    abs(a - b) / max(abs(a), abs(b), 1e-9) for a, b in zip(cur, prev)) < STEADY:
                break
            prev = cur
        th, ph = x["theta"], x["phi"]
        p, q, r = x["p"], x["q"], x["r"]
        d = np.array([
            f["accelerations/udot-ft_sec2"], f["accelerations/wdot-ft_sec2"],
            f["accelerations/qdot-rad_sec2"], q * math.cos(ph) - r * math.sin(ph),
            f["accelerations/vdot-ft_sec2"], f["accelerations/pdot-rad_sec2"],
            f["accelerations/rdot-rad_sec2"],
            p + math.tan(th) * (q * math.sin(ph) + r * math.cos(ph)),
        ])
        return d, blocks

    def matrix(self, scale: float) -> tuple[np.ndarray, int]:
        a = np.zeros((8, 8))
        worst = 0
        for j, s in enumerate(STATES):
            h = STEP[s] * scale
            xp = dict(self.base)
            xm = dict(self.base)
            xp[s] += h
            xm[s] -= h
            dp, bp = self.derivative(xp)
            dm, bm = self.derivative(xm)
            a[:, j] = (dp - dm) / (2 * h)
            worst = max(worst, bp, bm)
        return a, worst


def eig_list(a: np.ndarray) -> list[list[float]]:
    ev = np.linalg.eigvals(a)
    ev = sorted(ev, key=lambda z: (abs(z), z.imag))
    return [[float(z.real), float(z.imag)] for z in ev]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--aircraft", nargs="*", default=DEFAULT_AIRCRAFT)
    ap.add_argument("--out", default=None)
    ap.add_argument("--ci", action="store_true", help="accepted for regen_fixtures.sh; no effect")
    args = ap.parse_args()
    out = out_dir("held_linear", args.out)
    for ac in args.aircraft:
        points = []
        for key in sorted(k for k in POINTS_MADE_BY if k.startswith(ac + "-")):
            src = FIXTURES / "held_linear" / "points" / f"{key}.json"
            held = Held(ac, json.loads(src.read_text()))
            residual, _ = held.derivative(held.base)
            a, blocks = held.matrix(1.0)
            a2, _ = held.matrix(0.5)
            points.append({
                "point": key,
                "point_file": f"tests/fixtures/jsbsim/held_linear/points/{key}.json",
                "point_made_by": POINTS_MADE_BY[key],
                "residual_at_point": residual.tolist(),
                "state_order": STATES,
                "state_units": ["ft/s", "ft/s", "rad/s", "rad", "ft/s", "rad/s", "rad/s", "rad"],
                "A": a.tolist(),
                "eigenvalues": eig_list(a),
                "eigenvalues_half_step": eig_list(a2),
                "longest_settle_s": blocks,
            })
            ev = ", ".join(f"{z[0]:.5f}{z[1]:+.5f}i" for z in eig_list(a))
            print(f"held_linear {key}: {ev} (settle <= {blocks} s; residual u-dot {residual[0]:.2e} "
                  f"w-dot {residual[1]:.2e} q-dot {residual[2]:.2e} p-dot {residual[5]:.2e})",
                  flush=True)
        doc = {
            "aircraft": ac,
            "model_file": model_file_for(ac),
            "jsbsim_version": jsbsim.__version__,
            "generated_by": "scripts/jsbsim_held_linear_fixtures.py",
            "steps": STEP,
            "points": points,
        }
        write_json(out / f"{ac}.json", doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
