#include "gantryplan/highlevel/BenchmarkReaders.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
// Whitespace-separated words of a text file with the line each sits on, read as checked 64-bit
// integers or finite doubles: a value out of its range is an InputError naming the file, line and
// what the value is, never a silently wrapped or infinite number.
class Words {
public:
    // `firstLine`: the line of the file `text` starts on; `oneLine`: `text` is one line of it
    // (a word missing there is missing from that line, not from the end of the file).
    Words(const std::string& text, std::string file, int firstLine = 1, bool oneLine = false)
        : text_(text), file_(std::move(file)), line_(firstLine), wordLine_(firstLine), oneLine_(oneLine) {}

    // The next word, or nullopt at the end of the text.
    std::optional<std::string> next() {
        while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) {
            if (text_[at_] == '\n') ++line_;
            ++at_;
        }
        if (at_ >= text_.size()) return std::nullopt;
        wordLine_ = line_;
        const size_t start = at_;
        while (at_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
        return text_.substr(start, at_ - start);
    }
    std::string required(const std::string& what) {
        auto word = next();
        if (!word) fail(what + " is missing (the " + std::string(oneLine_ ? "line" : "file") + " ends early)");
        return *word;
    }
    long long integer(const std::string& what, long long lo, long long hi) { return integerOf(required(what), what, lo, hi); }
    double number(const std::string& what) { return numberOf(required(what), what); }

    long long integerOf(const std::string& word, const std::string& what, long long lo, long long hi) const {
        errno = 0;
        char* end = nullptr;
        const long long value = std::strtoll(word.c_str(), &end, 10);
        if (word.empty() || end != word.c_str() + word.size()) fail(what + " '" + word + "' is not an integer");
        if (errno == ERANGE || value < lo || value > hi)
            fail(what + " is " + word + ", must be " + std::to_string(lo) + ".." + std::to_string(hi));
        return value;
    }
    double numberOf(const std::string& word, const std::string& what) const {
        errno = 0;
        char* end = nullptr;
        const double value = std::strtod(word.c_str(), &end);
        if (word.empty() || end != word.c_str() + word.size()) fail(what + " '" + word + "' is not a number");
        if (errno == ERANGE && std::isinf(value)) fail(what + " " + word + " is too large for a double");
        if (!std::isfinite(value)) fail(what + " must be finite, not '" + word + "'");
        return value;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(file_ + ": line " + std::to_string(wordLine_) + ": " + what);
    }

private:
    const std::string& text_;
    std::string file_;
    size_t at_ = 0;
    int line_, wordLine_;  // the line `at_` is on; the line of the last word read
    bool oneLine_;
};

Instance buildRounded(const std::string& file, std::vector<Point3> nodes, std::vector<int> demands, long long capacity) {
    try {
        return Instance::fromCoordinates(std::filesystem::path(file).stem().string(), std::move(nodes), std::move(demands),
                                         static_cast<int>(capacity), 2, DistanceRounding::Nearest);
    } catch (const InputError& e) {
        throw InputError(file + ": " + e.what());
    }
}

using B = InstanceBounds;
}  // namespace

Instance parseDimacsSdvrp(const std::string& text, const std::string& file) {
    Words words(text, file);
    const long long n = words.integer("the customer count n", 1, B::maxTasks);
    const long long capacity = words.integer("the capacity Q", 1, B::maxCapacityNails);
    std::vector<int> demands(static_cast<size_t>(n));
    for (long long i = 0; i < n; ++i)
        demands[i] = static_cast<int>(words.integer("the demand of customer " + std::to_string(i + 1), 0, B::maxDemandNails));
    std::vector<Point3> nodes(static_cast<size_t>(n + 1));
    for (long long i = 0; i <= n; ++i) {
        const std::string node = i == 0 ? std::string("the depot") : "customer " + std::to_string(i);
        nodes[i].x = words.number("x of " + node);
        nodes[i].y = words.number("y of " + node);
    }
    if (const auto extra = words.next()) words.fail("unexpected data after the last customer: '" + *extra + "'");
    return buildRounded(file, std::move(nodes), std::move(demands), capacity);
}

