"""Hostile calls of every binding (issue #43, docs/robustness.md): wrong types, None, negative,
huge and NaN numbers, ids that do not exist, files that are not what they claim. Each must be
refused with a gantryplan error (or pybind's TypeError for a wrong type) naming what is wrong;
none may crash, hang or be accepted silently. One process: a crash fails the whole file."""
import math

import numpy as np
import pytest

import gantryplan as gp

NAN, INF = math.nan, math.inf


@pytest.fixture(scope="module")
def inst():
    return gp.paper_instances(seed=3, count=1)[0]


@pytest.fixture(scope="module")
def workcell():
    return gp.read_workcell(str(gp.default_scenario()))


@pytest.fixture(scope="module")
def plan(workcell):
    return gp.plan(workcell, costs="oracle", solver="nn")


def refused(call, *kinds):
    kinds = kinds or (gp.Error,)
    with pytest.raises(kinds) as e:
        call()
    assert str(e.value).strip(), "refused without a message"
    return str(e.value)


@pytest.mark.parametrize("count", [-1, 0, 10**9, 2**63])
def test_paper_instances_bounds_its_count(count):
    refused(lambda: gp.paper_instances(seed=1, count=count), gp.InputError, TypeError, OverflowError)


@pytest.mark.parametrize("capacity", [-5, 0, 2**40])
def test_paper_instances_bounds_its_capacity(capacity):
    refused(lambda: gp.paper_instances(seed=1, count=1, capacity=capacity), gp.InputError, TypeError, OverflowError)


@pytest.mark.parametrize("limit", [0, -1, NAN, INF, 1e300])
def test_solve_bounds_its_time_limit(inst, limit):
    assert "time_limit" in refused(lambda: gp.solve(inst, solver="nn", time_limit=limit), gp.InputError)


@pytest.mark.parametrize("solver", ["", "teleport", "policy; rm -rf /", "x" * 10000])
def test_solve_names_an_unknown_solver(inst, solver):
    refused(lambda: gp.solve(inst, solver=solver), gp.InputError)


def test_solve_refuses_a_warm_start_that_does_not_fit(inst):
    refused(lambda: gp.solve(inst, solver="ls", time_limit=1, warm_start=gp.Solution([[(999, 5)]])), gp.InputError)
    refused(lambda: gp.solve(inst, solver="ls", time_limit=1, warm_start=gp.Solution([[(1, -5)]])), gp.InputError)


def test_solve_refuses_wrong_types(inst):
    refused(lambda: gp.solve(None, solver="nn"), TypeError)
    refused(lambda: gp.solve(inst, solver=None), TypeError)
    refused(lambda: gp.solve_batch([inst, None], solver="nn"), TypeError)


def test_a_solution_of_tasks_that_do_not_exist_is_invalid_not_a_crash(inst):
    for tours in ([[(999, 5)]], [[(-1, 5)]], [[(0, 5)]], [[(1, 10**9)]]):
        check = inst.validate(gp.Solution(tours))
        assert not check and check.errors
    for tours in ([[(999, 5)]], [[(-1, 5)]], [[(0, 5)]]):  # no travel to price: refused by name
        assert "has tasks 1.." in refused(lambda: inst.cost(gp.Solution(tours)), gp.InputError)
    assert inst.cost(gp.Solution([[(1, 10**9)]])) > 0  # its travel is priced; validate() says it overfills


@pytest.mark.parametrize("capacity", [0, -1, 2**40])
def test_instances_refuse_a_bad_capacity(capacity):
    nodes = np.array([[0.0, 0.0], [1.0, 0.0]])
    refused(lambda: gp.Instance.from_coordinates("bad", nodes, [5], capacity), gp.InputError, TypeError, OverflowError)


def test_instances_refuse_bad_shapes_and_numbers():
    refused(lambda: gp.Instance.from_coordinates("bad", np.array([[0.0, 0.0]]), [5], 10), gp.InputError)
    refused(lambda: gp.Instance.from_coordinates("bad", np.array([[0.0, 0.0], [NAN, 1.0]]), [5], 10), gp.InputError)
    refused(lambda: gp.Instance.from_coordinates("bad", np.array([[0.0, 0.0], [1.0, 1.0]]), [-5], 10), gp.InputError)
    refused(lambda: gp.Instance.from_coordinates("bad", np.array([[0.0, 0.0], [1.0, 1.0]]), [5, 6], 10), gp.InputError)
    refused(lambda: gp.Instance.from_matrix("bad", np.array([[0.0, 1.0], [1.0, -1.0]]), [5], 10), gp.InputError)
    refused(lambda: gp.Instance.from_matrix("bad", np.array([[0.0, INF], [INF, 0.0]]), [5], 10), gp.InputError)
    refused(lambda: gp.Instance.from_matrix("bad", np.zeros((2, 3)), [5], 10), gp.InputError)


