#!/usr/bin/env python3
"""Writes corpus.tsv, the hand-made hostile-input corpus (docs/robustness.md), from the tables below.

Each row is one bad input and what must happen to it (tests/test_hostile_corpus.cpp):
  kind    instance | matrix-instance | workcell | solution  (a JSON seed edited at a field)
          machine                                           (the shipped machine file, as JSON)
          sd | vrp                                          (a benchmark seed edited at a line)
          wup                                               (tests/data/wup/wall-latin1-crlf.wup, by line)
          cli                                               (a command line, run in-process)
  target  JSON: a JSON pointer to set, '-POINTER' to remove, '=' for the whole text
          sd/vrp: a 1-based line number to replace, '+N' to insert before line N, '-N' to delete
          line N, '=' for the whole text
          cli: the arguments ({instance}, {workcell}, {wup}, {sd}, {out} are replaced by paths)
  bad     the raw text put there (JSON text, so 1e400 and nan are written as they are); \\n = newline
          cli: the exit code
  expect  words the one-line error message must contain, '|'-separated (JSON and benchmark
          rows: the file's name is required as well)
Every JSON, sd, vrp and wup row must be refused as an InputError (exit code 2); every cli row exits 2.
Run: python3 tests/data/hostile/make_corpus.py  (rewrites corpus.tsv next to it).
"""
import os

rows = []


def row(kind, target, bad, *expect):
    rows.append((kind, str(target), str(bad), "|".join(expect)))


def each(kind, pointer, values, *expect):
    for v in values:
        row(kind, pointer, v, *expect)


# Numbers no integer field takes, and numbers no number field takes.
NOT_INTEGERS = ["1e400", "nan", "2.5", '"7"', "null", "[]", "{}", "true", "9223372036854775808", "18446744073709551616"]
NOT_NUMBERS = ["1e400", "-1e400", "nan", "Infinity", '"1"', "null", "[]", "{}", "false"]
DEEP = "[" * 70 + "]" * 70

# ---- instance (tests/data/hostile/seeds/instance.json: coordinates, 12 tasks, Q 100) ----
I = "instance"
each(I, "/capacity_nails", ["0", "-1", "1000000001", "4294967301", "4294967296", "-4294967295"] + NOT_INTEGERS, "capacity_nails")
each(I, "/tasks/0/demand_nails", ["-1", "1000000001", "4294967301", "-4294967296"] + NOT_INTEGERS, "tasks[0].demand_nails")
each(I, "/tasks/3/x", NOT_NUMBERS, "tasks[3].x")
each(I, "/tasks/3/y", ["1e400", "nan", '"0"', "null"], "tasks[3].y")
each(I, "/tasks/3/z", ['"0"', "1e400", "[]"], "tasks[3].z")
each(I, "/tasks/3/x", ["1e9", "-1e9", "1e308", "-1.7976931348623157e308"], "coordinate of node 4")
each(I, "/depot/x", ["1e400", "nan", '"0"'], "depot.x")
each(I, "/depot/x", ["1e9", "1e200"], "coordinate of node 0")
each(I, "/tasks/0/id", ["2", "0", "-1", "4294967297", "1.5", '"1"'], "tasks[0].id")
each(I, "/dimensions", ["0", "1", "4", "-2", "4294967298", "4294967299", "2.5", '"2"', "null"], "dimensions")
each(I, "/version", ["0", "2", "-1", "4294967297", '"1"', "1e400"], "version")
each(I, "/schema", ['"gantryplan.workcell"', '"gantryplan.instance "', "1", "null"], "schema")
each(I, "/name", ["1", "null", "[]"], "name")
each(I, "/cost/type", ['"manhattan"', '"EUCLIDEAN"', "1", "null"], "cost.type")
each(I, "/cost", ["[]", '"euclidean"', "null"], "cost")
each(I, "/tasks", ["[]"], "at least one task")
each(I, "/tasks", ["{}", '"tasks"', "null", "5"], "tasks")
each(I, "/tasks/0", ["[]", "1", "null"], "tasks[0]")
each(I, "/metadata", ["[]", "5", '"m"'], "metadata")
row(I, "-/capacity_nails", "", "capacity_nails", "missing")
row(I, "-/tasks", "", "tasks", "missing")
row(I, "-/cost", "", "cost", "missing")
row(I, "-/schema", "", "schema", "missing")
row(I, "-/tasks/0/demand_nails", "", "tasks[0].demand_nails", "missing")
row(I, "-/tasks/2/x", "", "tasks[2].x", "missing")
row(I, "-/depot/y", "", "depot.y", "missing")
row(I, "/tasks/0/demand_nails", "1000000000", "total demand")   # with the other tasks' above 1e9 nails
row(I, "/tasks/0/demand_nails", "1000001", "tours")             # Q 100: 10 001 tours and more
for text, word in [("", "not valid JSON"), ("   ", "not valid JSON"), ("{", "not valid JSON"), ("[]", "must be a JSON object"),
                   ("null", "must be a JSON object"), ('"x"', "must be a JSON object"), ("{}", "schema"),
                   ("{} {}", "not valid JSON"), (DEEP, "nested deeper"), ("\\u0000", "not valid JSON"),
                   ('{"schema": "gantryplan.instance", "version": 1e400}', "too large"),
                   ('{"schema": "\\xff\\xfe"}', "not valid JSON")]:
    row(I, "=", text, word)

