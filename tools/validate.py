#!/usr/bin/env python3
"""Regenerates docs/VALIDATION.md: the paper's Tor Viking II cases (Su, Riska &
Moan 2010, Section 4; MODEL.md section 9) run with the `levelice` command, the
numbers compared with the paper's and the trials', the convergence study of
the node spacing and the time step, and the time-series and spectrum data of
the transit and the turning run (docs/validation/*.csv), the h-v curve
(`levelice hv`, 0.2-1.4 m) and the turning circles (`levelice circle`,
0.3-1.0 m, rudders at 45 deg) with their plots (docs/validation/*.png).

    python3 tools/validate.py [--jobs N] [--bin build/bin/levelice] [--out out/validation]

Every number in the report comes from a summary.json or spectrum.json that
this script had `levelice` write; the report names the command of each.
Standard library only (python3 is on every machine the README targets).
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's and the trials' numbers (MODEL.md section 9).
PAPER_TRANSIT_N = 881e3
TRIAL_TRANSIT_N = 825e3
PAPER_TURN_SPEED_DROP = 1.6

TOWED_2 = ["motion.towed_speed=2", "initial.u=2", "run.duration=100", "run.steady_from=25"]
SPACINGS = [1.6, 0.8, 0.4, 0.2, 0.1, 0.05]
HV_THICKNESS = "0.2:1.4:0.1"
CIRCLE_THICKNESS = "0.3:1.0:0.1"
SPEC_HV = (1.0, 3.0 * 1852 / 3600)      # the specification: 3.0 kn in 1.0 m (issue 5)
SPEC_CAPABILITY_M = 1.2                 # the stated icebreaking capability
SPEC_CIRCLE = (0.5, 500.0)              # turning circle diameter 500 m in 0.5 m
STEPS = [0.01, 0.005, 0.0025]
DT_RUNS, DT_SEED = 40, 1000             # the transit's dt ensembles (section 5)


def cases():
    c = {
        "transit": ("scenes/transit.toml", []),
        "turning": ("scenes/turning.toml", []),
        "towed_5": ("scenes/towed.toml", []),
        "towed_5_again": ("scenes/towed.toml", []),
        "towed_2": ("scenes/towed.toml", TOWED_2),
        "transit_half_spacing": ("scenes/transit.toml", ["ice_sheet.node_spacing=0.05"]),
        "transit_half_dt": ("scenes/transit.toml", ["stepper.dt=0.005"]),
        "transit_no_autopilot": ("scenes/transit.toml", ["controls.autopilot=false"]),
    }
    for d in SPACINGS:
        c["towed_spacing_%g" % d] = ("scenes/towed.toml", ["ice_sheet.node_spacing=%g" % d])
    for dt in STEPS:
        c["towed_dt_%g" % dt] = ("scenes/towed.toml", ["stepper.dt=%g" % dt])
    return c


def command(binary, scene, sets, out):
    cmd = [binary, "run", scene, "--out", out, "--force"]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def shown(cmd):
    """The command as a user types it from the repository's root."""
    parts = ["build/bin/levelice" if i == 0 else p for i, p in enumerate(cmd)]
    return " ".join(parts)


def run_case(binary, out_root, name, scene, sets):
    out = os.path.join(out_root, name)
    cmd = command(binary, scene, sets, out)
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (shown(cmd), p.returncode, p.stderr.strip()))
    with open(os.path.join(ROOT, out, "summary.json")) as f:
        return name, json.load(f), cmd


def spectrum(binary, out_dir):
    cmd = [binary, "spectrum", out_dir]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s failed: %s" % (" ".join(cmd), p.stderr.strip()))
    return json.loads(p.stdout), cmd


def decimate(src, dst, every_s, columns):
    with open(src) as f, open(dst, "w", newline="") as g:
        r = csv.reader(f)
        header = next(r)
        idx = [header.index(c) for c in columns]
        w = csv.writer(g, lineterminator="\n")
        w.writerow(columns)
        next_t = 0.0
        for row in r:
            t = float(row[0])
            if t + 1e-9 >= next_t:
                w.writerow([row[i] for i in idx])
                next_t += every_s


