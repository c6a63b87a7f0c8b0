#!/usr/bin/python3
"""Paired shadow comparison of two estimators from eval's trial logs.

  shadow_pairs.py A B TASK=FILE.trials.jsonl [TASK=FILE ...] [--resamples N] [--seed S]

Reads the truth-driven trials of each file (`eval --estimators truth,A,B ... --json F.json`
writes F.trials.jsonl beside it), where A and B ran in shadow on the same trajectories, and prints
a Markdown table: per task and target (h in mm, vx, vy, vz in m/s) the whole-episode RMSE of A
and of B, A - B, its 95 % paired bootstrap interval (the trials resampled with replacement, the
same draw for both estimators; N resamples, default 2000, seed S, default 1) and the verdict: which
is lower, or "no difference" (the interval holds 0).
"""
import json
import math
import random
import sys

TARGETS = (("h (mm)", 1000.0, "%.2f"), ("vx", 1.0, "%.4f"), ("vy", 1.0, "%.4f"), ("vz", 1.0, "%.4f"))


def shadow_sums(path, name):
    """Per truth-driven trial: (squared-error sums per target, ticks) of estimator name."""
    rows = []
    with open(path) as f:
        for line in f:
            trial = json.loads(line)
            if trial["driver"] != "truth":
                continue
            found = [e["whole"] for e in trial["estimators"] if e["name"] == name]
            if not found:
                sys.exit(f"{path}: estimator {name} is not in a truth-driven trial")
            rows.append((found[0]["sum"], found[0]["ticks"]))
    if not rows:
        sys.exit(f"{path}: no truth-driven trials")
    return rows


def rmse(rows, picks, k):
    ticks = sum(rows[i][1] for i in picks)
    return math.sqrt(sum(rows[i][0][k] for i in picks) / ticks) if ticks else float("nan")


def main(argv):
    args, resamples, seed = [], 2000, 1
    it = iter(argv[1:])
    for a in it:
        if a == "--resamples":
            resamples = int(next(it))
        elif a == "--seed":
            seed = int(next(it))
        else:
            args.append(a)
    if len(args) < 3 or any("=" not in a for a in args[2:]) or resamples < 100:
        sys.exit(__doc__)
    a_name, b_name = args[0], args[1]
    print(f"| task | target | `{a_name}` | `{b_name}` | {a_name} − {b_name} | paired 95 % | verdict |")
    print("| --- | --- | ---: | ---: | ---: | --- | --- |")
    for spec in args[2:]:
        task, path = spec.split("=", 1)
        a, b = shadow_sums(path, a_name), shadow_sums(path, b_name)
        rng = random.Random(seed)
        everyone = list(range(len(a)))
        draws = [[rng.randrange(len(a)) for _ in everyone] for _ in range(resamples)]
        for k, (label, scale, fmt) in enumerate(TARGETS):
            diffs = sorted((rmse(a, d, k) - rmse(b, d, k)) * scale for d in draws)
            lo, hi = diffs[int(0.025 * resamples)], diffs[int(0.975 * resamples) - 1]
            verdict = f"{a_name} lower" if hi < 0 else f"{b_name} lower" if lo > 0 else "no difference"
            ra, rb = rmse(a, everyone, k) * scale, rmse(b, everyone, k) * scale
            print(f"| {task} | {label} | {fmt % ra} | {fmt % rb} | {fmt % (ra - rb)} | [{fmt % lo}, {fmt % hi}] | {verdict} |")


if __name__ == "__main__":
    main(sys.argv)
