"""The paper's Table 2 in Python: every solver on the seed-123 floor frames, gap to the proven optimum.
Run: PYTHONPATH=build/python python3 examples/python/table2.py [COUNT]"""
import sys
import gantryplan as gp

count = int(sys.argv[1]) if len(sys.argv) > 1 else 100
instances = gp.paper_instances(seed=123, count=count)
optimum = [gp.solve(inst, "exact").cost for inst in instances]
print(f"| solver | distance (m) | gap to optimum | mean time (s) |\n| --- | --- | --- | --- |")
for solver in ["exact", "ls", "ga", "nn", "policy", "policy-multistart", "policy-sample"]:
    results = [gp.solve(inst, solver, time_limit=120) for inst in instances]
    gap = sum(r.cost / opt - 1 for r, opt in zip(results, optimum)) / count
    print(f"| {solver} | {sum(r.cost for r in results) / count:.4f} | {100 * gap:.3f} % | "
          f"{sum(r.seconds for r in results) / count:.4f} |")