# ---- matrix-instance (seeds/matrix-instance.json: `costs --out`, 18 tasks, an oracle matrix) ----
M = "matrix-instance"
each(M, "/cost/matrix_m/0/1", ["-1", "-1e-9", "1000000001", "1e300"], "cost(0,1)")
each(M, "/cost/matrix_m/0/1", NOT_NUMBERS, "cost.matrix_m[0][1]")
each(M, "/cost/matrix_m/0", ["[]", "[0, 1]", "5", "null"], "matrix")
each(M, "/cost/matrix_m", ["[]", "[[0]]", "5", "{}"], "matrix")
each(M, "/cost/source", ["5", "[]"], "cost.source")
row(M, "-/cost/matrix_m", "", "cost.matrix_m", "missing")

# ---- workcell (environments/scenarios/mixed-s123-000.json: 18 tasks, 3 boxes, 4 cylinders) ----
W = "workcell"
each(W, "/workspace_m/min/0", NOT_NUMBERS, "workspace_m.min[0]")
each(W, "/workspace_m/max/1", ["-1e5", "1e5", "0"], "workspace_m")
each(W, "/workspace_m/min", ["[0, 0]", "[0, 0, 0, 0]", "{}", "5"], "workspace_m.min")
each(W, "/workspace_m/max/2", ["1000", "-0.5"], "workspace_m")
each(W, "/storage_m/0", ["1e6", "-5", "100"], "storage_m")
each(W, "/storage_m/0", NOT_NUMBERS, "storage_m[0]")
each(W, "/storage_m", ["[1, 2]", "{}", "null"], "storage_m")
each(W, "/travel_height_m", ["-100", "1e4", "5", "-0.1"], "travel_height_m")
each(W, "/travel_height_m", NOT_NUMBERS, "travel_height_m")
each(W, "/tool/shape", ['"sphere"', "1", "null"], "tool.shape")
each(W, "/tool/size_m/0", ["0", "-1", "21", "1e300"], "tool")
each(W, "/tool/size_m/0", NOT_NUMBERS, "tool.size_m[0]")
each(W, "/tool/size_m/2", ["0", "100", "-0.5"], "tool")
each(W, "/tool/size_m", ["[0.1, 0.1]", "5"], "tool.size_m")
each(W, "/tool", ['{"shape": "cylinder", "radius_m": 0, "height_m": 0.5}', '{"shape": "cylinder", "radius_m": 50, "height_m": 0.5}',
                  '{"shape": "cylinder", "radius_m": 0.05, "height_m": -1}'], "tool")