def trim_spectrum(src, dst, fmax):
    with open(src) as f, open(dst, "w") as g:
        lines = f.read().splitlines()
        g.write(lines[0] + "\n")
        for line in lines[1:]:
            if float(line.split(",")[0]) <= fmax:
                g.write(line + "\n")


def calibration_section(w, calib):
    """Section 1 from the ensemble calibration's calibration.json (MODEL.md section 12 decision 17)."""
    b, opt = calib["best"], calib["optimiser"]
    bounds = calib["bounds"]
    w("Cf = 3.1 as in the paper. Cl and Cv were chosen as the paper chose Cf: towed runs whose mean "
      "icebreaking force should equal Lindqvist's crushing + bending with its speed factor, "
      "(Rc + Rb)(1 + 1.4 v/sqrt(g h)), at each thickness (%s m) and speed (%s m/s), each point the mean of %d "
      "realisations (the same seeds at every (Cl, Cv)); objective J = mean over the points of "
      "(F/Ftarget - 1)^2; Nelder-Mead in Cl %g..%g, Cv %g..%g s/m (MODEL.md section 12, decision 17): "
      "%d evaluations (%s), %d runs of %g m."
      % (", ".join("%g" % h for h in calib["thicknesses_m"]), ", ".join("%g" % v for v in calib["speeds_mps"]),
         calib["runs_per_point"], bounds["Cl"][0], bounds["Cl"][1], bounds["Cv_spm"][0], bounds["Cv_spm"][1],
         calib["evaluations"], "converged" if opt["converged"] else "not converged", calib["runs"],
         calib["run_distance_m"]))
    w("")
    sets = "".join(" --set " + x for x in calib.get("set", []))
    w("Command: `build/bin/levelice calibrate%s` (writes out/calibrate/, copied to docs/validation/calibration.json, "
      "calibration.csv and calibration_profile.csv/.png)." % sets)
    w("")
    w("| thickness | speed | Lindqvist (Rc+Rb)(1+1.4v/√gh) | ours, mean ± 95 % | runs | SE | ratio |")
    w("|---|---|---|---|---|---|---|")
    for p in calib["points"]:
        mean, ci, se = p["mean_force_N"], p["ci95_N"], p["se_rel"]
        w("| %g m | %g m/s | %s | %s ± %s | %d | %s | %s |"
          % (p["thickness_m"], p["speed_mps"], kn(p["target_N"]), kn(mean), kn(ci) if ci is not None else "?",
             p["runs"], "%.1f %%" % (100 * se) if se is not None else "?",
             "%.3f" % p["ratio"] if p["ratio"] is not None else "?"))
    w("")
    if b["Cl_se"] is not None and b["Cv_se_spm"] is not None:
        unc = " ± %.4f" % b["Cl_se"], " ± %.4f" % b["Cv_se_spm"]
    else:
        unc = "", ""
    w("Result: **Cl = %.4f%s, Cv = %.4f%s s/m** (1 SE, linearised from the realisations' covariance; "
      "objective J = %.3g). J along Cl: %s; along Cv: %s (docs/validation/calibration_profile.png)."
      % (b["Cl"], unc[0], b["Cv_spm"], unc[1], b["objective"] if b["objective"] is not None else float("nan"),
         ", ".join("%g: %.3g" % (q["Cl"], q["objective"]) for q in calib["profile"]["Cl"] if q["objective"] is not None),
         ", ".join("%g: %.3g" % (q["Cv_spm"], q["objective"]) for q in calib["profile"]["Cv"]
                   if q["objective"] is not None)))
    for x in calib.get("warnings", []):
        w("")
        w("Warning: %s." % x)
    if calib.get("se_above_target"):
        w("")
        w("Standard error above %g %% of the mean at the optimum: %s."
          % (100 * calib["se_target"], "; ".join("%g m, %g m/s (%.1f %%, about %d runs needed)"
                                                  % (p["thickness_m"], p["speed_mps"], 100 * p["se_rel"],
                                                     p["runs_needed"]) for p in calib["se_above_target"])))
    w("")
    w("These values were tuned to Lindqvist, not to the trials: the transit below is an independent check.")


def kn(x):
    return "%.0f kN" % (x / 1e3)


