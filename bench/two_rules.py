#!/usr/bin/env python3
"""The same cells under two decoding rules, from two `bench sizes` runs' sizes-instances.csv.

    bench/two_rules.py A/sizes-instances.csv B/sizes-instances.csv [A2 B2 ...]

Per cell and solver: the mean gap under rule A, under rule B, and of the shorter of the two plans
instance by instance (what a solver that decodes both ways and keeps the shorter returns; the
policy decodes are deterministic, so it is that solver's gap). Every gap is to the shorter of the
two runs' references for the instance. More pairs of files add their cells (e.g. other sizes).
"""
import collections
import csv
import sys


def load(path):
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows[(row["cell"], row["instance"], row["solver"])] = (float(row["reference"]), float(row["cost"]))
    return rows


def main(argv):
    files = argv[1:]
    if len(files) < 2 or len(files) % 2:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    gaps = collections.OrderedDict()  # cell -> solver -> [(gap A, gap B, gap of the shorter)]
    solvers = []
    for pathA, pathB in zip(files[::2], files[1::2]):
        a, b = load(pathA), load(pathB)
        for key, (refA, costA) in a.items():
            if key not in b:
                sys.exit(f"{pathB}: no row for {' '.join(key)}")
            refB, costB = b[key]
            ref = min(refA, refB)
            cell, _, solver = key
            if solver not in solvers:
                solvers.append(solver)
            gaps.setdefault(cell, collections.defaultdict(list))[solver].append(
                (costA / ref - 1, costB / ref - 1, min(costA, costB) / ref - 1))
    print("| cell | " + " | ".join(f"{s} A | B | shorter" for s in solvers) + " |")
    print("| --- " * (1 + 3 * len(solvers)) + "|")
    for cell, by in gaps.items():
        out = [cell]
        for s in solvers:
            v = by[s]
            out += [f"{100 * sum(x[i] for x in v) / len(v):.2f} %" for i in range(3)]
        print("| " + " | ".join(out) + " |")


if __name__ == "__main__":
    main(sys.argv)