each(W, "/tool", ['{"shape": "cylinder", "height_m": 0.5}'], "tool.radius_m", "missing")
each(W, "/capacity_nails", ["0", "-1", "1000000001", "4294967301", "4294967396"] + NOT_INTEGERS, "capacity_nails")
each(W, "/resolution_m", ["0", "0.005", "1e-300", "-1", "1.5", "1e9"], "resolution_m")
each(W, "/resolution_m", NOT_NUMBERS, "resolution_m")
each(W, "/geometry", ['"exakt"', '""', "1", "null", '["exact"]'], "geometry")
each(W, "/tasks/0/demand_nails", ["-1", "1000000001", "4294967301", "-4294967295"] + NOT_INTEGERS, "tasks[0].demand_nails")
each(W, "/tasks/0/demand_nails", ["1000000000", "999999999"], "demand")       # 1e9 nails, Q 100: 1e7 tours
each(W, "/tasks/0/position_m/0", ["1e5", "-3", "9"], "task 1")
each(W, "/tasks/0/position_m/2", ["1", "3"], "task 1")
each(W, "/tasks/0/position_m/0", NOT_NUMBERS, "tasks[0].position_m[0]")
each(W, "/tasks/0/position_m", ["[1, 1]", "{}", "null"], "tasks[0].position_m")
each(W, "/tasks", ["[]"], "at least one task")
each(W, "/tasks", ["{}", "5", "null"], "tasks")
each(W, "/obstacles/0/type", ['"cone"', "1", "null"], "obstacles[0].type")
each(W, "/obstacles/0/min_m/0", NOT_NUMBERS, "obstacles[0].min_m[0]")
each(W, "/obstacles/0/min_m/0", ["1e5", "-1e5"], "column 1")
each(W, "/obstacles/0/max_m/2", ["-1", "0"], "column 1", "min >= max")
each(W, "/obstacles/0/max_m", ["[1, 2]", "7"], "obstacles[0].max_m")
each(W, "/obstacles/0/label", ["5", "[]"], "obstacles[0].label")
each(W, "/obstacles/3/radius_m", ["0", "-1"], "clamp 1")
each(W, "/obstacles/3/radius_m", NOT_NUMBERS, "obstacles[3].radius_m")
each(W, "/obstacles/3/center_m", ["[1]", "[1, 2, 3]", "5"], "obstacles[3].center_m")
each(W, "/obstacles/3/z_max_m", ["-5"], "clamp 1")
# Mesh obstacles: the file, its scale and offset (a missing or unreadable file names the field too).
each(W, "/obstacles/0", ['{"type": "mesh", "file": "no-such.stl"}', '{"type": "mesh", "file": "."}',
                         '{"type": "mesh", "file": ""}', '{"type": "mesh", "file": "/dev/null"}'], "obstacles[0].file", "mesh")
each(W, "/obstacles/0", ['{"type": "mesh"}', '{"type": "mesh", "file": 5}', '{"type": "mesh", "file": null}'], "obstacles[0].file")
each(W, "/obstacles/0", ['{"type": "mesh", "file": "a.stl", "scale": 0}', '{"type": "mesh", "file": "a.stl", "scale": -0.001}'],
     "obstacles[0].scale", "positive")
for bad in NOT_NUMBERS:  # null is an absent optional field (scale 1), as everywhere
    if bad != "null":
        row(W, "/obstacles/0", '{"type": "mesh", "file": "a.stl", "scale": %s}' % bad, "obstacles[0].scale")
each(W, "/obstacles/0", ['{"type": "mesh", "file": "a.stl", "offset_m": [1, 2]}', '{"type": "mesh", "file": "a.stl", "offset_m": 3}',
                         '{"type": "mesh", "file": "a.stl", "offset_m": [1, 2, "x"]}'], "obstacles[0].offset_m")
each(W, "/obstacles/3/center_m/0", ["1e5"], "clamp 1")
each(W, "/obstacles", ["{}", "5"], "obstacles")
each(W, "/octomap", ['{"file": 5}', '{"file": null}', '{}', "5"], "octomap")
each(W, "/name", ["5", "null"], "name")
each(W, "/family", ["5", "[]"], "family")
each(W, "/schema", ['"gantryplan.instance"', "5"], "schema")
each(W, "/version", ["2", "0", '"1"'], "version")
row(W, "-/workspace_m", "", "workspace_m", "missing")
row(W, "-/tool", "", "tool", "missing")
row(W, "-/travel_height_m", "", "travel_height_m", "missing")
row(W, "-/storage_m", "", "storage_m", "missing")
row(W, "-/tasks/0/position_m", "", "tasks[0].position_m", "missing")
for text, word in [("", "not valid JSON"), ("[1, 2", "not valid JSON"), ("[]", "must be a JSON object"), ("{}", "schema"), (DEEP, "nested deeper")]:
    row(W, "=", text, word)