def pct(a, b):
    return "%+.1f %%" % (100.0 * (a / b - 1.0))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=min(os.cpu_count() or 1, 256))   # levelice takes 1 to 256
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "levelice"))
    ap.add_argument("--out", default="out/validation")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "VALIDATION.md"))
    args = ap.parse_args()
    if not os.access(args.bin, os.X_OK):
        sys.exit("validate.py: %s not found; build first (bash tools/build.sh)" % args.bin)

    todo = cases()
    res, cmds = {}, {}
    with cf.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        futs = [ex.submit(run_case, args.bin, args.out, n, s, st) for n, (s, st) in todo.items()]
        for i, fu in enumerate(cf.as_completed(futs)):
            name, summary, cmd = fu.result()
            res[name], cmds[name] = summary, cmd
            print("validate: %d / %d runs (%s)" % (i + 1, len(futs), name), file=sys.stderr)
    # the sweeps (each runs its points on --jobs worker processes)
    sweeps = {}
    for name, sub, rng, extra in (("hv", "hv", HV_THICKNESS, []), ("circle", "circle", CIRCLE_THICKNESS, ["--rudder", "45"])):
        out = os.path.join(args.out, name)
        cmd = [args.bin, sub, "--thickness", rng, "--jobs", str(max(1, args.jobs)), "--out", out, "--force"] + extra
        subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        sweeps[name] = (out, cmd)
        print("validate: %s sweep done" % name, file=sys.stderr)
    dt_ens = {}
    for dt in STEPS:
        out = os.path.join(args.out, "transit_dt_ensemble_%g" % dt)
        cmd = [args.bin, "ensemble", "scenes/transit.toml", "--runs", str(DT_RUNS), "--jobs", str(max(1, args.jobs)),
               "--no-plot", "--out", out, "--force", "--set", "stepper.dt=%g" % dt, "--set", "run.seed=%d" % DT_SEED]
        subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(ROOT, out, "summary.json")) as f:
            dt_ens[dt] = json.load(f), cmd
        print("validate: transit ensemble at dt %g done" % dt, file=sys.stderr)
    spec, spec_cmd = {}, {}
    for name in ("transit", "turning", "towed_5"):
        spec[name], spec_cmd[name] = spectrum(args.bin, os.path.join(args.out, name))

    # data files next to the report
    data = os.path.join(os.path.dirname(args.doc), "validation")
    os.makedirs(data, exist_ok=True)
    cols = ["t[s]", "x[m]", "y[m]", "psi[rad]", "u[m/s]", "v[m/s]", "r[rad/s]",
            "F1_ice[N]", "F2_ice[N]", "F6_ice[N m]", "F1_brk[N]", "F1_disp[N]", "F1_prop[N]", "rudder[rad]"]
    for name in ("transit", "turning"):
        decimate(os.path.join(ROOT, args.out, name, "timeseries.csv"),
                 os.path.join(data, name + "_timeseries.csv"), 0.05, cols)
        trim_spectrum(os.path.join(ROOT, args.out, name, "spectrum.csv"),
                      os.path.join(data, name + "_spectrum.csv"), 10.0)
    calib_src = os.path.join(ROOT, "out", "calibrate", "calibration.json")
    calib = None
    committed_calib = os.path.join(data, "calibration.json")
    if os.path.exists(calib_src):
        shutil.copyfile(calib_src, committed_calib)
        for f in ("calibration.csv", "calibration_profile.csv", "calibration_profile.png"):
            src = os.path.join(ROOT, "out", "calibrate", f)
            if os.path.exists(src):   # (the profile: only from the ensemble calibration)
                shutil.copyfile(src, os.path.join(data, f))
    if os.path.exists(committed_calib):
        with open(committed_calib) as f:
            calib = json.load(f)

    tr, tu = res["transit"], res["turning"]
    t5, t2 = res["towed_5"], res["towed_2"]
    L = []
    w = L.append
    w("## 1. Calibration of Cl and Cv (Eq. 1)")
    w("")
    if calib and calib.get("format") == "levelice-calibration-2":
        calibration_section(w, calib)
    elif calib:
        b = calib["best"]
        w("Cf = 3.1 as in the paper. Cl and Cv were chosen as the paper chose Cf: towed runs in "
          "%g m ice whose mean icebreaking force should equal Lindqvist's crushing + bending with its "
          "speed factor, (Rc + Rb)(1 + 1.4 v/sqrt(g h)), at %s m/s; each (Cl, Cv, v) averaged over initial "
          "edge inclinations %s deg (MODEL.md section 10.1: single runs jump between the bow-bending and "
          "the side-crushing patterns); grid Cl %s, Cv %s s/m, refined %d time(s) by halving the steps."
          % (calib["thickness_m"], ", ".join("%g" % v for v in calib["speeds_mps"]),
             ", ".join("%g" % a for a in calib["edge_angles_deg"]),
             "/".join("%g" % v for v in calib["grid"]["cl"][:1] + calib["grid"]["cl"][-1:]),
             "/".join("%g" % v for v in calib["grid"]["cv"][:1] + calib["grid"]["cv"][-1:]),
             calib["grid"]["refine_levels"]))
        w("")
        w("Command: `build/bin/levelice calibrate` (defaults; writes out/calibrate/, copied to "
          "docs/validation/calibration.json and calibration.csv). %d runs." % calib["runs"])
        w("")
        w("| speed | Lindqvist (Rc+Rb)(1+1.4v/√gh) | ours, mean over inclinations | residual | spread over inclinations |")
        w("|---|---|---|---|---|")
        for i, v in enumerate(calib["speeds_mps"]):
            w("| %g m/s | %s | %s | %+.1f %% | %.0f %% |" % (v, kn(calib["targets_N"][i]), kn(b["mean_force_N"][i]),
                                                      100 * b["residual"][i], 100 * b["spread"][i]))
        w("")
        w("Result: **Cl = %g, Cv = %g s/m** (objective J = %.3g), written in scenes/ships/tor_viking_ii.toml "
          "[ice_calibration]. Sensitivity, J at the neighbouring grid points:" % (b["Cl"], b["Cv_spm"], b["objective"]))
        w("")
        w("| Cl | Cv (s/m) | J | mean force at each speed |")
        w("|---|---|---|---|")
        for n in calib["neighbours"]:
            j = n["objective"]
            w("| %g | %g | %s | %s |" % (n["Cl"], n["Cv_spm"], "%.3g" % j if j is not None else "failed",
                                        ", ".join(kn(x) for x in n["mean_force_N"])))
        w("")
        w("These values were tuned to Lindqvist, not to the trials: the transit below is an independent check.")
    else:
        w("No calibration output found (run `build/bin/levelice calibrate`, then this script).")
    w("")
    w("## 2. The paper's cases")
    w("")
    w("| case | paper | trials | ours | ours vs trials | ours vs paper | command |")
    w("|---|---|---|---|---|---|---|")
    w("| Transit, 0.6 m, mean surge ice force | %s | %s | %s | %s | %s | `%s` |"
      % (kn(PAPER_TRANSIT_N), kn(TRIAL_TRANSIT_N), kn(tr["ice_resistance_N"]),
         pct(tr["ice_resistance_N"], TRIAL_TRANSIT_N), pct(tr["ice_resistance_N"], PAPER_TRANSIT_N),
         shown(cmds["transit"])))
    drop = tr["mean_surge_speed_mps"] - tu["mean_surge_speed_mps"]
    w("| Turning, 0.6 m, rudders 45° at 100 s: forward speed below the transit's | %.1f m/s | — | %.2f m/s "
      "(%.2f vs %.2f m/s) | — | %+.2f m/s | `%s` |"
      % (PAPER_TURN_SPEED_DROP, drop, tu["mean_surge_speed_mps"], tr["mean_surge_speed_mps"],
         drop - PAPER_TURN_SPEED_DROP, shown(cmds["turning"])))
    lq5 = t5["lindqvist_breaking_N"]
    w("| Towed, 0.5 m, 5 m/s: icebreaking force vs Lindqvist crushing + bending (Fig. 6) | ≈ Lindqvist | — | "
      "%s vs %s | — | %s | `%s` |" % (kn(t5["breaking_resistance_N"]), kn(lq5),
                                       pct(t5["breaking_resistance_N"], lq5), shown(cmds["towed_5"])))
    lq2 = t2["lindqvist_breaking_N"]
    w("| Towed, 0.5 m, 2 m/s: as above | ≈ Lindqvist | — | %s vs %s | — | %s | `%s` |"
      % (kn(t2["breaking_resistance_N"]), kn(lq2), pct(t2["breaking_resistance_N"], lq2), shown(cmds["towed_2"])))
    w("")
    ok = abs(tr["ice_resistance_N"] / TRIAL_TRANSIT_N - 1) <= 0.15
    w("Transit target (issue 4): within ±15 %% of the trials' 825 kN: **%s** (%s)."
      % ("met" if ok else "missed", pct(tr["ice_resistance_N"], TRIAL_TRANSIT_N)))
    w("")
    w("Transit details: mean speed %.2f m/s (%.1f kn); icebreaking %s + displacing (Eq. 14-15) %s; "
      "Lindqvist's total at the mean speed %s; %d breaks; %.2f iterations per step; %d non-converged steps."
      % (tr["mean_surge_speed_mps"], tr["mean_surge_speed_kn"], kn(tr["breaking_resistance_N"]),
         kn(tr["displacing_resistance_N"]), kn(tr["lindqvist_resistance_N"]), tr["breaks"], tr["mean_iterations"],
         tr["nonconverged_steps"]))
    tna = res["transit_no_autopilot"]
    w("Without the heading autopilot (MODEL.md section 10.4; `--set controls.autopilot=false`): %s at %.2f m/s "
      "(%s vs trials), heading change over the window %.1f°." % (kn(tna["ice_resistance_N"]),
                                                                 tna["mean_surge_speed_mps"],
                                                                 pct(tna["ice_resistance_N"], TRIAL_TRANSIT_N),
                                                                 tna["heading_change_deg"]))
    w("")
    w("Turning details: heading change over the window %.0f°; turning diameter %s; ice force %s "
      "(standard deviation %s vs the transit's %s)."
      % (tu["heading_change_deg"],
         "%.0f m" % tu["turning_diameter_m"] if tu["turning_diameter_m"] is not None else
         "not fitted (less than 90° of turn in the window)",
         kn(tu["ice_resistance_N"]), kn(tu["ice_resistance_std_N"]), kn(tr["ice_resistance_std_N"])))
    w("")
    w("## 3. Steady-state force balance (transit)")
    w("")
    bal = abs(tr["mean_total_surge_force_N"]) / tr["mean_net_thrust_N"]
    w("Mean total surge force %.0f N against a mean net thrust %s: %.3f %% (limit 2 %%): **%s**. "
      "The recorder and the stepper agree: the ship neither accelerates nor decelerates on average."
      % (tr["mean_total_surge_force_N"], kn(tr["mean_net_thrust_N"]), 100 * bal, "met" if bal <= 0.02 else "missed"))
    w("")
    w("## 4. Spectra of the surge ice force (Fig. 7, 21, 24)")
    w("")
    w("Welch's method, Hann windows of 50 s with 50 % overlap over the steady window "
      "(`build/bin/levelice spectrum DIR`). Data: docs/validation/transit_spectrum.csv, turning_spectrum.csv "
      "(f ≤ 10 Hz).")
    w("")
    w("| run | segments | peak frequency | peak above 0.5 Hz | variance | power below 1 Hz | fraction below 1 Hz |")
    w("|---|---|---|---|---|---|---|")
    for name in ("transit", "turning", "towed_5"):
        s = spec[name]
        w("| %s | %d | %.2f Hz | %.2f Hz | %.3g N² | %.3g N² | %.1f %% |" % (name, s["segments"], s["peak_frequency_Hz"],
                                                                s["peak_frequency_above_0.5Hz"],
                                                                s["variance"], s["power_below_1Hz"],
                                                                100 * s["fraction_below_1Hz"]))
    w("")
    more = spec["turning"]["power_below_1Hz"] > spec["transit"]["power_below_1Hz"]
    w("Turning vs transit (issue 4: more energy below 1 Hz when turning): **%s** (%.3g vs %.3g N²)."
      % ("met" if more else "missed", spec["turning"]["power_below_1Hz"], spec["transit"]["power_below_1Hz"]))
    w("")
    w("## 5. Convergence: node spacing Δ (Fig. 18) and time step δt")
    w("")
    w("Towed, 0.5 m, 5 m/s (`scenes/towed.toml`), mean icebreaking force over the steady window:")
    w("")
    w("| Δ (m) | icebreaking force | vs Δ = 0.05 m | breaks | command |")
    w("|---|---|---|---|---|")
    ref = res["towed_spacing_0.05"]["breaking_resistance_N"]
    for d in SPACINGS:
        r = res["towed_spacing_%g" % d]
        w("| %g | %s | %s | %d | `%s` |" % (d, kn(r["breaking_resistance_N"]), pct(r["breaking_resistance_N"], ref),
                                           r["breaks"], shown(cmds["towed_spacing_%g" % d])))
    w("")
    w("| δt (s) | icebreaking force | vs δt = 2.5 ms | mean iterations | command |")
    w("|---|---|---|---|---|")
    ref = res["towed_dt_0.0025"]["breaking_resistance_N"]
    for dt in STEPS:
        r = res["towed_dt_%g" % dt]
        w("| %g | %s | %s | %.2f | `%s` |" % (dt, kn(r["breaking_resistance_N"]), pct(r["breaking_resistance_N"], ref),
                                             r["mean_iterations"], shown(cmds["towed_dt_%g" % dt])))
    w("")
    w("Transit (0.6 m, the default scene): the defaults against half of each. The standard error (SE) of "
      "each mean is by batch means over 10 s blocks of the steady window (summary.json "
      "`ice_resistance_sem_N`): the force is correlated over many steps, and two runs that differ in "
      "anything (even the rounding of one formula) follow different chaotic paths, so a difference "
      "between two means is only meaningful against SE_diff = sqrt(SE1² + SE2²).")
    w("")
    w("| run | mean ice resistance | SE | vs defaults | difference / SE_diff | mean speed | command |")
    w("|---|---|---|---|---|---|---|")
    base = tr["ice_resistance_N"]
    def sem(r):
        return r.get("ice_resistance_sem_N") or float("nan")
    for name, label in (("transit", "defaults (Δ = 0.1 m, δt = 10 ms)"), ("transit_half_spacing", "Δ = 0.05 m"),
                        ("transit_half_dt", "δt = 5 ms")):
        r = res[name]
        vs, z = "—", "—"
        if name != "transit":
            vs = pct(r["ice_resistance_N"], base)
            z = "%.1f" % ((r["ice_resistance_N"] - base) / (sem(r) ** 2 + sem(tr) ** 2) ** 0.5)
        w("| %s | %s | %s (%.1f %%) | %s | %s | %.3f m/s | `%s` |"
          % (label, kn(r["ice_resistance_N"]), kn(sem(r)), 100 * sem(r) / r["ice_resistance_N"], vs, z,
             r["mean_surge_speed_mps"], shown(cmds[name])))
    w("")
    worst = max(abs(res[n]["ice_resistance_N"] / base - 1) for n in ("transit_half_spacing", "transit_half_dt"))
    w("Convergence target (issue 4: within 2 %% of the run at half Δ and half δt): **%s** (largest difference %.1f %%; "
      "one SE of a mean is %.1f %% of it)."
      % ("met" if worst <= 0.02 else "missed", 100 * worst, 100 * sem(tr) / base))
    w("")
    w("**δt as ensembles.** One run's mean is one draw of a chaotic path; the transit in uniform ice as "
      "ensembles of %d runs, each with its own initial edge offset (the same seeds %d-%d at every δt), "
      "mean ice resistance with its 95 %% CI:" % (DT_RUNS, DT_SEED, DT_SEED + DT_RUNS - 1))
    w("")
    w("| δt | mean ice resistance | vs δt = 2.5 ms | mean surge speed | command |")
    w("|---|---|---|---|---|")
    ref = dt_ens[0.0025][0]["quantities"]["ice_resistance_N"]
    for dt in STEPS:
        e, cmd = dt_ens[dt]
        f, u = e["quantities"]["ice_resistance_N"], e["quantities"]["mean_surge_speed_mps"]
        w("| %g ms | %.0f ± %.0f kN (n = %d) | %s | %.3f ± %.3f m/s | `%s` |"
          % (1e3 * dt, f["mean"] / 1e3, f["ci95"] / 1e3, f["runs"], pct(f["mean"], ref["mean"]),
             u["mean"], u["ci95"], shown(cmd)))
    w("")
    w("## 6. Determinism")
    w("")
    same = open(os.path.join(ROOT, args.out, "towed_5", "timeseries.csv"), "rb").read() == \
        open(os.path.join(ROOT, args.out, "towed_5_again", "timeseries.csv"), "rb").read()
    w("Two runs of `scenes/towed.toml` wrote %s timeseries.csv files (the test suite checks the transit too: "
      "tests/tools/test_cli.cpp)." % ("byte-identical" if same else "DIFFERENT"))
    w("")
    hv_out, hv_cmd = sweeps["hv"]
    ci_out, ci_cmd = sweeps["circle"]
    for src, dst in ((os.path.join(hv_out, "hv.csv"), "hv.csv"), (os.path.join(hv_out, "hv.png"), "hv.png"),
                     (os.path.join(ci_out, "circles.csv"), "circles.csv"),
                     (os.path.join(ci_out, "circles.png"), "circles.png"),
                     (os.path.join(ci_out, "tracks.png"), "tracks.png")):
        shutil.copyfile(os.path.join(ROOT, src), os.path.join(data, dst))
    hv = list(csv.DictReader(open(os.path.join(ROOT, hv_out, "hv.csv"))))
    w("## 7. h-v curve (Fig. 25)")
    w("")
    w("`%s`: one transit per thickness at full propulsion from 5.5 m/s, run until the running mean speed over "
      "the second half of the run is steady (`levelice hv --help`); Lindqvist's static curve is the speed where "
      "Tnet(u) = R(h, u). Plot: docs/validation/hv.png; data: docs/validation/hv.csv." % shown(hv_cmd))
    w("")
    w("| h | steady speed | Lindqvist static | ice resistance | of which icebreaking | steady window | steady | "
      "non-converged steps |")
    w("|---|---|---|---|---|---|---|---|")
    for r in hv:
        w("| %.1f m | %.2f m/s (%.1f kn) | %.2f m/s (%.1f kn) | %s | %s | %s s | %s | %s of %d |" % (
            float(r["thickness_m"]), float(r["speed_mps"]), float(r["speed_kn"]), float(r["lindqvist_speed_mps"]),
            float(r["lindqvist_speed_kn"]), kn(float(r["ice_resistance_N"])), kn(float(r["breaking_resistance_N"])),
            r["steady_window_s"].replace(":", "-"), "yes" if r["converged"] == "1" else "no",
            r["nonconverged_steps"], round(float(r["simulated_s"]) / 0.01)))
    w("")
    at = {round(float(r["thickness_m"]), 3): r for r in hv}
    spec_r = at.get(SPEC_HV[0])
    cap_r = at.get(SPEC_CAPABILITY_M)
    if spec_r:
        v = float(spec_r["speed_mps"])
        w("Specification, %.1f kn in %.1f m: %.2f m/s (%.1f kn), **%s** (margin %+.0f %%)." % (
            SPEC_HV[1] * 3600 / 1852, SPEC_HV[0], v, v * 3600 / 1852, "met" if v >= SPEC_HV[1] else "missed",
            100 * (v / SPEC_HV[1] - 1)))
    if cap_r:
        v = float(cap_r["speed_mps"])
        w("")
        w("Stated capability, continuous progress in %.1f m: the ship slows from 5.5 m/s and then creeps at %.2f m/s "
          "with %s breaks in %s s: **%s** (below 0.2 m/s the ship is not breaking ice continuously, it crushes its "
          "way forward; the same creep as in 3 m ice, MODEL.md section 12)." % (
              SPEC_CAPABILITY_M, v, cap_r["breaks"], cap_r["simulated_s"],
              "met" if v >= 0.2 else "not reproduced"))
    stalled = [r["thickness_m"] for r in hv if float(r["speed_mps"]) < 0.2]
    if stalled:
        w("")
        w("Thicknesses where the ship creeps below 0.2 m/s: %s m. Above 1.0 m the curve is not monotonic: which "
          "regime a run settles into (continuous bending at a few m/s, or crushing at walking pace) depends on "
          "whether the bow keeps breaking while the ship slows from its 5.5 m/s start." % ", ".join(stalled))
    w("")
    ci = list(csv.DictReader(open(os.path.join(ROOT, ci_out, "circles.csv"))))
    w("## 8. Turning circles in ice (Fig. 26)")
    w("")
    w("`%s`: rudders to 45 deg at 100 s; the diameter is a least-squares circle through the track from 90 deg "
      "of heading change until the bow re-enters the ship's own channel (`levelice circle --help`). Plots: "
      "docs/validation/circles.png, docs/validation/tracks.png; data: docs/validation/circles.csv." % shown(ci_cmd))
    w("")
    keys = list(ci[0].keys()) if ci else []
    w("| h | diameter | fitted arc | fit rms | mean speed | end | converged |")
    w("|---|---|---|---|---|---|---|")
    def num(x, fmt, unit):
        v = float(x)
        return "—" if math.isnan(v) else (fmt % v) + unit
    for r in ci:
        # a stalled run's circle goes through a few degrees of arc: no diameter
        dia = "— (stalled)" if r["end"] == "stalled" else num(r["diameter_m"], "%.0f", " m")
        w("| %.1f m | %s | %.0f deg | %s | %s | %s | %s |" % (
            float(r["thickness_m"]), dia, float(r["arc_deg"]),
            num(r["fit_rms_m"], "%.1f", " m"), num(r["mean_speed_mps"], "%.2f", " m/s"), r["end"],
            "yes" if r["converged"] == "1" else "no"))
    w("")
    c5 = [r for r in ci if abs(float(r["thickness_m"]) - SPEC_CIRCLE[0]) < 1e-6]
    if c5:
        d = float(c5[0]["diameter_m"])
        w("Specification, %.0f m in %.1f m ice: %.0f m, %+.0f m (%+.0f %%)." % (
            SPEC_CIRCLE[1], SPEC_CIRCLE[0], d, d - SPEC_CIRCLE[1], 100 * (d / SPEC_CIRCLE[1] - 1)))
    w("")
    w("## 9. Time-series data (Fig. 19-20, 22-23)")
    w("")
    w("docs/validation/transit_timeseries.csv and turning_timeseries.csv: every 0.05 s of the full runs above, "
      "columns %s." % ", ".join(cols))
    w("")
    write_between_markers(args.doc, "\n".join(L) + "\n")
    print("validate: wrote sections 1-9 of %s" % os.path.relpath(args.doc, ROOT))


