"""pytest: the Python bindings do what the C++ library does, with numpy arrays."""
import os
import json

import numpy as np
import pytest

import gantryplan as gp


def test_solvers_on_paper_instances_are_valid_and_exact_is_best():
    instances = gp.paper_instances(seed=123, count=3)
    assert [i.num_tasks for i in instances] == [18, 18, 18]
    for inst in instances:
        exact = gp.solve(inst, "exact")
        assert exact.status == "optimal"
        for name in ("nn", "ls", "policy"):
            r = gp.solve(inst, name, time_limit=5)
            assert inst.validate(r.solution)
            assert r.cost == pytest.approx(inst.cost(r.solution))
            assert r.cost >= exact.cost - 1e-9


def test_solve_batch_gives_the_plans_of_one_at_a_time():
    instances = gp.paper_instances(seed=123, count=4)
    for name in ("policy", "nn"):
        batch = gp.solve_batch(instances, name)
        assert len(batch) == len(instances)
        for inst, r in zip(instances, batch):
            assert inst.validate(r.solution)
            assert r.cost == pytest.approx(gp.solve(inst, name).cost, abs=1e-12)


def test_instances_from_numpy_round_trip_and_bad_input_raises_input_error(tmp_path):
    nodes = np.array([[0, 0], [3, 0], [3, 4], [0, 4]], dtype=float)
    inst = gp.Instance.from_coordinates("square", nodes, [5, 6, 7], 10)
    assert inst.cost_matrix.shape == (4, 4)
    assert inst.cost_matrix[1, 2] == pytest.approx(4.0)
    gp.write_instance(str(tmp_path / "sq.json"), inst)
    back = gp.read_instance(str(tmp_path / "sq.json"))
    assert np.array_equal(back.cost_matrix, inst.cost_matrix)
    by_matrix = gp.Instance.from_matrix("m", inst.cost_matrix, [5, 6, 7], 10)
    assert gp.solve(by_matrix, "exact").cost == pytest.approx(gp.solve(inst, "exact").cost)
    with pytest.raises(gp.InputError, match="capacity"):
        gp.Instance.from_coordinates("bad", nodes, [5, 6, 7], 0)
    with pytest.raises(gp.InputError, match="nowhere.json"):
        gp.read_instance(str(tmp_path / "nowhere.json"))
    with pytest.raises(ValueError, match="unknown solver 'magic'"):
        gp.solve(inst, "magic")
    bad = gp.Solution([[(1, 5), (2, 6)]])  # task 3 never served
    check = inst.validate(bad)
    assert not check and not check.valid and any("task 3" in e for e in check.errors)
    assert "valid=False" in repr(check)


def test_cost_matrix_of_a_cluttered_workcell_detours_and_drives_the_sequence():
    w = gp.generate_workcell("beams", seed=123, index=0)
    straight = gp.cost_matrix(w, "euclidean")
    oracle = gp.cost_matrix(w, "oracle")
    assert oracle.costs.shape == straight.costs.shape == (w.tasks.shape[0] + 1,) * 2
    assert np.all(oracle.costs >= straight.costs - 1e-9)
    assert oracle.detour_pairs > 0
    i, j = np.unravel_index(np.argmax(oracle.costs - straight.costs), oracle.costs.shape)
    path = oracle.path(int(i), int(j))
    assert path.shape[1] == 3 and path.shape[0] > 2
    assert np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)) == pytest.approx(oracle.costs[i, j])
    inst = oracle.instance(w)
    assert inst.cost_source == "oracle"


def test_plan_end_to_end_gives_arrays_and_writes_the_exports(tmp_path):
    plan = gp.plan(gp.read_workcell(str(gp.default_scenario())), costs="oracle", solver="ls", time_limit=2)
    assert plan.valid
    assert plan.workcell.name == "beams-s123-000"
    # The shortest cycle by default: the sequence's cost is the seconds of the trajectory's moves.
    assert plan.trajectory.seconds_by_segment()["travel"] == pytest.approx(plan.result.cost, rel=1e-6)
    s = plan.trajectory.samples(0.1)
    assert s["position"].shape == (len(s["t"]), 3)
    assert np.all(np.diff(s["t"]) >= 0)
    assert s["t"][-1] == pytest.approx(plan.trajectory.duration)
    assert "nail" in set(s["kind"])
    plan.write(str(tmp_path / "out"))
    doc = json.loads((tmp_path / "out" / "plan.json").read_text())
    assert doc["schema"] == "gantryplan.plan"
    assert set(os.listdir(tmp_path / "out")) >= {"plan.json", "trajectory.csv", "program.gcode", "plan.svg"}
    with pytest.raises(gp.InputError):
        gp.plan(plan.workcell, costs="teleport")


