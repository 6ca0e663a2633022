#!/usr/bin/env python3
"""Where simulated runs of a scenario start to grow: bisection over an added sensor delay (whole
control ticks, scenario sensors.delay_ticks) or over the control period (whole physics steps), by
repeated `zmpctl run`, for `zmpctl analyze`'s validation (docs/analyze.md, tests/data/analyze/).

A run is "growing" when it falls (exit 1) or when the envelope of its joints' rate, high-passed as
the change of qd between successive control ticks (a growing oscillation, not the slow motion the
reference asks for), is larger over the last windows of the run than over the first windows after
the start-up transient. The two values either side of the boundary are re-run with the physics
step halved, and the JSON written names the command that measured it.

  python3 tools/analyze_validation/run_boundary.py --zmpctl build/bin/zmpctl \
      --config configs/scenarios/balance.json --axis delay --lo 0 --hi 40 --duration 4 \
      --out tests/data/analyze/boundary_balance_delay.json
"""
import argparse
import csv
import json
import os
import shlex
import subprocess
import sys
import tempfile


def envelope_growth(log_csv, t_skip, window_s, measure):
    """Ratio of the rate envelope (measure "rate": max |qd|; "rate_change": max |qd(k) - qd(k-1)|, a
    high-pass for fast oscillations) in the last three windows to that in the first three."""
    with open(log_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) < 3:
        return float("nan"), 0.0
    cols = [c for c in rows[0].keys() if c.startswith("qd.")]
    t = [float(r["t"]) for r in rows]
    diff = [0.0]
    for i in range(1, len(rows)):
        if measure == "rate":
            diff.append(max(abs(float(rows[i][c])) for c in cols))
        else:
            diff.append(max(abs(float(rows[i][c]) - float(rows[i - 1][c])) for c in cols))
    end = t[-1]
    edges = []
    w0 = t_skip
    while w0 + window_s <= end + 1e-12:
        edges.append((w0, w0 + window_s))
        w0 += window_s
    env = []
    for a, b in edges:
        vals = [d for tt, d in zip(t, diff) if a <= tt < b]
        env.append(max(vals) if vals else 0.0)
    if len(env) < 6:
        raise SystemExit("run too short for six windows of %g s after %g s" % (window_s, t_skip))
    first = sum(env[:3]) / 3.0
    last = sum(env[-3:]) / 3.0
    return (last / first if first > 0 else float("inf")), last


def run_once(args, value, physics_step_s):
    sets = list(args.set)
    sets.append("run.duration_s=%g" % args.duration)
    sets.append("run.log_every=1")
    sets.append("backends.%s.physics_step_s=%.10g" % (args.backend, physics_step_s))
    if args.axis == "delay":
        sets.append("sensors.delay_ticks=%d" % value)
    else:
        sets.append("run.control_period_s=%.10g" % (value * args.physics_step))
    with tempfile.TemporaryDirectory() as out:
        cmd = [args.zmpctl, "run", args.config, "--backend", args.backend, "--out", out]
        for s in sets:
            cmd += ["--set", s]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode not in (0, 1, 4):
            sys.stderr.write(p.stdout + p.stderr)
            raise SystemExit("zmpctl run failed with exit %d: %s" % (p.returncode, " ".join(map(shlex.quote, cmd))))
        fell = p.returncode == 1
        growth, last = (float("nan"), 0.0)
        if os.path.exists(os.path.join(out, "log.csv")):
            try:
                growth, last = envelope_growth(os.path.join(out, "log.csv"), args.skip, args.window, args.measure)
            except SystemExit:
                if not fell:
                    raise
    growing = fell or (growth > args.growth and last > args.floor)
    rec = {"value": value, "physics_step_s": physics_step_s, "exit": p.returncode, "fell": fell,
           "envelope_growth": growth if growth == growth else None, "growing": growing}
    print(json.dumps(rec), flush=True)
    return rec


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--zmpctl", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--backend", default="ode")
    ap.add_argument("--axis", choices=["delay", "period"], required=True,
                    help="delay: sensors.delay_ticks; period: run.control_period_s in physics steps")
    ap.add_argument("--lo", type=int, required=True, help="a value whose run does not grow")
    ap.add_argument("--hi", type=int, required=True, help="a value whose run grows")
    ap.add_argument("--physics-step", type=float, default=1e-4)
    ap.add_argument("--duration", type=float, default=4.0)
    ap.add_argument("--skip", type=float, default=0.5, help="start-up transient left out, s")
    ap.add_argument("--window", type=float, default=0.25, help="envelope window, s")
    ap.add_argument("--growth", type=float, default=1.5, help="envelope ratio that counts as growing")
    ap.add_argument("--floor", type=float, default=1e-7, help="rad/s per tick below which nothing grows")
    ap.add_argument("--measure", choices=["rate_change", "rate"], default="rate_change",
                    help="rate_change: max |qd(k) - qd(k-1)| (fast oscillations); rate: max |qd| (slow ones)")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--out", required=True)
    args = ap.parse_args()

    runs = []
    lo, hi = args.lo, args.hi
    r_lo = run_once(args, lo, args.physics_step)
    r_hi = run_once(args, hi, args.physics_step)
    runs += [r_lo, r_hi]
    if r_lo["growing"] or not r_hi["growing"]:
        raise SystemExit("the bracket does not hold: lo grows=%s, hi grows=%s" % (r_lo["growing"], r_hi["growing"]))
    while hi - lo > 1:
        mid = (lo + hi) // 2
        r = run_once(args, mid, args.physics_step)
        runs.append(r)
        if r["growing"]:
            hi = mid
        else:
            lo = mid
    halved = [run_once(args, v, args.physics_step / 2.0) for v in (lo, hi)]
    unit = args.physics_step if args.axis == "period" else None
    result = {
        "config": args.config,
        "backend": args.backend,
        "axis": args.axis,
        "axis_meaning": "sensors.delay_ticks (control ticks)" if args.axis == "delay"
        else "run.control_period_s in physics steps of %g s" % args.physics_step,
        "physics_step_s": args.physics_step,
        "set": args.set,
        "last_stable": lo,
        "first_unstable": hi,
        "last_stable_s": lo * unit if unit else None,
        "first_unstable_s": hi * unit if unit else None,
        "halved_physics_step_same_verdicts": (not halved[0]["growing"]) and halved[1]["growing"],
        "criterion": "fell, or the envelope of %s over windows of %g s from %g s grew by more than %g from the "
                     "first three windows to the last three" % (
                         "max |qd(k) - qd(k-1)|" if args.measure == "rate_change" else "max |qd|",
                         args.window, args.skip, args.growth),
        "runs": runs,
        "halved_runs": halved,
        "command": " ".join(shlex.quote(a) for a in ["python3", "tools/analyze_validation/run_boundary.py"] + sys.argv[1:]),
    }
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
