// A seeded, in-process mutation fuzzer of every reader of user files (docs/robustness.md): seed
// files of each format (tests/data/hostile/seeds/, environments/scenarios/,
// tests/data/benchmarks/) get N deterministic mutations each — bit flips, structural bytes,
// deleted, duplicated and truncated spans, numbers replaced by hostile values (1e400, -1, 0, nan,
// 4294967301, 1e308, ...), strings replaced by huge or odd ones, values by other types, deep
// nesting — and go to the real reader. Each mutant must either be read, and then pass its own
// checks (an instance: a nearest-neighbour solve that finishes and validates), or be refused with
// a gantryplan::Error of category Input: never another exception, never Internal, never a crash
// (the sanitizer build, scripts/sanitize.sh, turns memory and UB errors into crashes).
//
// GANTRYPLAN_FUZZ_MUTANTS (default 500) is the count per seed; GANTRYPLAN_FUZZ_SEED (default 1)
// picks another deterministic stream. A failing mutant is written to GANTRYPLAN_FUZZ_FINDINGS
// (default: a temp folder) and named in the failure with its seed and index, so it replays alone;
// one slower than GANTRYPLAN_FUZZ_SLOW_SECONDS (default 5) fails as a hang.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <typeinfo>
#include <vector>

#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/costmap/CostMatrixCache.h"
#include "gantryplan/environments/ElementWork.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/formats/WupReader.h"
#include "gantryplan/formats/WupWriter.h"
#include "gantryplan/highlevel/BenchmarkReaders.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/NearestNeighbourSolver.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/highlevel/Validator.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/Machine.h"

namespace gantryplan {
namespace {

std::filesystem::path seedsDir() { return test::testDataDir() / "hostile" / "seeds"; }
std::filesystem::path scenario(const std::string& name) {
    return std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / "environments" / "scenarios" / name;
}

long long envCount(const char* name, long long fallback) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    char* end = nullptr;
    const long long n = std::strtoll(v, &end, 10);
    return (end && *end == '\0' && n > 0) ? n : fallback;
}

// ---- Mutations: every one a pure function of (the text, the random stream) ----

const std::vector<std::string>& hostileNumbers() {
    static const std::vector<std::string> values = {
        "1e400", "-1e400", "-1", "0", "-0", "nan", "NaN", "inf", "-Infinity", "4294967301", "4294967296", "2147483648",
        "-2147483649", "9223372036854775807", "9223372036854775808", "18446744073709551615", "-9223372036854775809",
        "1e308", "-1e308", "1.7976931348623157e308", "1e-320", "4.9e-324", "1e9", "1000000001", "1e8", "100000001",
        "5000", "5001", "10001", "0.5", "1.5", "-0.5", "0x10", "1e", "--1", "00", "1e-9", "99999999999999999999999999"};
    return values;
}

const std::vector<std::string>& hostileValues() {  // other types where a number or string was
    static const std::vector<std::string> values = {"null", "true", "false", "[]", "{}", "\"\"", "\"5\"", "[1,2,3]",
                                                    "{\"x\":1}", "[[[]]]", "\"\\u0000\"", "\"\\ud800\""};
    return values;
}

struct Token {
    size_t begin, end;
};

// Spans that look like numbers: [-+]?digits[.digits][(e|E)[-+]?digits].
std::vector<Token> numberTokens(const std::string& s) {
    std::vector<Token> out;
    size_t i = 0;
    while (i < s.size()) {
        const bool sign = (s[i] == '-' || s[i] == '+') && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1]));
        if (!sign && !std::isdigit(static_cast<unsigned char>(s[i]))) {
            ++i;
            continue;
        }
        const size_t b = i;
        if (sign) ++i;
        while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.')) ++i;
        if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
            ++i;
            if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
            while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
        }
        out.push_back({b, i});
    }
    return out;
}

// JSON string literals, quotes included.
std::vector<Token> stringTokens(const std::string& s) {
    std::vector<Token> out;
    size_t i = 0;
    while ((i = s.find('"', i)) != std::string::npos) {
        size_t j = i + 1;
        while (j < s.size() && s[j] != '"') j += s[j] == '\\' ? 2 : 1;
        if (j >= s.size()) break;
        out.push_back({i, j + 1});
        i = j + 1;
    }
    return out;
}

class Mutator {
public:
    explicit Mutator(std::uint64_t seed) : rng_(seed) {}

