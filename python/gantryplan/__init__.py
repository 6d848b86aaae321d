"""gantryplan: obstacle-aware task planning for gantry nailing robots.

A workcell (tasks, obstacles, an OctoMap) -> a collision-free path-cost matrix -> an SDVRP
sequence (exact, local search, or the attention policy) -> a stitched, time-parameterised,
re-validated trajectory and its exports. See docs/python.md.

    import gantryplan as gp
    plan = gp.plan(gp.read_workcell(gp.default_scenario()))
    print(plan.result.cost, plan.trajectory.duration)
"""
from ._gantryplan import (  # noqa: F401
    __version__,
    Error,
    InfeasibleError,
    InputError,
    Instance,
    IoError,
    PathCostMatrix,
    ElementPlan,
    ExecutionState,
    Plan,
    Planner,
    PhasePlan,
    Solution,
    SolveResult,
    Trajectory,
    Validation,
    Visit,
    Workcell,
    continue_element,
    cost_matrix,
    data_directory,
    explain,
    default_scenario,
    generate_workcell,
    paper_instances,
    plan,
    plan_element,
    read_instance,
    read_state,
    replan,
    read_workcell,
    set_policy_threads,
    shipped_scenario,
    solve,
    solve_batch,
    state,
    solvers,
    write_instance,
)

__all__ = [name for name in dir() if not name.startswith("_")]
