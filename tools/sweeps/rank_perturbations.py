#!/usr/bin/env python3
"""Which perturbation of a Monte Carlo sweep matters most for its outcome.

usage: tools/sweeps/rank_perturbations.py DIR/results.csv [--outcome stepped|stood]

For every swept column (the values between `backend` and `status` in results.csv) it prints,
over the runs that reached the outcome ("stepped": exit 0, the scenario's checks met, i.e. the
steps were made and the robot settled; "stood": did not fall) and the runs that did not:
  - the mean of the value in each group,
  - d: the difference of the two means in units of the value's standard deviation over all runs
    (a standardised effect: the same scale for a mass ratio, a friction and a delay),
  - r: the point-biserial correlation of the value with the outcome (Pearson's r with the
    outcome as 0/1), and its two-sided p under the null of no relation (t with n-2 dof),
sorted by |d|. Seeds (columns named *seed*) are listed last: their effect is noise by design.
Only the standard library, so that it runs anywhere the sweep did.
"""
import csv
import math
import sys


def t_sf2(t, dof):
    """Two-sided p of Student's t via the regularized incomplete beta (continued fraction)."""
    x = dof / (dof + t * t)
    a, b = dof / 2.0, 0.5

    def betacf(a, b, x):
        qab, qap, qam = a + b, a + 1.0, a - 1.0
        c, d = 1.0, 1.0 - qab * x / qap
        d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
        h = d
        for m in range(1, 300):
            m2 = 2 * m
            aa = m * (b - m) * x / ((qam + m2) * (a + m2))
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
            c = 1.0 + aa / c if abs(1.0 + aa / c) > 1e-300 else 1e-300
            h *= d * c
            aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
            c = 1.0 + aa / c if abs(1.0 + aa / c) > 1e-300 else 1e-300
            de = d * c
            h *= de
            if abs(de - 1.0) < 1e-12:
                break
        return h

    lbeta = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
    front = math.exp(math.log(x) * a + math.log(1 - x) * b + lbeta)
    if x < (a + 1) / (a + b + 2):
        return front * betacf(a, b, x) / a
    return 1.0 - front * betacf(b, a, 1 - x) / b


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    outcome = "stepped"
    if "--outcome" in args:
        outcome = args[args.index("--outcome") + 1]
    with open(args[0]) as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    first, last = header.index("backend") + 1, header.index("status")
    keys = header[first:last]
    ok = [(r[header.index("exit_code")] == "0") if outcome == "stepped" else (r[header.index("fell")] == "0")
          for r in rows]
    n, n_ok = len(rows), sum(ok)
    print(f"{n} runs, {n_ok} {outcome} ({100.0 * n_ok / n:.1f} %), {n - n_ok} did not")
    out = []
    for k in keys:
        x = [float(r[header.index(k)]) for r in rows]
        mean = sum(x) / n
        sd = math.sqrt(sum((v - mean) ** 2 for v in x) / (n - 1))
        a = [v for v, o in zip(x, ok) if o]
        b = [v for v, o in zip(x, ok) if not o]
        ma = sum(a) / len(a) if a else float("nan")
        mb = sum(b) / len(b) if b else float("nan")
        d = (ma - mb) / sd if sd > 0 else float("nan")
        y = [1.0 if o else 0.0 for o in ok]
        my = sum(y) / n
        sy = math.sqrt(sum((v - my) ** 2 for v in y) / (n - 1))
        r = sum((xi - mean) * (yi - my) for xi, yi in zip(x, y)) / ((n - 1) * sd * sy) if sd > 0 and sy > 0 else 0.0
        t = r * math.sqrt((n - 2) / max(1e-300, 1 - r * r))
        p = t_sf2(abs(t), n - 2) if abs(r) < 1 else 0.0
        out.append((("seed" in k), -abs(d) if d == d else 0.0, k, ma, mb, d, r, p))
    out.sort()
    print(f"{'key':32s} {'mean ' + outcome:>16s} {'mean not':>14s} {'d':>7s} {'r':>7s} {'p':>9s}")
    for _, _, k, ma, mb, d, r, p in out:
        print(f"{k:32s} {ma:16.6g} {mb:14.6g} {d:7.2f} {r:7.3f} {p:9.2g}")


if __name__ == "__main__":
    main()