# ---- solution (seeds/solution.json: nn on the instance seed), read as a warm start of that instance ----
S = "solution"
each(S, "/tours/0/visits/0/task", ["0", "-1", "5001", "4294967297"] + NOT_INTEGERS, "tours[0].visits[0].task")
each(S, "/tours/0/visits/0/task", ["13", "5000"], "not a feasible solution")
each(S, "/tours/0/visits/0/nails", ["-1", "1000000001", "4294967301", "-4294967295"] + NOT_INTEGERS, "tours[0].visits[0].nails")
each(S, "/tours/0/visits/0/nails", ["101", "1000000000", "0"], "not a feasible solution")
each(S, "/tours/0/visits/0/pass_through", ["1", '"yes"', "null"], "pass_through")
each(S, "/tours/0/visits", ["{}", "5", "null"], "tours[0].visits")
each(S, "/tours/0/visits", ["[]"], "not a feasible solution")
each(S, "/tours", ["{}", "5", "null"], "tours")
each(S, "/tours", ["[]"], "not a feasible solution")
each(S, "/tours/0", ["[]", "5"], "tours[0]")
each(S, "/instance", ['"frame-s7-001"', '""'], "instance")
each(S, "/instance", ["5", "[]"], "instance")
each(S, "/schema", ['"gantryplan.instance"', "null"], "schema")
each(S, "/version", ["2", "0"], "version")
row(S, "-/tours", "", "tours", "missing")
row(S, "-/tours/0/visits/0/nails", "", "nails", "missing")
for text, word in [("", "not valid JSON"), ("{\"tours\": [", "not valid JSON"), ("[]", "must be a JSON object"), (DEEP, "nested deeper")]:
    row(S, "=", text, word)

# ---- DIMACS .sd (tests/data/benchmarks/sdvrp/SET-4/eil22.sd: line 1 "21 6000", line 2 the demands,
# line 3 the depot, lines 4..24 the customers) ----
D = "sd"
for first, word in [("0 6000", "customer count"), ("-1 6000", "customer count"), ("5001 6000", "customer count"),
                    ("4294967317 6000", "customer count"), ("21.0 6000", "customer count"), ("x 6000", "customer count"),
                    ("1e1 6000", "customer count"), ("21 0", "capacity"), ("21 -6000", "capacity"), ("21 1000000001", "capacity"),
                    ("21 4294967296", "capacity"), ("21 6e3", "capacity"), ("21 nan", "capacity"),
                    ("22 6000", "ends early"), ("20 6000", "unexpected data")]:
    row(D, 1, first, word)
rest = "700 800 1400 2100 400 800 100 500 600 1200 1300 1300 300 900 2100 1000 900 2500 1800 700"
for d, word in [("-1", "demand of customer 1"), ("4294967301", "demand of customer 1"), ("1000000001", "demand of customer 1"),
                ("1e3", "demand of customer 1"), ("11OO", "demand of customer 1"), ("1000000000", "total demand"),
                ("70000000", "tours")]:
    row(D, 2, d + " " + rest, word)
for depot, word in [("nan 215", "x of the depot"), ("1e400 215", "x of the depot"), ("inf 215", "x of the depot"),
                    ("145 -nan", "y of the depot"), ("1e9 215", "coordinate of node 0"), ("145 0x", "y of the depot")]:
    row(D, 3, depot, word)
row(D, 4, "151", "ends early")
row(D, 4, "151 264 7", "unexpected data")
row(D, "+25", "1 2", "unexpected data")
row(D, "-24", "", "ends early")
for text, word in [("", "customer count"), ("\\n\\n", "customer count"), ("1 10\\n5\\n0 0\\n1e400 0\\n", "x of customer 1")]:
    row(D, "=", text, word)

# ---- TSPLIB .vrp (tests/data/benchmarks/cvrp/E-n22-k4.vrp: line 4 DIMENSION, 5 EDGE_WEIGHT_TYPE,
# 6 CAPACITY, 7 NODE_COORD_SECTION, 8..29 nodes, 30 DEMAND_SECTION, 31..52, 53 DEPOT_SECTION, 54 "1",
# 55 "-1", 56 EOF) ----
V = "vrp"
for line, word in [("DIMENSION : 1", "DIMENSION"), ("DIMENSION : 5002", "DIMENSION"), ("DIMENSION : 4294967318", "DIMENSION"),
                   ("DIMENSION : x", "DIMENSION"), ("DIMENSION : 21", "node id"), ("DIMENSION : 23", "DIMENSION is 23"),
                   ("DIMENSION :", "DIMENSION")]:
    row(V, 4, line, word)
