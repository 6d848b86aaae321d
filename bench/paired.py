#!/usr/bin/env python3
"""One solver against others instance by instance, from `bench sizes`' sizes-instances.csv.

    bench/paired.py OUT/sizes-instances.csv SOLVER BASELINE [BASELINE...]

Per cell: the mean of SOLVER's cost / the baselines' mean cost - 1 over the cell's instances, its
standard error, and on how many instances SOLVER was shorter and longer. Paired, so the spread of
the instances themselves (which the cell means of sizes.md keep) drops out: e.g. `auto@5` against
`ls@5 ls@5.0`, or `ls@5.0` against `ls@5` for the noise of a time-limited search.
"""
import collections
import csv
import math
import sys


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    path, solver, baselines = argv[1], argv[2], argv[3:]
    costs = collections.defaultdict(dict)  # (cell, instance) -> solver -> cost
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            costs[(row["cell"], row["instance"])][row["solver"]] = float(row["cost"])
    ratios = collections.defaultdict(list)
    for (cell, instance), by in costs.items():
        missing = [s for s in [solver] + baselines if s not in by]
        if missing:
            sys.exit(f"{path}: {cell} {instance} has no row of {', '.join(missing)}")
        ratios[cell].append(by[solver] / (sum(by[s] for s in baselines) / len(baselines)) - 1)
    print(f"| cell | {solver} against {' and '.join(baselines)} | standard error | shorter | longer |")
    print("| --- | --- | --- | --- | --- |")
    for cell, r in ratios.items():
        n = len(r)
        mean = sum(r) / n
        error = math.sqrt(sum((x - mean) ** 2 for x in r) / (n - 1) / n) if n > 1 else float("nan")
        print(f"| {cell} | {100 * mean:+.3f} % | {100 * error:.3f} % | {sum(x < -1e-9 for x in r)} | {sum(x > 1e-9 for x in r)} |")


if __name__ == "__main__":
    main(sys.argv)
