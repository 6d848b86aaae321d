// The compiled half of `import gantryplan`: thin bindings over the library's value types. Arrays
// cross as numpy arrays (metres, seconds, nails); gantryplan's errors become Python exceptions of
// the matching kind (docs/python.md).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "gantryplan/core/Error.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/environments/FloorFrameGenerator.h"
#include "gantryplan/environments/WorkcellGenerator.h"
#include "gantryplan/highlevel/CostEvaluator.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/highlevel/policy/PolicySolver.h"
#include "gantryplan/lowlevel/TrajectoryExport.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementPlan.h"
#include "gantryplan/pipeline/ExecutionState.h"
#include "gantryplan/pipeline/PlanFiles.h"
#include "gantryplan/pipeline/Replan.h"
#include "gantryplan/pipeline/Solvers.h"

namespace py = pybind11;
using namespace gantryplan;

namespace {
py::array_t<double> matrixArray(const std::vector<std::vector<double>>& rows) {
    const size_t n = rows.size(), m = n ? rows[0].size() : 0;
    py::array_t<double> out({n, m});
    auto a = out.mutable_unchecked<2>();
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < m; ++j) a(i, j) = rows[i][j];
    return out;
}

py::array_t<double> pointsArray(const std::vector<Point3>& points) {
    py::array_t<double> out({points.size(), size_t{3}});
    auto a = out.mutable_unchecked<2>();
    for (size_t i = 0; i < points.size(); ++i) a(i, 0) = points[i].x, a(i, 1) = points[i].y, a(i, 2) = points[i].z;
    return out;
}

std::vector<std::vector<double>> matrixFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& array) {
    if (array.ndim() != 2 || array.shape(0) != array.shape(1)) throw InputError("cost matrix must be a square 2-D array");
    std::vector<std::vector<double>> rows(static_cast<size_t>(array.shape(0)), std::vector<double>(static_cast<size_t>(array.shape(1))));
    auto a = array.unchecked<2>();
    for (py::ssize_t i = 0; i < array.shape(0); ++i)
        for (py::ssize_t j = 0; j < array.shape(1); ++j) rows[static_cast<size_t>(i)][static_cast<size_t>(j)] = a(i, j);
    return rows;
}

std::vector<Point3> pointsFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& array) {
    if (array.ndim() != 2 || (array.shape(1) != 2 && array.shape(1) != 3))
        throw InputError("coordinates must be an (n, 2) or (n, 3) array");
    std::vector<Point3> out;
    auto a = array.unchecked<2>();
    for (py::ssize_t i = 0; i < array.shape(0); ++i) out.push_back(Point3{a(i, 0), a(i, 1), array.shape(1) == 3 ? a(i, 2) : 0.0});
    return out;
}