row(V, 5, "EDGE_WEIGHT_TYPE : GEO", "EDGE_WEIGHT_TYPE")
row(V, 5, "EDGE_WEIGHT_TYPE : EXPLICIT", "EDGE_WEIGHT_TYPE")
for line in ["CAPACITY : 0", "CAPACITY : -5", "CAPACITY : 1e400", "CAPACITY : 4294967296", "CAPACITY : 1000000001", "CAPACITY : nan"]:
    row(V, 6, line, "CAPACITY")
for line, word in [("1 nan 215", "x of node 1"), ("1 1e400 215", "x of node 1"), ("1 145 inf", "y of node 1"),
                   ("0 145 215", "node id"), ("23 145 215", "node id"), ("1 145", "y of node 1"),
                   ("1 145 215 7", "unexpected"), ("2 145 215", "two coordinate lines"), ("1 1e9 215", "coordinate of node 0"),
                   ("4294967297 145 215", "node id")]:
    row(V, 8, line, word)
for line, word in [("1 -1", "demand of node 1"), ("1 4294967301", "demand of node 1"), ("1 5", "must be 0"),
                   ("1 0.5", "demand of node 1"), ("2 0", "two demand lines")]:
    row(V, 31, line, word)
row(V, 32, "2 1000000000", "total demand")
row(V, 32, "2 70000000", "tours")                                # Q 6000: 11 667 tours
for line, word in [("0", "depot id 0"), ("99", "depot id"), ("-5", "depot id"), ("1 2", "unexpected")]:
    row(V, 54, line, word)
row(V, "+55", "2", "second depot")
row(V, "+56", "3", "after the list's closing -1")
row(V, "-54", "", "DEPOT_SECTION")
row(V, "-53", "", "line 53", "demand of node 1", "line ends early")   # "1" read as a DEMAND_SECTION line
row(V, "-6", "", "missing CAPACITY")
row(V, "-4", "", "data before DIMENSION")
row(V, "+8", "DIMENSION : 22", "DIMENSION", "twice")       # a second DIMENSION, even the same, is ambiguous
row(V, "+30", "CAPACITY : 5000", "CAPACITY", "twice")
# ids within the first DIMENSION, then a smaller one: the coordinate and demand ids differ
row(V, "=", "NAME : t\\nDIMENSION : 4\\nCAPACITY : 10\\nNODE_COORD_SECTION\\n1 0 0\\n2 1 1\\n4 2 2\\nDIMENSION : 3\\n"
            "DEMAND_SECTION\\n1 0\\n2 1\\n3 1\\nDEPOT_SECTION\\n1\\n-1\\nEOF\\n", "DIMENSION")
for text, word in [("", "missing DIMENSION"), ("EOF", "missing DIMENSION"), ("NODE_COORD_SECTION\\n1 0 0", "data before DIMENSION")]:
    row(V, "=", text, word)

# ---- the command line, in-process (exit code 2, the option named) ----
C = "cli"
def cli(args, *words):
    row(C, args, 2, *words)

NUM_BAD = ["nan", "inf", "-inf", "1e400", "abc", "''"]
for v in NUM_BAD + ["0", "-1", "1e7"]:
    cli("solve --instance {instance} --time-limit " + v, "--time-limit")
for v in ["-1", "9223372036854775808", "18446744073709551616", "abc", "1.5", "1e3", "''"]:
    cli("solve --instance {instance} --seed " + v, "--seed")
for v in ["0", "-5", "1e400", "abc", "1000000000001", "4294967297.5"]:
    cli("solve --instance {instance} --iterations " + v, "--iterations")
cli("solve --instance {instance} --solver bogus", "bogus")
cli("solve --solver nn", "--instance")
cli("solve --instance /nonexistent/x.json", "/nonexistent/x.json")
cli("solve --instance /dev/zero", "/dev/zero")
cli("solve --instance {instance} --bogus 1", "--bogus")
cli("frobnicate", "unknown command", "frobnicate")
for v in ["0", "257", "-1", "nan", "4294967297", "abc"]:
    cli("plan --out {out} --threads " + v, "--threads")
for v in ["-1", "nan", "1e400", "1e9"]:
    cli("plan --out {out} --polish " + v, "--polish")
for v in ["0", "-1", "nan", "1e400"]:
    cli("plan --out {out} --time-limit " + v, "--time-limit")
cli("plan --out {out} --seed -1", "--seed")
for v in ["0 1 1", "nan 1 1", "-1 1 1", "1 1 1e400", "101 1 1"]:
    cli("plan --out {out} --max-velocity " + v, "--max-velocity")