def test_plan_in_3d_on_the_time_objective_is_quicker_and_says_how_it_moved(tmp_path):
    w = gp.read_workcell(str(gp.default_scenario()))
    plane = gp.plan(w, costs="oracle", solver="ls", time_limit=1, objective="distance", moves="plane", blend_tolerance=0)
    assert plane.trajectory.travel_length == pytest.approx(plane.result.cost, rel=1e-9)
    moves = gp.plan(w, costs="oracle", solver="ls", time_limit=1)  # the defaults: time, 3d, blends within 0.01 m
    assert moves.valid
    assert moves.trajectory.duration < plane.trajectory.duration
    moves.write(str(tmp_path / "out"))
    doc = json.loads((tmp_path / "out" / "plan.json").read_text())
    assert doc["settings"]["objective"] == "time" and doc["settings"]["moves"] == "3d"
    assert doc["moves"]["direct"] > 0
    with pytest.raises(gp.InputError):
        gp.plan(w, costs="oracle", solver="ls", time_limit=1, moves="teleport")


def test_hostile_arguments_raise_input_errors_never_crash_or_run_away():
    """docs/python.md: every argument bounded as the CLI bounds its options (issue #43's cases)."""
    w = gp.read_workcell(str(gp.default_scenario()))
    oracle = gp.cost_matrix(w, "oracle")
    n = oracle.costs.shape[0]
    for i, j in ((-1, 99999), (0, n), (n, 0), (-1, 0)):
        with pytest.raises(gp.InputError, match="the matrix has nodes"):
            oracle.path(i, j)
    inst = oracle.instance(w)
    with pytest.raises(gp.InputError, match="visits task 999"):
        inst.cost(gp.Solution([[(999, 5)]]))
    for count in (-1, 0, 10**9):
        with pytest.raises(gp.InputError, match="count"):
            gp.paper_instances(count=count)
    paper = gp.paper_instances(count=1)[0]
    for limit in (-1, 0, float("nan"), 1e300):
        with pytest.raises(gp.InputError, match="time_limit"):
            gp.solve(paper, "nn", time_limit=limit)
        with pytest.raises(gp.InputError, match="time_limit"):
            gp.solve_batch([paper], "nn", time_limit=limit)
    with pytest.raises(gp.InputError, match="threads"):
        gp.set_policy_threads(0)
    with pytest.raises(gp.InputError, match="warm_start"):
        gp.solve(paper, "ls", time_limit=1, warm_start=gp.Solution([[(999, 1)]]))
    plan = gp.plan(w, costs="oracle", solver="nn", time_limit=1)
    for dt in (1e-6, 1e-12, 0.0, -1.0, float("nan")):
        with pytest.raises(gp.InputError, match="sample interval"):
            plan.trajectory.samples(dt)
        with pytest.raises(gp.InputError, match="sample interval"):
            plan.trajectory.csv(dt)
    assert plan.trajectory.samples(0.01)["t"].shape[0] > 1000


def test_every_error_kind_is_a_gantryplan_error_and_its_builtin_kind():
    for kind, builtin in ((gp.InputError, ValueError), (gp.IoError, OSError), (gp.InfeasibleError, RuntimeError)):
        assert issubclass(kind, gp.Error) and issubclass(kind, builtin)
    with pytest.raises(gp.Error):
        gp.read_instance("/nonexistent/instance.json")
    with pytest.raises(ValueError):
        gp.paper_instances(count=-1)


def test_plan_element_sets_every_nail_and_writes_its_programs(tmp_path):
    wall = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "wup", "wall-latin1-crlf.wup")
    plan = gp.plan_element(wall)
    assert [p.name for p in plan.phases] == ["frame", "PLI1", "PLA1"]
    assert all(p.valid for p in plan.phases)
    assert sum(p.nails for p in plan.phases) == plan.nails
    for p in plan.phases:
        assert p.moves <= p.baselines["nearest_neighbour_moves"] + 1e-9
        assert sum(v.nails for t in p.solution.tours for v in t) == p.nails
    assert plan.cycle_seconds > 0 and "phase PLA1" in plan.summary()
    plan.write(str(tmp_path / "out"))
    assert {"plan.json", "plan.svg", "PLA1.gcode", "PLA1.html"} <= set(os.listdir(tmp_path / "out"))
    with pytest.raises(gp.InputError):
        gp.plan_element(wall, solver="policy")


def test_continue_element_owes_the_rest_of_the_phase_and_refuses_a_bad_stop():
    wall = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "wup", "wall-latin1-crlf.wup")
    plan = gp.plan_element(wall)
    inside = plan.phases[1]
    cont = gp.continue_element(plan, "PLI1", 0.5 * inside.trajectory.duration, cancelled_tasks=[1])
    assert [p.name for p in cont.phases] == ["PLI1", "PLA1"]
    assert all(p.valid for p in cont.phases)
    assert cont.phases[0].nails < inside.nails
    with pytest.raises(gp.InputError):
        gp.continue_element(plan, "PLX", 1.0)