// The binding bounds its arguments as the CLI bounds its options (docs/python.md): a value
// outside is an InputError (ValueError) naming the argument.
double requireNumber(const char* name, double value, double lo, double hi) {
    if (!std::isfinite(value) || value < lo || value > hi)
        throw InputError(std::string(name) + " is " + std::to_string(value) + ", expected a number in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    return value;
}
double requireTimeLimit(const char* name, double seconds) {
    if (!(seconds > 0)) throw InputError(std::string(name) + " must be positive seconds");
    return requireNumber(name, seconds, 0, 1e6);
}
long long requireInteger(const char* name, long long value, long long lo, long long hi) {
    if (value < lo || value > hi)
        throw InputError(std::string(name) + " is " + std::to_string(value) + ", expected " + std::to_string(lo) + ".." + std::to_string(hi));
    return value;
}
// A warm start the solvers would otherwise drop without a word must be a feasible solution.
void requireWarmStart(const Instance& instance, const std::optional<Solution>& warmStart) {
    if (!warmStart) return;
    const ValidationReport report = validateSolution(instance, *warmStart);
    if (!report.valid()) throw InputError("warm_start is not a feasible solution of instance '" + instance.name() + "': " + report.errors.front());
}

SolverRegistry registryFor(const std::string& model) {
    return shippedSolvers(model.empty() ? defaultPolicyFile() : std::filesystem::path(model));
}

// The shipped solver of that name reading `model`, made once per process and kept, so that a
// policy's models are loaded on its first decode and not again on every call (docs/python.md).
// Solvers are stateless between calls: one may serve calls from several threads at once.
const Solver& keptSolver(const std::string& name, const std::string& model) {
    static std::mutex mutex;
    static std::map<std::pair<std::string, std::string>, std::unique_ptr<Solver>> kept;
    const std::lock_guard<std::mutex> lock(mutex);
    std::unique_ptr<Solver>& s = kept[{name, model}];
    if (!s) {
        try {
            s = registryFor(model).create(name);
        } catch (...) {
            kept.erase({name, model});
            throw;
        }
    }
    return *s;
}

// plan()'s and Planner()'s settings, bounded as the CLI bounds its options.
PlanSettings planSettingsFrom(const std::string& costs, const std::string& solver, const std::string& model, double timeLimit,
                              double polish, std::uint64_t seed, const std::string& cache, const std::string& objective,
                              const std::string& moves, double blendTolerance, double clearance) {
    requireTimeLimit("time_limit", timeLimit);
    requireNumber("polish", polish, 0, PlanSettings::kMaxSeconds);
    requireNumber("clearance", clearance, 0, PlanSettings::kMaxClearance);
    PlanSettings s;
    s.costs = costs;
    s.solver = solver;
    s.model = model;
    s.timeLimitSeconds = timeLimit;
    s.polishSeconds = polish;
    s.seed = seed;
    s.cache = cache;
    s.motion = MotionSettings::fromNames(objective, moves, blendTolerance);
    s.clearance = clearance;
    return s;
}
#define PLAN_SETTINGS_ARGS                                                                                         \
    py::arg("costs") = "rrtstar", py::arg("solver") = "auto", py::arg("model") = "", py::arg("time_limit") = 60.0, \
    py::arg("polish") = 0.0, py::arg("seed") = 1, py::arg("cache") = "",                                           \
    py::arg("objective") = toString(MotionSettings::shortestCycle().objective),                                    \
    py::arg("moves") = movesName(MotionSettings::shortestCycle().threeD),                                          \
    py::arg("blend_tolerance") = MotionSettings::shortestCycle().blendTolerance,                                   \
    py::arg("clearance") = PlanSettings::kDefaultClearance

ReplanSettings keptReplanSettings(const PlanSettings& s) {
    ReplanSettings r;
    r.solver = s.solver;
    r.model = s.model;
    r.seed = s.seed;
    r.threads = s.threads;
    return r;
}

// A Planner and a Replanner of the same solver, model and seed: what gp.Planner keeps.
struct KeptPlanner {
    explicit KeptPlanner(PlanSettings s) : planner(s), replanner(keptReplanSettings(s)) {}
    Planner planner;
    Replanner replanner;
};

// Boxes (x0, y0, z0, x1, y1, z1) that appeared, named as `replan --add-obstacle` names them.
WorldChange addedBoxes(const std::vector<std::array<double, 6>>& boxes) {
    WorldChange change;
    for (const auto& b : boxes)
        change.addBoxes.push_back(
            {{b[0], b[1], b[2]}, {b[3], b[4], b[5]}, "added obstacle " + std::to_string(change.addBoxes.size() + 1)});
    return change;
}

py::dict trajectorySamples(const Trajectory& t, double dt) {
    if (!(dt > 0)) throw InputError("sample interval must be positive");
    const auto samples = t.sample(dt);
    const size_t n = samples.size();
    py::array_t<double> time(n), position({n, size_t{3}}), velocity({n, size_t{3}});
    py::array_t<int> segment(n), node(n), tour(n);
    std::vector<std::string> kind(n);
    auto ti = time.mutable_unchecked<1>();
    auto p = position.mutable_unchecked<2>(), v = velocity.mutable_unchecked<2>();
    auto si = segment.mutable_unchecked<1>(), ni = node.mutable_unchecked<1>(), ri = tour.mutable_unchecked<1>();
    for (size_t k = 0; k < n; ++k) {
        const TrajectorySample& s = samples[k];
        ti(k) = s.time;
        p(k, 0) = s.position.x, p(k, 1) = s.position.y, p(k, 2) = s.position.z;
        v(k, 0) = s.velocity.x, v(k, 1) = s.velocity.y, v(k, 2) = s.velocity.z;
        si(k) = s.segment;
        const bool has = s.segment >= 0 && s.segment < static_cast<int>(t.segments().size());
        const TrajectorySegment* seg = has ? &t.segments()[static_cast<size_t>(s.segment)] : nullptr;
        ni(k) = seg ? seg->node : 0;
        ri(k) = seg ? seg->tour : 0;
        kind[k] = seg ? toString(seg->kind) : "";
    }
    py::dict d;
    d["t"] = time;
    d["position"] = position;
    d["velocity"] = velocity;
    d["segment"] = segment;
    d["node"] = node;
    d["tour"] = tour;
    d["kind"] = kind;
    return d;
}
}  // namespace