for v in ["0 1 1", "1 1 inf"]:
    cli("plan --out {out} --max-acceleration " + v, "--max-acceleration")
for opt, vals in [("--approach-speed", ["0", "-1", "nan", "101"]), ("--approach-standoff", ["-1", "11", "nan"]),
                  ("--nail-seconds", ["-1", "3601", "nan"]), ("--refill-seconds", ["-1", "86401", "inf"]),
                  ("--sample-seconds", ["0", "-1", "nan", "3601"]), ("--validation-step", ["0", "1e-9", "2", "nan"])]:
    for v in vals:
        cli("plan --out {out} " + opt + " " + v, opt)
cli("plan --out {out} --scenario /nonexistent/cell.json", "/nonexistent/cell.json")
for opt, vals in [("--objective", ["fastest", "''"]), ("--moves", ["teleport", "2d"]),
                  ("--blend-tolerance", ["-1", "1.5", "nan", "inf"])]:
    for v in vals:
        cli("plan --out {out} " + opt + " " + v, opt)
        cli("costs --workcell {workcell} " + opt + " " + v, opt)
        cli("compare --count 1 " + opt + " " + v, opt)
        cli("bench cluttered --count 1 --out {out} " + opt + " " + v, opt)
for v in ["exakt", "''", "voxel"]:
    cli("workcells --out {out} --geometry " + v, "--geometry")
    cli("compare --count 1 --geometry " + v, "--geometry")
    cli("bench cluttered --count 1 --out {out} --geometry " + v, "--geometry")
for opt, vals in [("--count", ["0", "-1", "100001", "abc", "1.5"]), ("--capacity", ["0", "-1", "1000000001", "1e400", "4294967396"]),
                  ("--seed", ["-1", "abc"]), ("--demand-min", ["-1", "1000001"]), ("--joists", ["1", "41", "nan"]),
                  ("--tasks", ["-1", "1001", "abc"]), ("--openings", ["-1", "13"]), ("--door-share", ["-0.1", "1.5", "nan"]),
                  ("--joist-spacing", ["0", "nan", "11"]), ("--stud-spacing", ["0.1", "nan"]), ("--frames", ["1", "5"]),
                  ("--noggin-rows", ["5", "-1"]), ("--blocking-rows", ["7", "-1"]), ("--workspace-margin", ["-1", "51", "nan"])]:
    for v in vals:
        cli("generate --out {out} " + opt + " " + v, opt)
cli("generate", "--out")
for v in ["0", "-1", "100001"]:
    cli("workcells --out {out} --count " + v, "--count")
for v in ["0", "257"]:
    cli("costs --workcell {workcell} --threads " + v, "--threads")
for v in ["0", "-1", "10000001"]:
    cli("costs --workcell {workcell} --rrt-iterations " + v, "--rrt-iterations")
cli("costs --workcell {workcell} --rrt-range -1", "--rrt-range")
cli("costs --workcell /nonexistent/cell.json", "/nonexistent/cell.json")
for v in ["0", "-1", "100001"]:
    cli("compare --count " + v, "--count")
for v in ["0", "100001"]:
    cli("bench table2 --count " + v, "--count")
cli("bench table2 --time-limit nan", "--time-limit")
for opt, vals in [("--batch", ["0", "4097", "-1"]), ("--lr", ["0", "2", "nan"]), ("--minutes", ["0", "-1", "nan"]),
                  ("--heads", ["0", "65"]), ("--threads", ["0", "257"]), ("--embedding", ["0", "1025"]),
                  ("--min-tasks", ["9", "301"])]:
    for v in vals:
        cli("train --out {out} " + opt + " " + v, opt)
for v, words in [("ls", "--teacher"), ("ls@0", "budget"), ("ls@-1", "budget"), ("teleport@1", "teleport")]:
    cli("train --out {out} --teacher " + v, words)
cli("train --out {out} --teacher ls@0.1 --candidates 5", "candidates")