def test_path_ids_out_of_range_are_refused(workcell):
    m = gp.cost_matrix(workcell, "oracle")
    n = m.costs.shape[0]
    for i, j in ((-1, 0), (0, n), (n, 0), (99999, 1), (0, -99999)):
        refused(lambda: m.path(i, j), gp.InputError, TypeError, OverflowError)


@pytest.mark.parametrize("builder", ["", "teleport", None])
def test_cost_matrix_names_an_unknown_builder(workcell, builder):
    refused(lambda: gp.cost_matrix(workcell, builder), gp.InputError, TypeError)


@pytest.mark.parametrize("dt", [0, -1, NAN, 1e-12, INF])
def test_trajectory_sampling_is_bounded(plan, dt):
    refused(lambda: plan.trajectory.samples(dt), gp.InputError)
    refused(lambda: plan.trajectory.csv(dt), gp.InputError)


@pytest.mark.parametrize("kwargs", [dict(time_limit=-1), dict(time_limit=NAN), dict(polish=-1), dict(clearance=-0.001),
                                    dict(clearance=2.0), dict(clearance=NAN), dict(blend_tolerance=-1), dict(objective="speed"),
                                    dict(moves="4d"), dict(costs="teleport"), dict(solver="teleport")])
def test_plan_refuses_each_bad_setting_by_name(workcell, kwargs):
    refused(lambda: gp.plan(workcell, **kwargs), gp.InputError)


@pytest.mark.parametrize("time", [-1, NAN, INF, 1e12])
def test_state_refuses_a_time_the_plan_does_not_have(plan, time):
    refused(lambda: gp.state(plan, time), gp.InputError)


def test_replan_refuses_a_box_on_the_tool_and_a_state_of_another_plan(plan, workcell, tmp_path):
    half = gp.state(plan, plan.trajectory.duration / 2)
    x, y, z = half.tool_position[0]
    refused(lambda: gp.replan(plan, half, added_boxes=[(x - 0.1, y - 0.1, 0.0, x + 0.1, y + 0.1, 2.0)]), gp.InputError, gp.InfeasibleError)
    other = gp.plan(workcell, costs="oracle", solver="exact")
    if other.trajectory.duration != plan.trajectory.duration:
        refused(lambda: gp.replan(other, half), gp.InputError)
    (tmp_path / "state.json").write_text('{"schema": "gantryplan.execution_state", "version": 1}')
    refused(lambda: gp.read_state(str(tmp_path / "state.json")), gp.InputError)
    refused(lambda: gp.read_state(str(tmp_path / "missing.json")), gp.InputError)


def test_readers_refuse_files_that_are_not_what_they_claim(tmp_path):
    (tmp_path / "cell.json").write_text("{ not json")
    refused(lambda: gp.read_workcell(str(tmp_path / "cell.json")), gp.InputError)
    (tmp_path / "inst.json").write_text('{"schema": "gantryplan.instance", "version": 99}')
    refused(lambda: gp.read_instance(str(tmp_path / "inst.json")), gp.InputError)
    refused(lambda: gp.read_instance(str(tmp_path)), gp.InputError, gp.IoError)
    refused(lambda: gp.read_workcell("/dev/zero"), gp.InputError)
    (tmp_path / "wall.wup").write_text("VERSION 3.4;\nELM 1e9,1e9,1,1;\nNR 0,0,1e9,0,0.0001,10;\n")
    refused(lambda: gp.plan_element(str(tmp_path / "wall.wup"), costs="euclidean"), gp.InputError)


@pytest.mark.parametrize("threads", [0, -1, 257, 2**40])
def test_policy_threads_are_bounded(threads):
    refused(lambda: gp.set_policy_threads(threads), gp.InputError, TypeError, OverflowError)


@pytest.mark.parametrize("family", ["", "castle", None])
def test_generate_workcell_names_an_unknown_family(family):
    refused(lambda: gp.generate_workcell(family, 1, 0), gp.InputError, TypeError)
