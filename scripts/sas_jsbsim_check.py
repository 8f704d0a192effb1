#!/usr/bin/env python3
"""Check fq sas's linear design on the nonlinear model, in fq and in JSBSim 1.3.3.

    .venv/bin/python scripts/sas_jsbsim_check.py [--fq target/release/fq] [--json OUT.json]

1. `fq sas data/boxwing.xml --gains GAINS --out TMP/design` grades the static gains of
   GAINS (no actuator, sensor or washout states: see below why; default
   tests/fixtures/sas/boxwing_cruise_static_gains.toml, what
   `fq sas data/boxwing.xml --actuator-lag 0 --sensor-lag 0 --washout 0` designed; a
   committed design, so that the check does not follow the Nelder-Mead optimiser's last
   bits) and writes them as a JSBSim <system> (sas_system.xml) with fq's linear
   closed-loop roots (sas.json, augmented_modes).
2. A copy of data/boxwing.xml loads that system (<system file="sas_system"/>, placed
   before <flight_control>) and adds fq-sas/{elevator,aileron,rudder}-cmd-norm to the
   Pitch, Roll and Yaw trim summers (the Engines directory is linked beside it).
3. fq trims and linearises the augmented XML (`fq linearise ... --json`): its modes.
4. JSBSim 1.3.3 trims it (FGTrim tFull) and linearises it (FGLinearization): the
   Beta/Phi/P/R block as FGLinearization gives it; the Vt/Alpha/Theta/Q block by central
   differences of JSBSim's own model evaluation (each point set through the IC, run_ic()
   twice: data/boxwing/jsbsim_check.py's method for its Vt column), because
   FGLinearization's block is wrong here in two columns: its Vt column is noise for the
   box wing (the 1e-4 ft/s step, see jsbsim_check.py), and its Alpha column misses the
   elevator that the alpha loop commands in alpha-dot (FGLinearization's d(alpha-dot)/d(alpha)
   is the bare aircraft's, -0.2562 1/s, where two run_ic() at the perturbed alpha give
   -0.2283 1/s, the bare value plus Z_de*K_alpha; its q-dot row has the loop). Both
   FGLinearization's raw roots and the ones used are in the --json output.
Each of fq's eight linear-design roots is matched to the nearest root of (3) and of (4);
the check passes when every match is within REL_TOL = 5e-4 of |lambda| (the issue asks
for 1 %; achieved 7.3e-10 in fq and 1.3e-4 in JSBSim). Exit 0 pass, 1 fail.

Why static gains: FGLinearization makes no FCS element a state, and its filters keep
stepping at their own dt across the re-initialised perturbations (jsbsim-notes, section
(c), point 2), so a lag_filter or washout_filter is neither a state nor at steady state
there; fq's FCS holds dynamic elements at their DC gain (a washout at 0). Only the static
part of the design (pure gains, with alpha and beta as deviations from the trim) can be
compared this way; the lags and the washout are in the linear design only.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import jsbsim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "data", "boxwing"))
import jsbsim_check as bw  # noqa: E402  (trim, linearise, vt_column of the box wing check)

REL_TOL = 5e-4  # relative, on every root: the issue asks for 1 %; achieved 1.3e-4


def fq_json(fq, args):
    o = subprocess.run([fq] + args, cwd=ROOT, capture_output=True, text=True)
    if o.returncode not in (0, 1):
        raise RuntimeError("fq %s: %s" % (" ".join(args), o.stderr))
    return json.loads(o.stdout) if "--json" in args else None


def augmented_xml(src, dst):
    with open(src) as fh:
        s = fh.read()
    s = s.replace("<flight_control", '<system file="sas_system"/>\n  <flight_control', 1)
    for trim_prop, surface in [("pitch", "elevator"), ("roll", "aileron"), ("yaw", "rudder")]:
        old = "<input>fcs/%s-trim-cmd-norm</input>" % trim_prop
        if s.count(old) != 1:
            raise RuntimeError("%s: expected one %s" % (src, old))
        s = s.replace(old, old + "\n        <input>fq-sas/%s-cmd-norm</input>" % surface)
    with open(dst, "w") as fh:
        fh.write(s)


# Central-difference steps of the longitudinal block (ft/s, rad, rad, rad/s).
STEPS = {"Vt": 0.5, "Alpha": 1e-4, "Theta": 1e-4, "Q": 1e-4}


def longitudinal_block(fdm):
    """d(Vt, alpha, theta, q)-dot / d(Vt, alpha, theta, q) at the trim, each point set
    through the IC (the state of FGLinearization's own set(): alpha moves with theta held,
    theta with alpha held; p = q = r = 0 but the perturbed q) and evaluated with run_ic()
    twice, so that the FCS output of the perturbed state reaches the forces."""
    st = {k: fdm[k] for k in ["velocities/vt-fps", "aero/alpha-rad", "aero/beta-rad",
                              "attitude/theta-rad", "attitude/phi-rad", "attitude/psi-rad",
                              "position/h-sl-ft"]}
    cols = []
    for name in bw.LONG:
        h = STEPS[name]
        f = []
        for sgn in (+1, -1):
            d = {n: 0.0 for n in bw.LONG}
            d[name] = sgn * h
            fdm["ic/vt-fps"] = st["velocities/vt-fps"] + d["Vt"]
            fdm["ic/alpha-rad"] = st["aero/alpha-rad"] + d["Alpha"]
            fdm["ic/beta-rad"] = st["aero/beta-rad"]
            fdm["ic/theta-rad"] = st["attitude/theta-rad"] + d["Theta"]
            fdm["ic/phi-rad"] = st["attitude/phi-rad"]
            fdm["ic/psi-true-rad"] = st["attitude/psi-rad"]
            fdm["ic/h-sl-ft"] = st["position/h-sl-ft"]
            fdm["ic/p-rad_sec"] = fdm["ic/r-rad_sec"] = 0.0
            fdm["ic/q-rad_sec"] = d["Q"]
            fdm.run_ic()
            fdm.run_ic()
            f.append(bw.state_derivs(fdm, bw.LONG))
        cols.append((f[0] - f[1]) / (2 * h))
    return np.array(cols).T


def roots(modes):
    out = []
    for m in modes:
        re, im = m["eigenvalue"]
        out.append(complex(re, im))
        if im > 0:
            out.append(complex(re, -im))
    return out


def match(design, other):
    rows = []
    for z in design:
        best = min(other, key=lambda w: abs(w - z))
        rows.append((z, best, abs(best - z) / abs(z)))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fq", default=os.path.join(ROOT, "target", "release", "fq"))
    ap.add_argument("--json", default=None)
    ap.add_argument("--gains", default=os.path.join(ROOT, "tests", "fixtures", "sas",
                                                    "boxwing_cruise_static_gains.toml"),
                    help="the static design to check (an fq-sas-gains/1 file with zero lags)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="fq-sas-check-")
    try:
        design_dir = os.path.join(tmp, "design")
        fq_json(a.fq, ["sas", "data/boxwing.xml", "--gains", a.gains, "--out", design_dir])
        with open(os.path.join(design_dir, "sas.json")) as fh:
            design = json.load(fh)
        model_dir = os.path.join(tmp, "model")
        os.makedirs(model_dir)
        os.symlink(os.path.join(ROOT, "data", "Engines"), os.path.join(model_dir, "Engines"))
        shutil.copy(os.path.join(design_dir, "sas_system.xml"), os.path.join(model_dir, "sas_system.xml"))
        xml = os.path.join(model_dir, "boxwing_sas.xml")
        augmented_xml(os.path.join(ROOT, "data", "boxwing.xml"), xml)

        lin = fq_json(a.fq, ["linearise", xml, "--alt", "12880m", "--speed", "0.76M", "--json"])
        fq_nonlinear = roots(lin["modes"])

        fdm = jsbsim.FGFDMExec(ROOT)
        fdm.set_debug_level(0)
        fdm.set_aircraft_path(model_dir)
        fdm.set_engine_path(os.path.join(ROOT, "data", "Engines"))
        if not fdm.load_model("boxwing_sas", False):
            raise RuntimeError("JSBSim could not load the augmented box wing")
        fdm.set_dt(1.0 / 120.0)
        tr = bw.trim(fdm, 12880.0, mach=0.76)
        names, units, A, Alon, Alat, B, unames = bw.linearise(fdm)
        raw = list(np.linalg.eigvals(Alon)) + list(np.linalg.eigvals(Alat))
        Alon_c = longitudinal_block(fdm)
        js = list(np.linalg.eigvals(Alon_c)) + list(np.linalg.eigvals(Alat))

        d = roots(design["augmented_modes"])
        bare = roots(design["bare_modes"])
        res = {"design": {"gains": design["gains"], "lags": design["lags"],
                          "reached": design["reached"], "augmented_level": design["augmented_level"]},
               "jsbsim_trim": {k: tr[k] for k in ("aero/alpha-deg", "fcs/pitch-trim-cmd-norm", "fcs/throttle-cmd-norm")},
               "fq_nonlinear": [], "jsbsim": [], "rel_tol": REL_TOL,
               "jsbsim_fglinearization_raw_roots": [[z.real, z.imag] for z in raw],
               "jsbsim_longitudinal_block": Alon_c.tolist(),
               "jsbsim_fglinearization_longitudinal_block": Alon.tolist()}
        ok = True
        for label, other in [("fq_nonlinear", fq_nonlinear), ("jsbsim", js)]:
            for z, w, e in match(d, other):
                res[label].append({"design": [z.real, z.imag], "found": [w.real, w.imag], "rel_error": e})
                ok &= e <= REL_TOL
        # The method on the bare box wing: the IC-based longitudinal block against fq's
        # bare roots (FGLinearization's Vt-corrected block gives -0.43224 +- 1.29098i,
        # -0.00180 +- 0.06465i, data/boxwing/reference.json).
        f0 = bw.load()
        bw.trim(f0, 12880.0, mach=0.76)
        bare_js = list(np.linalg.eigvals(longitudinal_block(f0)))
        bare_lon = roots([m for m in design["bare_modes"] if m["name"] in ("short_period", "phugoid")])
        res["bare_longitudinal"] = [{"fq": [z.real, z.imag], "jsbsim": [w.real, w.imag], "rel_error": e}
                                    for z, w, e in match(bare_lon, bare_js)]
        print("bare longitudinal, IC-based block vs fq: worst %.1e" % max(r["rel_error"] for r in res["bare_longitudinal"]))
        # and the loops do act: the bare roots are not what the augmented models give
        moved = max(min(abs(w - z) / abs(z) for w in bare) for z in d)
        res["largest_design_shift_from_bare"] = moved
        res["pass"] = bool(ok)
        for label in ("fq_nonlinear", "jsbsim"):
            worst = max(r["rel_error"] for r in res[label])
            print("%-13s worst relative root error %.2e (of %d roots)" % (label, worst, len(res[label])))
            for r in res[label]:
                if r["design"][1] >= 0:
                    print("   design %+.5f%+.5fi  found %+.5f%+.5fi  %.1e" % (
                        r["design"][0], r["design"][1], r["found"][0], r["found"][1], r["rel_error"]))
        print("the design moves a root by up to %.0f %% from the bare aircraft's" % (100 * moved))
        print("PASS" if ok else "FAIL", "(tolerance %.1e relative)" % REL_TOL)
        if a.json:
            with open(a.json, "w") as fh:
                json.dump(res, fh, indent=1)
        return 0 if ok else 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