PYBIND11_MODULE(_gantryplan, m) {
    m.doc() = "gantryplan: obstacle-aware task planning for gantry nailing robots (SDVRP)";
    m.attr("__version__") = gantryplanVersion();

    // Errors by category (core/Error.h): Python callers catch the kind they can act on.
    static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
    // Each is a gp.Error too (`except gp.Error` catches every kind), and the built-in kind it is.
    static py::object inputBases = py::make_tuple(error, py::handle(PyExc_ValueError));
    static py::object ioBases = py::make_tuple(error, py::handle(PyExc_OSError));
    static py::exception<InputError> inputError(m, "InputError", inputBases);
    static py::exception<InfeasibleError> infeasibleError(m, "InfeasibleError", error.ptr());
    static py::exception<IoError> ioError(m, "IoError", ioBases);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const Error& e) {
            switch (e.category()) {
                case ErrorCategory::Input: PyErr_SetString(inputError.ptr(), e.what()); return;
                case ErrorCategory::Infeasible: PyErr_SetString(infeasibleError.ptr(), e.what()); return;
                case ErrorCategory::Io: PyErr_SetString(ioError.ptr(), e.what()); return;
                case ErrorCategory::Internal: PyErr_SetString(error.ptr(), e.what()); return;
            }
        }
    });

    py::class_<Visit>(m, "Visit",
                      "one stop of a tour: the task, the nails set there (a split delivery sets part of a demand); for a nail "
                      "line also the nail it starts at (station) and its direction (reversed)")
        .def_readonly("task", &Visit::task, "the task visited (1-based)")
        .def_readonly("nails", &Visit::nails, "nails set at this visit")
        .def_readonly("pass_through", &Visit::passThrough, "a visit that only passes (non-metric matrices): sets no nails")
        .def_readonly("station", &Visit::station, "a nail line's visit: the nail it starts at (0-based)")
        .def_readonly("reversed", &Visit::reversed, "a nail line's visit: toward the line's first nail")
        .def("__repr__",
             [](const Visit& v) { return "Visit(task=" + std::to_string(v.task) + ", nails=" + std::to_string(v.nails) + ")"; });

    py::class_<Solution>(
        m, "Solution",
        "tours of visits from and back to the storage, each within the magazine; validate and price it with an Instance")
        .def(py::init([](const std::vector<std::vector<std::pair<int, int>>>& tours) {
                 Solution s;
                 for (const auto& t : tours) {
                     s.tours.emplace_back();
                     for (const auto& [task, nails] : t) s.tours.back().visits.push_back(Visit::delivery(task, nails));
                 }
                 return s;
             }),
             py::arg("tours"), "tours as lists of (task, nails) pairs")
        .def_property_readonly(
            "tours",
            [](const Solution& s) {
                std::vector<std::vector<Visit>> out;
                for (const Tour& t : s.tours) out.push_back(t.visits);
                return out;
            },
            "lists of Visits, one list a tour")
        .def("__str__", [](const Solution& s) { return formatSolution(s); })
        .def("__eq__", [](const Solution& a, const Solution& b) { return a == b; });

    py::class_<ValidationReport>(m, "Validation",
                                 "the independent feasibility check of a solution: true when valid; errors says what is wrong")
        .def_property_readonly("valid", &ValidationReport::valid, "whether the solution is feasible")
        .def_readonly("errors", &ValidationReport::errors, "what makes it infeasible, one line each (empty when valid)")
        .def("__bool__", &ValidationReport::valid)
        .def("__repr__", [](const ValidationReport& r) {
            return r.valid() ? std::string("Validation(valid=True)")
                             : "Validation(valid=False, " + std::to_string(r.errors.size()) + " errors: " + r.summary() + ")";
        });

    py::class_<Instance>(m, "Instance",
                         "an SDVRP instance: tasks with nail demands, a magazine of capacity nails, a cost matrix (metres or "
                         "seconds) and its source")
        .def_static(
            "from_coordinates",
            [](const std::string& name, const py::array_t<double>& nodes, const std::vector<int>& demands, int capacity) {
                return Instance::fromCoordinates(name, pointsFrom(nodes), demands, capacity);
            },
            py::arg("name"), py::arg("nodes"), py::arg("demands"), py::arg("capacity"),
            "node 0 is the storage; demands of tasks 1..n in nails; 2-D Euclidean costs")
        .def_static(
            "from_matrix",
            [](const std::string& name, const py::array_t<double>& matrix, const std::vector<int>& demands, int capacity,
               const std::optional<py::array_t<double>>& nodes) {
                return Instance::fromMatrix(name, matrixFrom(matrix), demands, capacity, nodes ? pointsFrom(*nodes) : std::vector<Point3>{});
            },
            py::arg("name"), py::arg("matrix"), py::arg("demands"), py::arg("capacity"), py::arg("nodes") = py::none())
        .def_property_readonly("name", &Instance::name, "the instance's name")
        .def_property_readonly("num_tasks", &Instance::numTasks, "tasks, not counting the storage")
        .def_property_readonly("capacity", &Instance::capacity, "magazine capacity Q, nails")
        .def_property_readonly(
            "demands", [](const Instance& i) { return std::vector<int>(i.demands().begin() + 1, i.demands().end()); },
            "nails of tasks 1..n, as the constructors take them (the storage, node 0, has none)")
        .def_property_readonly("total_demand", &Instance::totalDemand, "nails of all tasks")
        .def_property_readonly(
            "cost_matrix", [](const Instance& i) { return matrixArray(i.matrixRows()); },
            "(n+1) x (n+1) travel costs, node 0 the storage (metres, or seconds on a move table)")
        .def_property_readonly(
            "coordinates", [](const Instance& i) { return pointsArray(i.coordinates()); },
            "(n+1) x 3 node positions, m (empty when the instance has none)")
        .def_property_readonly("cost_source", &Instance::costSource,
                               "where the costs came from (euclidean, oracle, rrtstar, ...)")
        .def("with_capacity", &Instance::withCapacity, py::arg("capacity"), "the same instance with another magazine capacity")
        .def(
            "cost", [](const Instance& i, const Solution& s) { return solutionCost(i, s); }, py::arg("solution"),
            "travel of a solution, metres (the one cost evaluation)")
        .def(
            "validate", [](const Instance& i, const Solution& s) { return validateSolution(i, s); }, py::arg("solution"),
            "the independent feasibility check: a Validation, true when the solution is valid (.errors says why not)")
        .def("__repr__", [](const Instance& i) {
            return "Instance('" + i.name() + "', tasks=" + std::to_string(i.numTasks()) + ", Q=" + std::to_string(i.capacity()) + ")";
        });
    m.def("read_instance", &readInstanceFile, py::arg("path"), "gantryplan JSON, DIMACS .sd or TSPLIB .vrp");
    m.def("write_instance", &writeInstanceFile, py::arg("path"), py::arg("instance"), "writes an instance as gantryplan JSON");
    m.def(
        "paper_instances",
        [](std::uint64_t seed, int count, int capacity) {
            requireInteger("count", count, 1, 100000);
            requireInteger("capacity", capacity, 1, InstanceBounds::maxCapacityNails);
            FloorFrameRules rules;
            rules.capacityNails = capacity;
            return FloorFrameGenerator(rules).batch(seed, count);
        },
        py::arg("seed") = 123, py::arg("count") = 100, py::arg("capacity") = 100, "the paper's §4.1 floor frames");

    py::class_<SolveResult>(
        m, "SolveResult",
        "what a solver returned: the solution, its cost, the solver, the status (optimal, feasible, ...) and the seconds it took")
        .def_readonly("solution", &SolveResult::solution, "the tours")
        .def_readonly("cost", &SolveResult::cost, "its cost on the instance's matrix")
        .def_property_readonly(
            "status", [](const SolveResult& r) { return toString(r.stats.status); },
            "optimal, feasible, time-limit, no-solution, ...")
        .def_property_readonly(
            "seconds", [](const SolveResult& r) { return r.stats.seconds; }, "solve time, s")
        .def_property_readonly(
            "lower_bound", [](const SolveResult& r) { return r.stats.lowerBound; },
            "a proven lower bound on the optimum, where the solver gives one (else 0)")
        .def_property_readonly(
            "solver", [](const SolveResult& r) { return r.stats.solver; }, "the solver that produced it")
        .def("__repr__", [](const SolveResult& r) {
            std::ostringstream os;
            os << "SolveResult(solver='" << r.stats.solver << "', status=" << toString(r.stats.status) << ", cost=" << r.cost
               << ", tours=" << r.solution.tours.size() << ", seconds=" << r.stats.seconds << ")";
            return os.str();
        });
    m.def("solvers", [] { return registryFor("").names(); }, "names of the shipped solvers");
    m.def(
        "solve",
        [](const Instance& instance, const std::string& solver, double timeLimit, std::uint64_t seed, const std::string& model,
           const std::optional<Solution>& warmStart) {
            requireTimeLimit("time_limit", timeLimit);
            requireWarmStart(instance, warmStart);
            const Solver& s = keptSolver(solver, model);
            SolveOptions options;
            options.timeLimitSeconds = timeLimit;
            options.seed = seed;
            options.warmStart = warmStart;
            py::gil_scoped_release release;
            return solveValidated(s, instance, options);
        },
        py::arg("instance"), py::arg("solver") = "ls", py::arg("time_limit") = 60.0, py::arg("seed") = 1, py::arg("model") = "",
        py::arg("warm_start") = py::none(), "solve and validate; model: policy file for the policy solvers");
    m.def(
        "explain",
        [](const Instance& instance, const std::string& solver, double timeLimit, const std::string& model) {
            requireTimeLimit("time_limit", timeLimit);
            SolveOptions options;
            options.timeLimitSeconds = timeLimit;
            return keptSolver(solver, model).explain(instance, options);
        },
        py::arg("instance"), py::arg("solver") = "auto", py::arg("time_limit") = 60.0, py::arg("model") = "",
        "what `solver` would do on `instance` (`gantryplan solve --explain`): a policy's decode plan, auto's steps; "
        "solves nothing");
    m.def(
        "solve_batch",
        [](const std::vector<Instance>& instances, const std::string& solver, double timeLimit, std::uint64_t seed,
           const std::string& model) {
            requireTimeLimit("time_limit", timeLimit);
            const Solver& s = keptSolver(solver, model);
            SolveOptions options;
            options.timeLimitSeconds = timeLimit;
            options.seed = seed;
            py::gil_scoped_release release;
            return solveValidatedBatch(s, instances, options);
        },
        py::arg("instances"), py::arg("solver") = "policy", py::arg("time_limit") = 60.0, py::arg("seed") = 1, py::arg("model") = "",
        "solve and validate many instances: the policy solvers decode them as one batch (the same plans as one at a time; "
        "seconds is each instance's share), the others one at a time");
    m.def(
        "set_policy_threads",
        [](int threads) { setPolicyComputeThreads(static_cast<int>(requireInteger("threads", threads, 1, 256))); },
        py::arg("threads"), "threads of torch's CPU pool for every policy in this process (1..256)");

    py::class_<Workcell>(m, "Workcell",
                         "a gantry workcell: workspace, storage, tasks, obstacles (boxes, cylinders, meshes, an OctoMap), the "
                         "tool and its magazine (docs/workcells.md)")
        .def_readonly("name", &Workcell::name, "the workcell's name")
        .def_readonly("family", &Workcell::family, "the generator family it came from (\"\" when hand-made)")
        .def_readonly("capacity", &Workcell::capacityNails, "magazine capacity, nails")
        .def_readonly("travel_height", &Workcell::travelHeight, "tool-tip height for moves, m")
        .def_property_readonly(
            "storage", [](const Workcell& w) { return pointsArray({w.storage}); }, "1 x 3 position of the refill station, m")
        .def_property_readonly(
            "tasks",
            [](const Workcell& w) {
                std::vector<Point3> p;
                for (const auto& t : w.tasks) p.push_back(t.position);
                return pointsArray(p);
            },
            "n x 3 nailing points, m")
        .def_property_readonly(
            "demands",
            [](const Workcell& w) {
                std::vector<int> d;
                for (const auto& t : w.tasks) d.push_back(t.demandNails);
                return d;
            },
            "nails of tasks 1..n")
        .def_property_readonly(
            "boxes",
            [](const Workcell& w) {
                std::vector<std::pair<py::array_t<double>, py::array_t<double>>> out;
                for (const BoxObstacle& b : w.boxes) out.push_back({pointsArray({b.min}), pointsArray({b.max})});
                return out;
            },
            "(min, max) corners of each box obstacle, m")
        .def("euclidean_instance", &Workcell::euclideanInstance, "its SDVRP instance on straight-line distances")
        .def(
            "write", [](const Workcell& w, const std::filesystem::path& path) { writeWorkcellFile(path, w); }, py::arg("path"),
            "writes the workcell file (gantryplan.workcell)");
    m.def("read_workcell", &readWorkcellFile, py::arg("path"), "a workcell file (docs/workcells.md)");
    m.def(
        "generate_workcell",
        [](const std::string& family, std::uint64_t seed, int index) {
            return WorkcellGenerator().generate(parseWorkcellFamily(family), seed, index);
        },
        py::arg("family"), py::arg("seed") = 123, py::arg("index") = 0, "a random cluttered workcell (docs/workcells.md)");
    m.def(
        "default_scenario", [] { return defaultScenarioFile(); }, "the shipped default scenario's file");
    m.def("shipped_scenario", &shippedScenario, py::arg("file_name"), "a shipped scenario's file by name");
    m.def("data_directory", &dataDirectory, "where shipped data (models, scenarios, machines) is found");

    py::class_<PathCostMatrix>(
        m, "PathCostMatrix",
        "collision-free travel costs between the storage and every task (m), with the path behind each entry (docs/lowlevel.md)")
        .def_property_readonly("builder", &PathCostMatrix::builder, "the builder that made it (rrtstar, oracle, euclidean)")
        .def_property_readonly(
            "costs", [](const PathCostMatrix& c) { return matrixArray(c.costs()); }, "(n+1) x (n+1) collision-free travel, m")
        .def(
            "path", [](const PathCostMatrix& c, int i, int j) { return pointsArray(c.path(i, j)); }, py::arg("i"), py::arg("j"),
            "k x 3 collision-free polyline from node i to node j at travel height (InputError for a node that does not exist)")
        .def_property_readonly("detour_pairs", &PathCostMatrix::detourPairs, "pairs whose path bends around an obstacle")
        .def_property_readonly("straight_pairs", &PathCostMatrix::straightPairs, "pairs whose path is straight")
        .def_readonly("seconds", &PathCostMatrix::seconds, "build time, s")
        .def_readonly("from_cache", &PathCostMatrix::fromCache, "read from a cache entry instead of built")
        .def("instance", &PathCostMatrix::instance, py::arg("workcell"), "the workcell's SDVRP instance on these costs");
    m.def(
        "cost_matrix",
        [](const Workcell& w, const std::string& builder, std::uint64_t seed, int threads, const std::string& cache) {
            CostMapOptions o;
            o.seed = seed;
            o.threads = static_cast<int>(requireInteger("threads", threads, 1, 256));
            const auto b = makeCostMatrixBuilder(builder);
            py::gil_scoped_release release;
            return buildCached(*b, w, o, cache);
        },
        py::arg("workcell"), py::arg("builder") = "rrtstar", py::arg("seed") = 1, py::arg("threads") = 2, py::arg("cache") = "",
        "collision-free path costs between the storage and every task: euclidean | rrtstar | oracle");

    py::class_<Trajectory>(m, "Trajectory",
                           "the stitched, time-parameterised tool-tip trajectory of a plan: segments with per-axis limits, "
                           "samples, CSV and G-code (docs/trajectories.md)")
        .def_property_readonly("duration", &Trajectory::duration, "s from start to end")
        .def_property_readonly("travel_length", &Trajectory::travelLength, "m of travel moves")
        .def_property_readonly("path_length", &Trajectory::pathLength, "m of every move (travel, approach, retract, passes)")
        .def_property_readonly(
            "segment_count", [](const Trajectory& t) { return t.segments().size(); }, "segments (moves and dwells)")
        .def(
            "seconds_by_segment",
            [](const Trajectory& t) {
                std::map<std::string, double> out;
                for (SegmentKind k : {SegmentKind::Travel, SegmentKind::Approach, SegmentKind::Retract, SegmentKind::Nail,
                                      SegmentKind::Refill, SegmentKind::Halt, SegmentKind::Pass})
                    out[toString(k)] = t.secondsOf(k);
                return out;
            },
            "s spent in each kind of segment: travel, approach, retract, nail, refill, halt, pass")
        .def("samples", &trajectorySamples, py::arg("dt") = 0.05,
             "dict of arrays: t (s), position and velocity (n x 3, m and m/s), segment, node, tour, kind")
        .def("csv", &trajectoryToCsv, py::arg("dt") = 0.05, "samples every dt s as CSV text (the file plan writes)")
        .def(
            "gcode", [](const Trajectory& t, const std::string& title) { return trajectoryToGcode(t, title); },
            py::arg("title") = "gantryplan", "the G-code program plan writes (program.gcode)");

    py::class_<Plan>(m, "Plan",
                     "a workcell planned end to end: path costs, instance, sequence, trajectory and its re-validation, stage "
                     "times (docs/python.md)")
        .def_readonly("workcell", &Plan::workcell, "the workcell planned")
        .def_readonly("matrix", &Plan::matrix, "its path-cost matrix")
        .def_readonly("instance", &Plan::instance, "the SDVRP instance sequenced")
        .def_readonly("result", &Plan::result, "the sequence and its cost")
        .def_readonly("solver", &Plan::solverLabel, "the solver label (e.g. auto: exact (proven))")
        .def_readonly("id", &Plan::id, "the plan's fingerprint: the states of this plan name it")
        .def_readonly("trajectory", &Plan::trajectory, "the stitched, re-validated trajectory")
        .def_property_readonly(
            "valid", [](const Plan& p) { return p.check.valid; },
            "whether re-validation found it collision-free within the limits")
        .def_property_readonly(
            "stage_seconds",
            [](const Plan& p) {
                const PlanStageSeconds& s = p.seconds;
                return std::map<std::string, double>{{"map", s.map},       {"cost_matrix", s.costMatrix}, {"solve", s.solve},
                                                     {"stitch", s.stitch}, {"validate", s.validate},      {"total", s.total}};
            },
            "s of each planning stage: map, cost_matrix, solve, stitch, validate, total")
        .def(
            "write",
            [](const Plan& p, const std::filesystem::path& folder, double sampleSeconds) {
                PlanFileOptions o;
                o.sampleSeconds = sampleSeconds;
                writePlanFiles(p, folder, o);
            },
            py::arg("folder"), py::arg("sample_seconds") = 0.05, "plan.json, trajectory.csv/.json, program.gcode, plan.svg");
    m.def(
        "plan",
        [](const Workcell& w, const std::string& costs, const std::string& solver, const std::string& model, double timeLimit,
           double polish, std::uint64_t seed, const std::string& cache, const std::string& objective, const std::string& moves,
           double blendTolerance, double clearance) {
            const PlanSettings s = planSettingsFrom(costs, solver, model, timeLimit, polish, seed, cache, objective, moves,
                                                    blendTolerance, clearance);
            py::gil_scoped_release release;
            return planWorkcell(w, s);
        },
        py::arg("workcell"), PLAN_SETTINGS_ARGS,
        "the main job: path costs, sequence, stitched and re-validated trajectory (objective distance|time, "
        "moves plane|3d, blend_tolerance in m: docs/trajectories.md; clearance: m the tool keeps from every obstacle)");
    py::class_<KeptPlanner>(m, "Planner",
                            "plans and replans workcells with one set of settings (those of plan()), its solvers made once "
                            "and kept: a policy's models load on its first decode, not on every call (docs/python.md)")
        .def(py::init([](const std::string& costs, const std::string& solver, const std::string& model, double timeLimit,
                         double polish, std::uint64_t seed, const std::string& cache, const std::string& objective,
                         const std::string& moves, double blendTolerance, double clearance) {
                 return std::make_unique<KeptPlanner>(planSettingsFrom(costs, solver, model, timeLimit, polish, seed, cache,
                                                                       objective, moves, blendTolerance, clearance));
             }),
             PLAN_SETTINGS_ARGS)
        .def(
            "plan",
            [](const KeptPlanner& p, const Workcell& w) {
                py::gil_scoped_release release;
                return p.planner.plan(w);
            },
            py::arg("workcell"), "the main job with this planner's settings (as plan())")
        .def(
            "replan",
            [](const KeptPlanner& p, const Plan& plan, const ExecutionState& state,
               const std::vector<std::array<double, 6>>& boxes) {
                const WorldChange change = addedBoxes(boxes);
                py::gil_scoped_release release;
                return p.replanner.continuePlan(plan, state, change);
            },
            py::arg("plan"), py::arg("state"), py::arg("added_boxes") = std::vector<std::array<double, 6>>{},
            "the continuation of `plan` from `state` with this planner's solver, model and seed and the replanner's own "
            "budget (as replan() with time_limit 0)")
        .def("__repr__", [](const KeptPlanner& p) {
            const PlanSettings& s = p.planner.settings();
            std::ostringstream os;
            os << "Planner(costs='" << s.costs << "', solver='" << s.solver << "', time_limit=" << s.timeLimitSeconds
               << ", objective='" << toString(s.motion.objective) << "', moves='" << movesName(s.motion.threeD)
               << "', clearance=" << s.clearance << ")";
            return os.str();
        });

    // A real element planned end to end (docs/lines.md).
    py::class_<PhasePlan>(m, "PhasePlan",
                          "one phase of an element plan (the frame or a board layer, by one unit): its lines, sequence, "
                          "trajectory and baselines (docs/lines.md)")
        .def_readonly("name", &PhasePlan::name, "the phase (frame, PLI1, ...; with its unit when several share a layer)")
        .def_property_readonly(
            "unit", [](const PhasePlan& p) { return p.unit.code; }, "the WUP code of the unit that nails it")
        .def_readonly("turned", &PhasePlan::turned, "the element lies outside up")
        .def_readonly("start_magazine", &PhasePlan::startMagazine, "nails in the unit's magazine when the phase begins")
        .def_property_readonly(
            "tasks", [](const PhasePlan& p) { return p.tasks.size(); }, "nail lines and joints of the phase")
        .def_property_readonly(
            "nails", [](const PhasePlan& p) { return p.instance->totalNails(); }, "nails of the phase")
        .def_property_readonly(
            "solution", [](const PhasePlan& p) { return p.result.solution; }, "its sequence of line visits")
        .def_property_readonly(
            "cost", [](const PhasePlan& p) { return p.result.cost; }, "s of the cycle but the shots")
        .def_property_readonly(
            "moves", [](const PhasePlan& p) { return p.result.cost - p.passCost; }, "s but the shots and the passes")
        .def_property_readonly(
            "baselines",
            [](const PhasePlan& p) {
                const PhaseBaselines& b = p.baselines;
                return std::map<std::string, double>{{"written_moves", b.writtenMoves},
                                                     {"nearest_neighbour_moves", b.nearestNeighbourMoves},
                                                     {"moves_lower_bound", b.movesLowerBound},
                                                     {"unavoidable", b.unavoidable}};
            },
            "s of the file order, nearest neighbour and a lower bound on the same costs (docs/lines.md)")
        .def_readonly("trajectory", &PhasePlan::trajectory, "its trajectory")
        .def_property_readonly(
            "valid", [](const PhasePlan& p) { return p.check.valid; }, "whether re-validation found it collision-free");
    py::class_<ElementPlan>(
        m, "ElementPlan",
        "a real element (WUP file) planned phase by phase on a machine: every nail line, each nail set once (docs/lines.md)")
        .def_readonly("element", &ElementPlan::elementName, "the element's name")
        .def_readonly("phases", &ElementPlan::phases, "the PhasePlans in the order they run")
        .def_property_readonly("nails", &ElementPlan::nails, "nails of every phase")
        .def_property_readonly("cycle_seconds", &ElementPlan::cycleSeconds, "every phase's trajectory and unit change, s")
        .def("summary", &elementPlanSummary, "the paragraph plan --element prints")
        .def("write", &writeElementPlanFiles, py::arg("folder"), "plan.json, plan.svg, per phase <phase>.gcode/.csv/.html");
    m.def(
        "plan_element",
        [](const std::filesystem::path& wup, const std::filesystem::path& machine, const std::string& costs, const std::string& solver,
           double timeLimit, std::uint64_t seed, const std::string& cache) {
            requireTimeLimit("time_limit", timeLimit);
            PlanSettings s;
            s.costs = costs;
            s.solver = solver;
            s.timeLimitSeconds = timeLimit;
            s.seed = seed;
            s.cache = cache;
            const Machine m = machine.empty() ? defaultMachine() : readMachineFile(machine);
            py::gil_scoped_release release;
            return planElementFile(wup, m, s);
        },
        py::arg("wup"), py::arg("machine") = "", py::arg("costs") = "rrtstar", py::arg("solver") = "auto", py::arg("time_limit") = 60.0,
        py::arg("seed") = 1, py::arg("cache") = "",
        "a WUP element on a machine (default: the shipped one), phase by phase: path costs, nail-line sequence, trajectories");
    m.def(
        "continue_element",
        [](const ElementPlan& plan, const std::string& phase, double time, const std::vector<std::pair<int, int>>& failedNails,
           const std::vector<int>& cancelledTasks, const std::vector<std::array<double, 6>>& boxes) {
            ElementDisruption d;
            d.phase = phaseNamed(plan, phase);
            requireNumber("time", time, 0, 1e7);
            d.time = time;
            d.failedNails = failedNails;
            d.cancelledTasks = cancelledTasks;
            for (const auto& b : boxes) d.addedBoxes.push_back({{b[0], b[1], b[2]}, {b[3], b[4], b[5]}, "added"});
            py::gil_scoped_release release;
            return continueElementPlan(plan, d);
        },
        py::arg("plan"), py::arg("phase"), py::arg("time"), py::arg("failed_nails") = std::vector<std::pair<int, int>>{},
        py::arg("cancelled_tasks") = std::vector<int>{}, py::arg("added_boxes") = std::vector<std::array<double, 6>>{},
        "the plan stopped `time` s into `phase` and continued: failed nails (task, nail) owed again, cancelled tasks dropped, "
        "boxes (x0, y0, z0, x1, y1, z1) set on the table (docs/lines.md \"Continuing a plan\")");

    // Replanning a workcell plan during execution (docs/replanning.md): where it stands, and its continuation.
    py::class_<ExecutionState>(
        m, "ExecutionState",
        "where a plan stands: the tool (position, velocity), the magazine, every task's nails done and owed "
        "(docs/replanning.md); write() gives the file `gantryplan state` writes")
        .def_readonly("plan_id", &ExecutionState::planId, "the plan it is of")
        .def_readonly("magazine_nails", &ExecutionState::magazineNails, "nails in the magazine")
        .def_property_readonly("owed_nails", &ExecutionState::owedNails, "nails still owed, all tasks")
        .def_property_readonly(
            "tool_position", [](const ExecutionState& st) { return pointsArray({st.tool.position}); }, "1 x 3 tool tip, m")
        .def_property_readonly(
            "tool_velocity", [](const ExecutionState& st) { return pointsArray({st.tool.velocity}); }, "1 x 3 tool velocity, m/s")
        .def_property_readonly(
            "owed",
            [](const ExecutionState& st) {
                std::vector<int> out;
                for (const TaskProgress& t : st.tasks) out.push_back(t.owedNails);
                return out;
            },
            "nails still owed by task 1..n")
        .def(
            "write", [](const ExecutionState& st, const std::string& path) { writeExecutionStateFile(path, st); },
            py::arg("path"), "writes the state file (gantryplan.execution_state, what `gantryplan state` writes)")
        .def("__repr__", [](const ExecutionState& st) {
            return "ExecutionState(plan=" + st.planId + ", magazine=" + std::to_string(st.magazineNails) +
                   ", owed=" + std::to_string(st.owedNails()) + " nails)";
        });
    m.def(
        "state",
        [](const Plan& plan, double time) {
            requireNumber("time", time, 0, PlanSettings::kMaxSeconds);
            return executionStateAt(plan, time);
        },
        py::arg("plan"), py::arg("time"),
        "where `plan` stands `time` s in, had everything gone as planned (InputError past its end)");
    m.def("read_state", &readExecutionStateFile, py::arg("path"), "a state file (`gantryplan state`, or one a machine wrote)");
    m.def(
        "replan",
        [](const Plan& plan, const ExecutionState& state, const std::vector<std::array<double, 6>>& boxes,
           const std::string& solver, double timeLimit, std::uint64_t seed) {
            if (timeLimit != 0) requireTimeLimit("time_limit", timeLimit);
            const WorldChange change = addedBoxes(boxes);
            ReplanSettings settings;
            settings.solver = solver;
            settings.timeLimitSeconds = timeLimit;
            settings.seed = seed;
            py::gil_scoped_release release;
            return replanFromState(plan, state, change, settings);
        },
        py::arg("plan"), py::arg("state"), py::arg("added_boxes") = std::vector<std::array<double, 6>>{},
        py::arg("solver") = "auto", py::arg("time_limit") = 0.0, py::arg("seed") = 1,
        "the continuation of `plan` from `state`, with boxes (x0, y0, z0, x1, y1, z1) that appeared; time_limit 0: the "
        "replanner's "
        "own budget (docs/replanning.md)");
}