def test_the_package_says_its_version_and_every_class_function_and_property_what_it_is():
    assert len(gp.__version__.split(".")) == 3 and all(part.isdigit() for part in gp.__version__.split("."))
    undocumented = []
    for name in dir(gp):
        if name.startswith("_"):
            continue
        thing = getattr(gp, name)
        if isinstance(thing, type):
            if issubclass(thing, Exception):
                continue
            if not (thing.__doc__ and len(thing.__doc__) > 20):
                undocumented.append(name)
            for member, value in vars(thing).items():
                if member.startswith("_"):
                    continue
                doc = value.__doc__ if isinstance(value, property) else getattr(value, "__doc__", "")
                # pybind11 writes a function's signature as its first line: a docstring adds more.
                lines = [line for line in (doc or "").split("\n") if line.strip()]
                if not lines or (not isinstance(value, property) and len(lines) < 2):
                    undocumented.append(name + "." + member)
        elif callable(thing) and len([line for line in (thing.__doc__ or "").split("\n") if line.strip()]) < 2:
            undocumented.append(name)
    assert undocumented == []


def test_solvers_are_kept_between_calls_and_answer_the_same():
    inst = gp.paper_instances(seed=11, count=1)[0]
    first = gp.solve(inst, solver="policy")
    again = gp.solve(inst, solver="policy")
    def stops(result):
        return [[(v.task, v.nails) for v in tour] for tour in result.solution.tours]

    assert again.cost == first.cost and stops(again) == stops(first)
    for _ in range(2):  # a name that is not a solver is refused every time, never kept
        with pytest.raises(gp.InputError):
            gp.solve(inst, solver="teleport")


def test_an_instance_gives_the_demands_its_constructors_take():
    coordinates = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]])
    inst = gp.Instance.from_coordinates("three", coordinates, [5, 7], 10)
    assert inst.demands == [5, 7] and inst.num_tasks == 2 and inst.total_demand == 12
    result = gp.solve(inst, solver="exact")
    assert inst.validate(result.solution) and "solver='exact'" in repr(result)


def test_a_plan_stopped_halfway_is_continued_with_what_it_still_owes(tmp_path):
    plan = gp.plan(gp.read_workcell(str(gp.default_scenario())), costs="oracle", solver="exact")
    half = gp.state(plan, plan.trajectory.duration / 2)
    assert 0 < half.owed_nails < plan.instance.total_demand and sum(half.owed) == half.owed_nails
    half.write(str(tmp_path / "state.json"))
    back = gp.read_state(str(tmp_path / "state.json"))
    assert back.owed_nails == half.owed_nails and back.plan_id == half.plan_id
    going_on = gp.replan(plan, back)
    assert going_on.valid and going_on.trajectory.duration < plan.trajectory.duration
    assert sum(v.nails for tour in going_on.result.solution.tours for v in tour) == half.owed_nails
    # A box set down in the middle of the table: the continuation goes around it, still valid.
    around = gp.replan(plan, back, added_boxes=[(2.0, 1.0, 0.0, 2.2, 1.2, 1.5)])
    assert around.valid
    with pytest.raises(gp.InputError):
        gp.state(plan, plan.trajectory.duration + 10)


def test_a_planner_keeps_its_solvers_and_their_models_between_plans(tmp_path):
    # The model is read on a solver's first decode and kept: once the planner has planned and
    # replanned, the file may go and it still plans the same; a one-shot plan() reads it again.
    model = tmp_path / "policy.pt"
    model.write_bytes(open(os.path.join(gp.data_directory(), "models", "path-aware.pt"), "rb").read())
    cell = gp.read_workcell(str(gp.default_scenario()))
    planner = gp.Planner(costs="oracle", solver="policy", model=str(model))
    assert "solver='policy'" in repr(planner)
    first = planner.plan(cell)
    half = gp.state(first, first.trajectory.duration / 2)
    assert planner.replan(first, half).valid
    model.unlink()
    again = planner.plan(cell)
    assert again.result.cost == first.result.cost and again.id == first.id
    going_on = planner.replan(first, half, added_boxes=[(2.0, 1.0, 0.0, 2.2, 1.2, 1.5)])
    assert going_on.valid and sum(v.nails for tour in going_on.result.solution.tours for v in tour) == half.owed_nails
    with pytest.raises(gp.InputError):
        gp.plan(cell, costs="oracle", solver="policy", model=str(model))
    with pytest.raises(gp.InputError):  # a bad setting fails when the planner is made, before any work
        gp.Planner(solver="teleport")
    with pytest.raises(gp.InputError):
        gp.Planner(time_limit=-1)


def test_explain_says_what_a_solver_would_decode_and_solves_nothing():
    inst = gp.paper_instances(seed=5, count=1)[0]
    plan = gp.explain(inst, solver="policy")
    assert plan.startswith("policy on ") and "the whole frame by the frame model" in plan
    assert "1. exact" in gp.explain(inst)  # auto proves small frames first
    with pytest.raises(gp.InputError):
        gp.explain(inst, solver="teleport")
