#!/usr/bin/env python3
"""JSBSim 1.3.3's closed-loop roots of fq sas's dynamic design (with its lags), identified
from a time simulation, written as a fixture for tests/fcs_dynamics.rs.

    .venv/bin/python scripts/sas_jsbsim_fcs_roots.py [--fq target/release/fq]
        [--gains tests/fixtures/sas/boxwing_cruise_gains.toml]
        [--out tests/fixtures/jsbsim/sas_fcs_roots.json]

FGLinearization cannot carry FCS filter states (jsbsim-notes, section (c)), so the roots
of the box wing with the design's sas_system.xml (its sensor and actuator lag_filters and
its yaw washout_filter) are identified from small-perturbation trajectories instead:

1. `fq sas data/boxwing.xml --gains GAINS --out TMP/design` (GAINS by default the
   committed tests/fixtures/sas/boxwing_cruise_gains.toml: what `fq sas data/boxwing.xml`
   designed with the default lags, actuators 0.05 s, sensors 0.02 s, washout 4 s; kept so
   that the fixture does not follow the optimiser's last bits) and the augmented box wing
   (as scripts/sas_jsbsim_check.py builds it).
2. JSBSim loads and trims it (FGTrim tFull) at DT = 1/1200 s (the filters' Tustin
   coefficients come from the dt at load), then runs with rectangular
   Euler integrators (so one step is a function of the state at its start: a one-step map),
   from the trimmed state and from small perturbations of each rigid-body state
   (u, v, w, p, q, r, phi, theta, h), set through the IC.
3. The state entering each frame: the rigid body (u v w p q r phi theta h, JSBSim units)
   and one value per filter that, with the filter's input, gives its next output. JSBSim's
   filters are Tustin-discretised at the FCS rate (FGFilter: lag y = ca (u + u_prev) +
   cb y_prev, ca = C1 dt/(2 + C1 dt); washout y = ca (u - u_prev) + cb y_prev,
   ca = 2/(2 + C1 dt); cb = (2 - C1 dt)/(2 + C1 dt) for both), so that value is
   w = cb y + ca u for a lag and cb y - ca u for a washout, read after the frame.
4. The deviations from the unperturbed run (the trim's own drift removed to first order;
   fuel frozen, else the mass drifts from run to run), after SKIP frames (a filter is
   initialised to its input at run_ic, and JSBSim's alpha-dot lags a frame), give the one-step
   map by least squares: X1 = PHI X0 over every trajectory; the continuous roots are
   log(eig(PHI))/DT.
Discretisation: at DT the filters' Tustin poles map back through log() to within
(lambda DT)^2/12 (1.5e-4 at 50 rad/s), and Euler's rigid-body roots to within
|lambda| DT / 2 (3.6e-4 for the short period); the perturbation (AMPLITUDE of each state's
scale) adds second-order terms. The psi state is left out (a zero root that no other state
feels), h kept (its density gradient is in JSBSim's dynamics, so the test compares with
fq's full model with h, without psi).
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import jsbsim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "data", "boxwing"))
import jsbsim_check as bw  # noqa: E402
import sas_jsbsim_check as sc  # noqa: E402

DT = 1.0 / 1200.0
SECONDS = 6.0
SKIP = 60
AMPLITUDE = 1e-3
RIGID = [("velocities/u-fps", 1.0), ("velocities/v-fps", 1.0), ("velocities/w-fps", 1.0),
         ("velocities/p-rad_sec", 0.01), ("velocities/q-rad_sec", 0.01),
         ("velocities/r-rad_sec", 0.01), ("attitude/phi-rad", 0.01),
         ("attitude/theta-rad", 0.01), ("position/h-sl-ft", 10.0)]
IC = {"velocities/u-fps": "ic/u-fps", "velocities/v-fps": "ic/v-fps",
      "velocities/w-fps": "ic/w-fps", "velocities/p-rad_sec": "ic/p-rad_sec",
      "velocities/q-rad_sec": "ic/q-rad_sec", "velocities/r-rad_sec": "ic/r-rad_sec",
      "attitude/phi-rad": "ic/phi-rad", "attitude/theta-rad": "ic/theta-rad",
      "position/h-sl-ft": "ic/h-sl-ft"}


def filters(system_xml):
    """(kind, name, input, c1) of each lag_filter and washout_filter, in file order."""
    out = []
    for kind, name, body in re.findall(
            r'<(lag_filter|washout_filter) name="([^"]+)">(.*?)</\1>', system_xml, re.S):
        inp = re.search(r"<input>([^<]+)</input>", body).group(1).strip()
        c1 = float(re.search(r"<c1>([^<]+)</c1>", body).group(1))
        out.append((kind, name, inp, c1))
    return out


def state(fdm, filt):
    x = [fdm[p] for p, _ in RIGID]
    for kind, name, inp, c1 in filt:
        d = 2.0 + c1 * DT
        cb = (2.0 - c1 * DT) / d
        y, u = fdm[name], fdm[inp]
        if kind == "lag_filter":
            x.append(cb * y + c1 * DT / d * u)
        else:
            x.append(cb * y - 2.0 / d * u)
    return x


def run(fdm, x0, filt, delta, n):
    for (p, _), d in zip(RIGID, delta):
        fdm[IC[p]] = x0[p] + d
    fdm["ic/psi-true-rad"] = x0["psi"]
    fdm.run_ic()
    xs = []
    for _ in range(n + 1):
        fdm.run()
        xs.append(state(fdm, filt))
    return np.array(xs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fq", default=os.path.join(ROOT, "target", "release", "fq"))
    ap.add_argument("--out", default=os.path.join(ROOT, "tests", "fixtures", "jsbsim",
                                                  "sas_fcs_roots.json"))
    ap.add_argument("--gains", default=os.path.join(ROOT, "tests", "fixtures", "sas",
                                                    "boxwing_cruise_gains.toml"),
                    help="the design to simulate (an fq-sas-gains/1 file)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="fq-sas-fcs-")
    try:
        design_dir = os.path.join(tmp, "design")
        sc.fq_json(a.fq, ["sas", "data/boxwing.xml", "--gains", a.gains, "--out", design_dir])
        with open(os.path.join(design_dir, "sas_system.xml")) as fh:
            system = fh.read()
        filt = filters(system)
        model_dir = os.path.join(tmp, "model")
        os.makedirs(model_dir)
        os.symlink(os.path.join(ROOT, "data", "Engines"), os.path.join(model_dir, "Engines"))
        shutil.copy(os.path.join(design_dir, "sas_system.xml"),
                    os.path.join(model_dir, "sas_system.xml"))
        sc.augmented_xml(os.path.join(ROOT, "data", "boxwing.xml"),
                         os.path.join(model_dir, "boxwing_sas.xml"))
        fdm = jsbsim.FGFDMExec(ROOT)
        fdm.set_debug_level(0)
        fdm.set_aircraft_path(model_dir)
        fdm.set_engine_path(os.path.join(ROOT, "data", "Engines"))
        # the filters take their Tustin coefficients from the dt at load
        fdm.set_dt(DT)
        if not fdm.load_model("boxwing_sas", False):
            raise RuntimeError("JSBSim could not load the augmented box wing")
        fdm.set_dt(DT)
        bw.trim(fdm, 12880.0, mach=0.76)
        # no fuel burn: the mass would drift from run to run
        fdm["propulsion/fuel_freeze"] = 1
        x0 = {p: fdm[p] for p, _ in RIGID}
        x0["psi"] = fdm["attitude/psi-rad"]
        for k in ["rate/rotational", "rate/translational", "position/rotational",
                  "position/translational"]:
            fdm["simulation/integrator/" + k] = 1  # rectangular Euler
        n = int(round(SECONDS / DT))
        ref = run(fdm, x0, filt, [0.0] * len(RIGID), n)
        x_prev, x_next = [], []
        for i, (_, scale) in enumerate(RIGID):
            for sgn in (1.0, -1.0):
                delta = [0.0] * len(RIGID)
                delta[i] = sgn * AMPLITUDE * scale
                dx = run(fdm, x0, filt, delta, n) - ref
                x_prev.append(dx[SKIP:-1])
                x_next.append(dx[SKIP + 1:])
        X0 = np.vstack(x_prev)
        X1 = np.vstack(x_next)
        # scale the states so that the least squares is well conditioned
        s = np.maximum(np.abs(X0).max(axis=0), 1e-300)
        sol, *_ = np.linalg.lstsq(X0 / s, X1 / s, rcond=None)
        phi = sol.T
        mu = np.linalg.eigvals(phi)
        lam = np.log(mu.astype(complex)) / DT
        resid = np.abs(X1 / s - (X0 / s) @ sol).max()
        lam = sorted(lam, key=lambda z: (z.real, z.imag))
        doc = {
            "what": "JSBSim 1.3.3's closed-loop roots of the box wing with fq sas's default "
                    "design (sas_system.xml with its lag and washout filters), identified "
                    "from small-perturbation trajectories (scripts/sas_jsbsim_fcs_roots.py)",
            "condition": {"altitude_m": 12880.0, "mach": 0.76},
            "gains": json.load(open(os.path.join(design_dir, "sas.json")))["gains"],
            "dt_s": DT, "seconds": SECONDS, "amplitude": AMPLITUDE,
            "states": [p for p, _ in RIGID] + [f[1] for f in filt],
            "max_scaled_fit_residual": float(resid),
            "roots": [[z.real, z.imag] for z in lam],
        }
        os.makedirs(os.path.dirname(a.out), exist_ok=True)
        with open(a.out, "w") as fh:
            json.dump(doc, fh, indent=1)
            fh.write("\n")
        for z in lam:
            print("  %+.6f %+.6fi" % (z.real, z.imag))
        print("fit residual (scaled) %.2e; wrote %s" % (resid, a.out))
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