    std::string mutate(std::string text) {
        const std::uint64_t roll = below(20);  // 1 (60 %), 2 (25 %) or 3 (15 %) stacked mutations
        const int rounds = roll < 12 ? 1 : roll < 17 ? 2 : 3;
        for (int r = 0; r < rounds; ++r) text = once(std::move(text));
        return text;
    }

private:
    std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : rng_() % n; }
    size_t position(const std::string& s) { return static_cast<size_t>(below(s.size() + 1)); }
    template <typename T>
    const T& pick(const std::vector<T>& v) { return v[static_cast<size_t>(below(v.size()))]; }

    std::string once(std::string s) {
        switch (below(12)) {
        case 0:  // flip one bit
            if (!s.empty()) s[static_cast<size_t>(below(s.size()))] ^= static_cast<char>(1u << below(8));
            return s;
        case 1: {  // a structural or odd byte
            static const std::string bytes = std::string("{}[]\",:-.eE0 \n\t\\") + '\0' + "\x80\xff\xc3";
            if (!s.empty()) s[static_cast<size_t>(below(s.size()))] = bytes[static_cast<size_t>(below(bytes.size()))];
            return s;
        }
        case 2: {  // delete a span
            const size_t at = position(s), len = std::min<size_t>(s.size() - at, 1 + below(64));
            return s.erase(at, len);
        }
        case 3: {  // duplicate a span somewhere
            const size_t at = position(s), len = std::min<size_t>(s.size() - at, 1 + below(256));
            const std::string span = s.substr(at, len);
            return s.insert(position(s), span);
        }
        case 4: case 5: case 6: {  // a number becomes a hostile value (the most telling mutation)
            const auto tokens = numberTokens(s);
            if (tokens.empty()) return s;
            const Token t = pick(tokens);
            return s.replace(t.begin, t.end - t.begin, pick(hostileNumbers()));
        }
        case 7: {  // a number or string becomes another type
            auto tokens = below(2) ? numberTokens(s) : stringTokens(s);
            if (tokens.empty()) return s;
            const Token t = pick(tokens);
            return s.replace(t.begin, t.end - t.begin, pick(hostileValues()));
        }
        case 8: {  // a string becomes huge or odd
            const auto tokens = stringTokens(s);
            if (tokens.empty()) return s;
            const Token t = pick(tokens);
            static const std::vector<std::string> strings = {"\"" + std::string(200000, 'A') + "\"", "\"\"", "\"../../etc/passwd\"",
                                                             "\"/dev/zero\"", "\"\\\"\\\\\\n\"", "\"\\u00e9\\u4e2d\""};
            return s.replace(t.begin, t.end - t.begin, pick(strings));
        }
        case 9: {  // deep nesting around a value, balanced or not
            const size_t depth = 50 + below(100);
            const size_t at = position(s);
            std::string open(depth, below(2) ? '[' : '{'), close;
            if (open[0] == '[') close.assign(depth, ']');
            else {  // {"a":{"a":...}}
                open.clear();
                for (size_t i = 0; i < depth; ++i) open += "{\"a\":";
                close.assign(depth, '}');
            }
            return s.insert(at, open + (below(4) ? "1" + close : ""));
        }
        case 10:  // truncate
            return s.substr(0, position(s));
        default: {  // repeat a line many times (long lists, repeated keys and sections)
            const size_t at = position(s);
            const size_t b = s.rfind('\n', at == 0 ? 0 : at - 1);
            const size_t from = b == std::string::npos ? 0 : b + 1;
            const size_t e = s.find('\n', at);
            const std::string line = s.substr(from, (e == std::string::npos ? s.size() : e + 1) - from);
            std::string many;
            for (std::uint64_t i = 0, n = 2 + below(200); i < n; ++i) many += line;
            return s.insert(from, many);
        }
        }
    }

    std::mt19937_64 rng_;
};

// ---- The property ----

// A quick solve of an instance that was read: it must finish and its solution validate.
void solveAndValidate(const Instance& instance) {
    SolveOptions options;
    options.timeLimitSeconds = 5;
    const SolveResult r = NearestNeighbourSolver{}.solve(instance, options);
    const ValidationReport report = validateSolution(instance, r.solution);
    if (!report.valid()) throw InternalError("nn's solution of a mutant does not validate: " + report.errors.front());
}

struct FuzzStats {
    long long mutants = 0, accepted = 0, refused = 0;
    std::vector<std::string> failures;
};

