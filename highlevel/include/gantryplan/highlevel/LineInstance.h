#pragma once
// The sequencing problem of nail lines (docs/lines.md): a storage (node 0) and n tasks, each a line
// of nails set one after the other in a pass from either end (a point task is a line whose nails
// all lie at one place). A visit enters a line at one of its nails and sets the next nails toward
// one end; a magazine that runs out mid-line is refilled and the rest set in another visit.
// Costs are in one unit (an element's plan gives seconds, pipeline/ElementPlan.h): a dense matrix
// between the storage and every line end, and the cost along each line from its first nail to
// each nail. The tool goes from a nail to a place off its line by its line to an end and on by
// the matrix (the stitcher moves so too), so one route() prices every move of every solver and of
// the trajectory. It is apart from
// Instance (the point tasks' problem) because its nodes are line ends, not tasks.
#include <optional>
#include <string>
#include <vector>

namespace gantryplan {

struct LineTask {
    int endA = 0, endB = 0;       // matrix nodes at its first and its last nail (one node for a point)
    std::vector<double> offsets;  // cost along the line from its first nail to each nail: 0, nondecreasing
    int nails() const { return static_cast<int>(offsets.size()); }
    double length() const { return offsets.back(); }
};

// Where a continued sequence begins: the tool somewhere with some nails, one way costs from there
// to every node (storage included).
struct LineStart {
    int magazineNails = 0;
    std::vector<double> costToNodeMetres;
};

// A place the tool works at: a line's nail, the storage (task 0), or the start (task -1).
struct LinePlace {
    int task = 0;
    int station = 0;
    static LinePlace storage() { return {0, 0}; }
    static LinePlace start() { return {-1, 0}; }
};

// How travel() goes between two places: off the first by its line to matrix node `fromNode` (its own
// node when it is the storage or the start), by the matrix to `toNode`, along the second's line to
// it; or, between two nails of one line, straight along it (`alongOneLine`, no matrix node).
struct LineRoute {
    double metres = 0;
    int fromNode = 0, toNode = 0;
    bool alongOneLine = false;
};

class LineInstance {
public:
    static constexpr int maxTasks = 5000;
    static constexpr int maxNails = 1000000;
    // `matrix` is (nodes x nodes), node 0 the storage, every task's ends among 1..nodes-1. InputError
    // naming the instance for a matrix that is not square, finite and >= 0, a task whose ends or
    // offsets do not fit, a capacity < 1, or a start that does not fit.
    static LineInstance make(std::string name, std::vector<LineTask> tasks, std::vector<std::vector<double>> matrix,
                             int capacityNails, std::optional<LineStart> start = std::nullopt);

    const std::string& name() const { return name_; }
    int numTasks() const { return static_cast<int>(tasks_.size()); }
    int numNodes() const { return nodes_; }
    const LineTask& task(int task) const { return tasks_[static_cast<size_t>(task - 1)]; }  // 1..n
    int capacity() const { return capacity_; }
    int totalNails() const { return totalNails_; }
    int minimumTours() const { return (totalNails_ + capacity_ - 1) / capacity_; }
    double cost(int fromNode, int toNode) const { return matrix_[static_cast<size_t>(fromNode) * nodes_ + toNode]; }
    bool hasStart() const { return start_.has_value(); }
    int firstTourCapacity() const { return start_ ? start_->magazineNails : capacity_; }
    double startCost(int node) const { return start_->costToNodeMetres[static_cast<size_t>(node)]; }

    LineRoute route(const LinePlace& from, const LinePlace& to) const;
    double travel(const LinePlace& from, const LinePlace& to) const { return route(from, to).metres; }
    // The cost along a line between two of its nails.
    double along(int task, int fromStation, int toStation) const;

private:
    LineInstance() = default;
    std::string name_;
    std::vector<LineTask> tasks_;
    int nodes_ = 0;
    std::vector<double> matrix_;
    int capacity_ = 0;
    int totalNails_ = 0;
    std::optional<LineStart> start_;
};

// The nails a visit sets, in the order it sets them: station, station +- 1, ... (InputError when
// they leave the line).
std::vector<int> visitStations(const LineInstance& instance, int task, int station, int nails, bool reversed);

}  // namespace gantryplan