Instance parseTsplibCvrp(const std::string& text, const std::string& file) {
    std::optional<long long> dimension, capacity;
    std::map<long long, Point3> coords;
    std::map<long long, long long> demand;
    std::optional<long long> depot;
    bool sawDepotSection = false, depotListEnded = false;
    std::string section;
    int lineNo = 0;
    size_t at = 0;
    while (at < text.size()) {
        const size_t end = std::min(text.find('\n', at), text.size());
        const std::string line = text.substr(at, end - at);
        at = end + 1;
        ++lineNo;
        Words words(line, file, lineNo, true);
        auto fail = [&](const std::string& what) { words.fail(what); };
        const auto first = words.next();
        if (!first) continue;
        if (*first == "EOF") break;
        const auto colon = line.find(':');
        if (colon != std::string::npos) {
            std::string key = line.substr(0, colon);
            key.erase(key.find_last_not_of(" \t\r") + 1);
            key.erase(0, key.find_first_not_of(" \t"));
            const std::string value = line.substr(colon + 1);
            Words valueWords(value, file, lineNo, true);
            // A second DIMENSION would change the id range after ids were read against the first
            // (coordinate and demand ids could then differ); a second CAPACITY is ambiguous.
            if ((key == "DIMENSION" && dimension) || (key == "CAPACITY" && capacity)) fail(key + " is given twice");
            if (key == "DIMENSION") dimension = valueWords.integer("DIMENSION", 2, B::maxTasks + 1);
            if (key == "CAPACITY") capacity = valueWords.integer("CAPACITY", 1, B::maxCapacityNails);
            if (key == "EDGE_WEIGHT_TYPE") {
                const std::string type = valueWords.next().value_or("");
                if (type != "EUC_2D") fail("EDGE_WEIGHT_TYPE " + type + " is not supported (only EUC_2D)");
            }
            section.clear();
            continue;
        }
        if (first->find("_SECTION") != std::string::npos) {
            section = *first;
            if (section == "DEPOT_SECTION") sawDepotSection = true;
            continue;
        }
        if (!dimension) fail("data before DIMENSION");
        Words data(line, file, lineNo, true);
        if (section == "NODE_COORD_SECTION") {
            const long long id = data.integer("a node id", 1, *dimension);
            Point3 p;
            p.x = data.number("x of node " + std::to_string(id));
            p.y = data.number("y of node " + std::to_string(id));
            if (!coords.emplace(id, p).second) fail("node " + std::to_string(id) + " has two coordinate lines");
        } else if (section == "DEMAND_SECTION") {
            const long long id = data.integer("a node id", 1, *dimension);
            const long long d = data.integer("the demand of node " + std::to_string(id), 0, B::maxDemandNails);
            if (!demand.emplace(id, d).second) fail("node " + std::to_string(id) + " has two demand lines");
        } else if (section == "DEPOT_SECTION") {
            const long long id = data.integer("a depot id", -1, *dimension);
            if (id == -1) depotListEnded = true;
            else if (id == 0) fail("depot id 0 (node ids start at 1)");
            else if (depotListEnded) fail("depot id after the list's closing -1");
            else if (depot) fail("a second depot (" + std::to_string(id) + "); one depot is supported");
            else depot = id;
        } else {
            fail("data outside a known section: '" + *first + "'");
        }
        if (const auto extra = data.next()) fail("unexpected '" + *extra + "' at the end of the line");
    }
    if (!dimension) throw InputError(file + ": missing DIMENSION");
    if (!capacity) throw InputError(file + ": missing CAPACITY");
    if (!sawDepotSection || !depot) throw InputError(file + ": no DEPOT_SECTION naming the depot node");
    if (static_cast<long long>(coords.size()) != *dimension || static_cast<long long>(demand.size()) != *dimension)
        throw InputError(file + ": DIMENSION is " + std::to_string(*dimension) + " but the file lists " +
                         std::to_string(coords.size()) + " coordinates and " + std::to_string(demand.size()) + " demands");
    if (demand.at(*depot) != 0)
        throw InputError(file + ": the depot node " + std::to_string(*depot) + " has demand " +
                         std::to_string(demand.at(*depot)) + ", must be 0");
    // Both sections list exactly the ids 1..DIMENSION (each id once, within range, as many as
    // DIMENSION), so every lookup below finds its node; checked again rather than assumed.
    for (const auto& [id, p] : coords)
        if (!demand.count(id)) throw InputError(file + ": node " + std::to_string(id) + " has coordinates but no demand line");
    if (!coords.count(*depot)) throw InputError(file + ": the depot node " + std::to_string(*depot) + " has no coordinates");
    std::vector<Point3> nodes{coords.at(*depot)};
    std::vector<int> demands;
    for (const auto& [id, p] : coords) {
        if (id == *depot) continue;
        nodes.push_back(p);
        demands.push_back(static_cast<int>(demand.at(id)));
    }
    return buildRounded(file, std::move(nodes), std::move(demands), *capacity);
}

Instance readDimacsSdvrp(const std::filesystem::path& path) { return parseDimacsSdvrp(readTextFile(path), path.string()); }

Instance readTsplibCvrp(const std::filesystem::path& path) { return parseTsplibCvrp(readTextFile(path), path.string()); }

}  // namespace gantryplan