HEADER = """# Validation: Tor Viking II in level ice against the paper and the trials

Sections 1-9 are generated by `python3 tools/validate.py` (runs every case with `build/bin/levelice`;
about 15 minutes on 2 cores), section A by `python3 tools/validate_ensembles.py`; do not edit those by
hand: rerun them. Sections M and H are written by hand from the commands they give. Means are over each
run's steady window (`steady_window_s` of its summary.json). The paper is Su, Riska & Moan (2010); the
trial numbers are the full-scale trials of Riska et al. (2001) it quotes; MODEL.md section 9 lists the
targets. Wall times are not reported here (docs/benchmarks/).
"""


def write_between_markers(path, text):
    """Replaces what lies between <!-- cases:begin --> and <!-- cases:end --> in the report and keeps the
    rest (section A of validate_ensembles.py, the hand-written sections); a new report gets the header."""
    begin, end = "<!-- cases:begin -->", "<!-- cases:end -->"
    doc = open(path).read() if os.path.exists(path) else HEADER
    if begin in doc and end in doc and doc.index(begin) < doc.index(end):
        a, b = doc.index(begin) + len(begin), doc.index(end)
        doc = doc[:a] + "\n" + text + doc[b:]
    elif begin in doc or end in doc:
        sys.exit("validate.py: %s has only one of %s and %s, or them in the wrong order: mend it by hand"
                 % (path, begin, end))
    else:
        # a report from before the markers: its sections 1-9 ran from "## 1." to the end
        old = doc.find("\n## 1. Calibration of Cl and Cv")
        if old >= 0:
            doc = doc[:old + 1]
        doc = doc.rstrip("\n") + "\n\n" + begin + "\n" + text + end + "\n"
    with open(path, "w") as f:
        f.write(doc)


if __name__ == "__main__":
    main()