// Runs `count` mutants of `seedText` through `read` (which reads the mutant from the text or the
// file it is given, then checks what it read).
FuzzStats fuzz(const std::string& tag, const std::string& seedText, const std::string& extension, long long count,
               const std::function<void(const std::string& text, const std::filesystem::path& file)>& read) {
    const std::uint64_t streamSeed = static_cast<std::uint64_t>(envCount("GANTRYPLAN_FUZZ_SEED", 1));
    const char* findingsEnv = std::getenv("GANTRYPLAN_FUZZ_FINDINGS");
    const std::filesystem::path findings = findingsEnv && *findingsEnv ? std::filesystem::path(findingsEnv) : test::freshTempDir("fuzz-findings");
    const std::filesystem::path work = test::freshTempDir("fuzz-" + tag);
    std::filesystem::create_directories(findings);
    // A mutant slower than this is a failure (a hang, or work the bounds should have refused);
    // the sanitizer build sets a longer one (scripts/sanitize.sh).
    const double slowSeconds = static_cast<double>(envCount("GANTRYPLAN_FUZZ_SLOW_SECONDS", 5));
    FuzzStats stats;
    // The seed itself must be read: otherwise every mutant is refused for the seed's own fault.
    read(seedText, work / ("seed" + extension));
    for (long long k = 0; k < count; ++k) {
        // One stream per (seed file, index): any mutant replays alone.
        std::uint64_t h = 1469598103934665603ULL ^ streamSeed;
        for (unsigned char c : tag) h = (h ^ c) * 1099511628211ULL;
        Mutator mutator(h ^ (static_cast<std::uint64_t>(k) * 0x9E3779B97F4A7C15ULL));
        const std::string text = mutator.mutate(seedText);
        const std::filesystem::path file = work / ("mutant-" + std::to_string(k) + extension);
        ++stats.mutants;
        std::string failure, refusal;
        const auto start = std::chrono::steady_clock::now();
        try {
            read(text, file);
            ++stats.accepted;
        } catch (const Error& e) {
            if (e.category() == ErrorCategory::Input) ++stats.refused, refusal = e.what();
            else failure = "category " + toString(e.category()) + ": " + e.what();
        } catch (const std::exception& e) {
            failure = std::string("not a gantryplan::Error (") + typeid(e).name() + "): " + e.what();
        } catch (...) {
            failure = "a non-std exception";
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (failure.empty() && seconds > slowSeconds) failure = "took " + std::to_string(seconds) + " s (a hang?)";
        if (std::getenv("GANTRYPLAN_FUZZ_VERBOSE")) std::printf("%s %lld: %s\n", tag.c_str(), k, !failure.empty() ? failure.c_str() : refusal.empty() ? "read" : refusal.substr(0, 300).c_str());
        if (!failure.empty()) {
            const std::filesystem::path kept = findings / (tag + "-seed" + std::to_string(streamSeed) + "-" + std::to_string(k) + extension);
            std::ofstream(kept, std::ios::binary) << text;
            stats.failures.push_back(tag + " mutant " + std::to_string(k) + " (GANTRYPLAN_FUZZ_SEED=" + std::to_string(streamSeed) +
                                     ", kept as " + kept.string() + "): " + failure.substr(0, 400));
        }
        std::error_code ec;
        std::filesystem::remove(file, ec);
    }
    std::filesystem::remove_all(work);
    std::printf("[fuzz] %s: %lld mutants, %lld read, %lld refused as input errors, %zu failures\n", tag.c_str(), stats.mutants,
                stats.accepted, stats.refused, stats.failures.size());
    return stats;
}

void expectNoFailures(const FuzzStats& stats) {
    EXPECT_TRUE(stats.failures.empty()) << stats.failures.size() << " mutants broke the contract; the first: " << stats.failures.front();
    for (size_t i = 0; i < stats.failures.size() && i < 10; ++i) ADD_FAILURE() << stats.failures[i];
    // Both outcomes occur: a fuzzer whose mutants are all refused (or all read) tests little.
    EXPECT_GT(stats.refused, 0);
    EXPECT_GT(stats.accepted, 0);
}

long long mutantsPerSeed() { return envCount("GANTRYPLAN_FUZZ_MUTANTS", 500); }

void writeText(const std::filesystem::path& file, const std::string& text) { std::ofstream(file, std::ios::binary) << text; }

TEST(FuzzReaders, InstanceJson) {
    // From `gantryplan generate --seed 7 --count 1 --tasks 12`.
    const auto stats = fuzz("instance", readTextFile(seedsDir() / "instance.json"), ".json", mutantsPerSeed(),
                            [](const std::string& text, const std::filesystem::path& file) {
                                writeText(file, text);
                                solveAndValidate(readInstanceFile(file));
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, MatrixInstanceJson) {
    // An explicit-matrix instance (`costs --out`): the matrix_m path of the reader.
    const auto stats = fuzz("matrix-instance", readTextFile(seedsDir() / "matrix-instance.json"), ".json", mutantsPerSeed(),
                            [](const std::string& text, const std::filesystem::path& file) {
                                solveAndValidate(instanceFromJson(parseJsonText(text, file.string()), file.string()));
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, WorkcellJson) {
    const auto stats = fuzz("workcell", readTextFile(scenario("mixed-s123-000.json")), ".json", mutantsPerSeed(),
                            [](const std::string& text, const std::filesystem::path& file) {
                                const Workcell w = workcellFromJson(parseJsonText(text, file.string()), file);
                                w.validate();
                                solveAndValidate(w.euclideanInstance());
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, WorkcellFileWithAMap) {
    // A map workcell read from its file (the relative .bt path resolved, the map not loaded).
    const auto stats = fuzz("map-workcell", readTextFile(scenario("map-geb079-s123-000.json")), ".json", mutantsPerSeed(),
                            [](const std::string& text, const std::filesystem::path& file) {
                                writeText(file, text);
                                const Workcell w = readWorkcellFile(file);
                                w.validate();
                                solveAndValidate(w.euclideanInstance());
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, SolutionJsonAsAWarmStart) {
    // From `gantryplan solve --solver nn` of the instance seed: read as a warm start of that instance.
    const Instance instance = readInstanceFile(seedsDir() / "instance.json");
    const auto stats = fuzz("solution", readTextFile(seedsDir() / "solution.json"), ".json", mutantsPerSeed(),
                            [&](const std::string& text, const std::filesystem::path& file) {
                                writeText(file, text);
                                const Solution s = readWarmStartFile(file, instance);
                                if (!validateSolution(instance, s).valid()) throw InternalError("an accepted warm start does not validate");
                                (void)solutionFromJson(parseJsonText(text, file.string()), file.string());
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, CostCacheEntry) {
    // From `gantryplan costs --workcell environments/scenarios/mixed-s123-000.json --costs oracle --cache ...`.
    const Workcell w = readWorkcellFile(scenario("mixed-s123-000.json"));
    const std::string seed = readTextFile(seedsDir() / "cost-cache-entry.json");
    const std::string key = parseJsonText(seed, "seed").at("key").get<std::string>();
    const auto stats = fuzz("cost-cache", seed, ".json", mutantsPerSeed(),
                            [&](const std::string& text, const std::filesystem::path& file) {
                                writeText(file, text);
                                const PathCostMatrix m = readCostMatrixCacheEntry(file, key, "oracle", w);
                                solveAndValidate(m.instance(w));
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, DimacsSd) {
    const auto stats = fuzz("sd", readTextFile(test::testDataDir() / "benchmarks" / "sdvrp" / "SET-4" / "eil22.sd"), ".sd",
                            mutantsPerSeed(), [](const std::string& text, const std::filesystem::path& file) {
                                solveAndValidate(parseDimacsSdvrp(text, file.string()));
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, TsplibVrp) {
    const auto stats = fuzz("vrp", readTextFile(test::testDataDir() / "benchmarks" / "cvrp" / "E-n22-k4.vrp"), ".vrp",
                            mutantsPerSeed(), [](const std::string& text, const std::filesystem::path& file) {
                                writeText(file, text);
                                solveAndValidate(readInstanceFile(file));
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, WupElement) {
    // The project's cadwork-style wall (tests/data/wup/): a read element is worked into phases and
    // written back, and its text reads again.
    const auto stats = fuzz("wup", readTextFile(test::testDataDir() / "wup" / "wall-latin1-crlf.wup"), ".wup", mutantsPerSeed(),
                            [](const std::string& text, const std::filesystem::path& file) {
                                const Element e = parseWup(text, file.string());
                                const ElementWork work = elementWork(e);
                                // Every nail of a line is set in its layer's phase or blocked there.
                                int laid = 0;
                                for (const ElementPhase& p : work.phases)
                                    if (p.layer) laid += p.nails() + p.nailsBlocked;
                                if (laid != e.nailCount()) throw InternalError("the phases set or block " + std::to_string(laid) + " of " +
                                                                               std::to_string(e.nailCount()) + " nails");
                                bool boardless = false;  // the writer needs a board to open a layer (a file's layers have one)
                                for (const LayerId& id : e.layers())
                                    boardless |= !(id == LayerId{ElementSide::Inside, 0}) &&
                                                 std::none_of(e.boards.begin(), e.boards.end(), [&](const ElementBoard& b) { return b.layer == id; });
                                if (!boardless && parseWup(writeWupText(e), "written").nailCount() != e.nailCount())
                                    throw InternalError("the written element has other nails");
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, MachineJson) {
    const auto stats = fuzz("machine", readTextFile(defaultMachineFile()), ".json", mutantsPerSeed(),
                            [](const std::string& text, const std::filesystem::path& file) {
                                writeText(file, text);
                                readMachineFile(file).validate();
                            });
    expectNoFailures(stats);
}

TEST(FuzzReaders, MutationsAreDeterministicAndVaried) {
    const std::string seed = "{\"a\": [1, 2.5, -3e2], \"b\": \"text\"}";
    Mutator a(42), b(42);
    std::set<std::string> distinct;
    for (int i = 0; i < 200; ++i) {
        const std::string x = a.mutate(seed);
        EXPECT_EQ(x, b.mutate(seed));
        distinct.insert(x);
    }
    EXPECT_GT(distinct.size(), 150u);
}

}  // namespace
}  // namespace gantryplan