# ---- a WUP element (docs/elements.md), edited by line: every row one line, naming line and keyword ----
W = "wup"
row(W, 7, "ELM -5,2600,117,1;", "7: ELM: parameter 1 (lx)", "must not be negative")
row(W, 7, "ELM 2400,2600;", "7: ELM: parameter 3 (hz)", "is missing")
row(W, 13, "QS 2510,45,90;", "13: QS: parameter 4 (x)", "is missing")
row(W, 13, "QS 2510,,90,0,45,0,s,0;", "13: QS: parameter 2 (bx)", "is empty")
row(W, 13, "QS 2510,45,90,nan,45,0,s,0;", "13: QS: parameter 4 (x)", "not a number")
row(W, 13, "QS 2510,45,90,1e12,45,0,s,0;", "13: QS: parameter 4 (x)", "beyond")
row(W, "-18", "", "14: MODUL", "not closed by ENDMODUL")
row(W, "+11", "ENDMODUL;", "11: ENDMODUL", "no MODUL is open")
for bad, words in [("NR 22,20,22,2580,-160,10;", ["parameter 5 (a, spacing)", "must not be negative"]),
                   ("NR 22,20,22,2580,0,10;", ["parameter 5 (a, spacing)", "is 0 on a line of 2560 mm"]),
                   ("NR 22,20,22,2580,0.5,10;", ["parameter 5 (a, spacing)", "is under 1 mm"]),
                   ("NR 22,20,22,2580,160;", ["parameter 6 (i, unit)", "is missing"]),
                   ("NR 22,20,22,2580,160,1.5;", ["parameter 6 (i, unit)", "not a whole number"]),
                   ("NR 22,20,22,25800,160,10;", ["NR: nail at", "lies outside the element"]),
                   ("NR 22,20,22,2580,160,99;", ["NR: unit 99 is not a unit of", "units: 10, 20"]),
                   ("NR 0,0,1000000,0,1,10;", ["NR: the file's nail lines hold more than 1000000 nails"]),
                   ("NR 22,20,22,2580,160,10", ["29: NR: no ';' ends the statement"])]:
    row(W, 29, bad, *words)
row(W, "+35", "NBR 1,1,10;", "35: NBR", "must follow an NR")
row(W, 37, "KB 700,1200,5,Acw;", "37: KB", "an arc needs a PP point before it")
row(W, 38, "KB 700,1400,10,Acw;", "38: KB: parameter 3 (r, radius)", "shorter than half the chord")
row(W, 38, "KB 700,1400,100,Sideways;", "38: KB: parameter 4 (type)", "is not Acw")
row(W, "+42", "PSZ;", "42: PSZ", "outline of 0 points encloses no area")
row(W, 6, "ELA SIDEWAYS;", "6: ELA: parameter 1 (view)", "is not INNEN")
row(W, "+2", "PP 0,0;", "2: PP", "no polygon is open here")

# ---- the machine file (docs/elements.md "The machine file") ----
M = "machine"
each(M, "/units/0/magazine_nails", ["0", "-1", "1000000001", "1.5", '"100"'], "units[0].magazine_nails")
each(M, "/units/0/shot_s", ["-1", "3601", "nan", "null"], "units[0].shot_s")
each(M, "/units/0/feed_m_s", ["0", "-1", "101"], "units[0].feed_m_s")
each(M, "/units/0/change_s", ["-1", "1e400"], "units[0].change_s")
each(M, "/units/0/tool/shape", ['"sphere"', "1"], "units[0].tool.shape")
each(M, "/units/0/tool/size_m", ["[0.1, 0.1]", "[0.1, 0.1, 0]", "[0.1, 0.1, 11]"], "units[0].tool")
each(M, "/units/0/code", ["-1", "1e10"], "units[0].code")
row(M, "/units/1/code", "10", "unit code 10 appears twice")
each(M, "/units", ["[]", "{}", "null"], "units")
row(M, "-/units", "", "units")
each(M, "/nail_spacing", ['"sometimes"', "1"], "nail_spacing")
each(M, "/travel_height_m", ["0", "-1", "5", "nan"], "travel_height_m")
each(M, "/axes/max_velocity_m_s", ["[1, -1, 0.5]", "[1, 1]", "[0, 1, 1]", "[1, 1, 101]"], "axes.max_velocity_m_s")
each(M, "/axes/max_acceleration_m_s2", ["[2, 2, 0]", "[2, 2, 1001]"], "axes.max_acceleration_m_s2")
each(M, "/approach/speed_m_s", ["0", "-0.1"], "approach.speed_m_s")
each(M, "/approach/standoff_m", ["-0.01", "11"], "approach.standoff_m")
each(M, "/refill_station/refill_s", ["-1", "86401"], "refill_station.refill_s")
row(M, "/refill_station/position_m", "[1e9, 0, 0]", "coordinates must be finite")
row(M, "/table_m/max", "[0, 0, 0]", "table_m: max must exceed min")
row(M, "/table_m/max", "[1000, 6, 2]", "table_m: at most 200 m")
row(M, "/element_origin_m", "[1, 1]", "element_origin_m")
row(M, "/nails_framing", '"yes"', "nails_framing")
row(M, "/version", "2", "version")
row(M, "/schema", '"gantryplan.workcell"', "schema")
row(M, "=", "{", "line")

cli("inspect", "element")
cli("inspect /nonexistent/e.wup --out {out}", "/nonexistent/e.wup")
cli("inspect {wup} --machine /nonexistent/m.json --out {out}", "/nonexistent/m.json")
cli("inspect {wup} --machine /dev/zero --out {out}", "/dev/zero")
cli("inspect /dev/zero --out {out}", "/dev/zero")
cli("plan --out {out} --machine /nonexistent/m.json", "/nonexistent/m.json")
cli("costs --workcell {workcell} --machine /nonexistent/m.json", "/nonexistent/m.json")
cli("compare --out {out} --scenario {workcell} --machine /nonexistent/m.json", "/nonexistent/m.json")
cli("plan --element /nonexistent/e.wup --out {out}", "/nonexistent/e.wup")
cli("plan --element /dev/zero --out {out}", "/dev/zero")
cli("plan --element {wup} --machine /dev/zero --out {out}", "/dev/zero")
cli("plan --element {wup} --scenario {workcell} --out {out}", "--element and --scenario")
cli("plan --element {wup} --solver policy --out {out}", "does not plan nail lines")
cli("plan --element {wup} --moves 3d --out {out}", "--moves does not apply to --element")
cli("plan --element {wup} --costs teleport --out {out}", "teleport")
cli("plan --element {wup} --time-limit 0 --out {out}", "time-limit")
cli("compare --element {wup} --count 3 --out {out}", "--count does not apply to --element")
cli("compare --element /nonexistent/e.wup --out {out}", "/nonexistent/e.wup")

# Where a plan stands and its continuation ({plan}: a plan of the default scenario, {state}: its
# state at 30 s, both written by the test before these rows run).
cli("state --plan {plan} --time -1 --out {out}", "--time")
cli("state --plan {plan} --time 1e9 --out {out}", "outside the plan's")
cli("state --plan {plan} --event 99999 --out {out}", "event 99999", "plan's events")
cli("state --plan /nonexistent/plan.json --time 1 --out {out}", "/nonexistent/plan.json", "no such file")
cli("state --plan {instance} --time 1 --out {out}", "schema", "gantryplan.plan")
cli("replan --plan {plan} --state {state} --add-obstacle box:1,2,3 --out {out}", "--add-obstacle", "a box takes 6")
cli("replan --plan {plan} --state {state} --add-obstacle box:0,0,0,1e9,1e9,1e9 --out {out}", "--add-obstacle", "10000 m")
cli("replan --plan {plan} --state {state} --add-obstacle cylinder:1,1,-1,0,1 --out {out}", "--add-obstacle", "radius > 0")
cli("replan --plan {plan} --state {instance} --out {out}", "schema", "gantryplan.execution_state")
cli("replan --plan {plan} --state {state} --solver teleport --out {out}", "teleport")
cli("replan --plan {plan} --state /nonexistent/state.json --out {out}", "/nonexistent/state.json")
cli("state --element {wup} --phase nowhere --time 1 --out {out}", "--phase nowhere", "not a phase")
cli("replan --element {wup} --phase PLI1 --time 1 --failed-nail 99:99 --out {out}", "failed nail 99", "not a nail of phase PLI1")
cli("replan --element {wup} --phase PLI1 --time 1e9 --out {out}", "--time")
cli("replan --element {wup} --phase PLI1 --time 5 --add-line 0,0,0,0,0 --out {out}", "--add-line", "SPACING > 0")
cli("simulate --disruptions -1", "--disruptions")
cli("simulate --element {wup} --disruptions 1000001", "--disruptions")


here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "corpus.tsv"), "w") as f:
    f.write("# kind\ttarget\tbad\texpect  (written by make_corpus.py; see its docstring)\n")
    for r in rows:
        assert all("\t" not in c and "\n" not in c for c in r), r
        f.write("\t".join(r) + "\n")
print(len(rows), "rows;", {k: sum(1 for r in rows if r[0] == k) for k in sorted({r[0] for r in rows})})
