// The hand-made hostile-input corpus (tests/data/hostile/corpus.tsv, written by make_corpus.py;
// docs/robustness.md): every row is one bad instance, workcell, solution, benchmark file or
// command line, and the word(s) its one-line error must contain. Files are read by the real
// readers in-process and must be refused as an InputError naming the file; command lines run
// through the CLI's own parser in-process (no process start) and must exit with code 2.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "CliSupport.h"
#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"
#include "gantryplan/environments/Workcell.h"
#include "gantryplan/highlevel/InstanceJson.h"
#include "gantryplan/highlevel/SolutionJson.h"
#include "gantryplan/pipeline/DataPaths.h"
#include "gantryplan/pipeline/ElementInspection.h"
#include "gantryplan/pipeline/ExecutionState.h"
#include "gantryplan/pipeline/Machine.h"
#include "gantryplan/pipeline/PlanFiles.h"

namespace gantryplan {
namespace {

std::filesystem::path hostileDir() { return test::testDataDir() / "hostile"; }
std::filesystem::path sourcePath(const std::string& relative) { return std::filesystem::path(GANTRYPLAN_SOURCE_DIR) / relative; }

struct Case {
    int line = 0;  // in corpus.tsv
    std::string kind, target, bad;
    std::vector<std::string> expect;
    std::string describe() const { return "corpus.tsv line " + std::to_string(line) + ": " + kind + " " + target + " = " + bad.substr(0, 80); }
};

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string item;
    std::istringstream in(s);
    while (std::getline(in, item, sep)) out.push_back(item);
    if (!s.empty() && s.back() == sep) out.emplace_back();
    return out;
}

// "\n" and "\xHH" in the table's cells.
std::string unescape(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == 'n') {
            out += '\n';
            ++i;
        } else if (s[i] == '\\' && i + 3 < s.size() && s[i + 1] == 'x') {
            out += static_cast<char>(std::stoi(s.substr(i + 2, 2), nullptr, 16));
            i += 3;
        } else {
            out += s[i];
        }
    }
    return out;
}

const std::vector<Case>& corpus() {
    static const std::vector<Case> cases = [] {
        std::vector<Case> out;
        std::istringstream in(readTextFile(hostileDir() / "corpus.tsv"));
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            if (line.empty() || line[0] == '#') continue;
            const auto cells = split(line, '\t');
            if (cells.size() != 4) throw std::runtime_error("corpus.tsv line " + std::to_string(number) + ": not 4 cells");
            out.push_back(Case{number, cells[0], cells[1], unescape(cells[2]), split(cells[3], '|')});
        }
        return out;
    }();
    return cases;
}

// ---- the seeds, edited ----

std::string seedText(const std::string& kind) {
    if (kind == "instance") return readTextFile(hostileDir() / "seeds" / "instance.json");
    if (kind == "matrix-instance") return readTextFile(hostileDir() / "seeds" / "matrix-instance.json");
    if (kind == "solution") return readTextFile(hostileDir() / "seeds" / "solution.json");
    if (kind == "workcell") return readTextFile(sourcePath("environments/scenarios/mixed-s123-000.json"));
    if (kind == "sd") return readTextFile(test::testDataDir() / "benchmarks" / "sdvrp" / "SET-4" / "eil22.sd");
    if (kind == "vrp") return readTextFile(test::testDataDir() / "benchmarks" / "cvrp" / "E-n22-k4.vrp");
    if (kind == "wup") return readTextFile(test::testDataDir() / "wup" / "wall-latin1-crlf.wup");
    if (kind == "machine") return readTextFile(sourcePath("environments/machines/default.json"));
    throw std::runtime_error("no seed of kind " + kind);
}

std::string editJson(const std::string& seed, const Case& c) {
    if (c.target == "=") return c.bad;
    nlohmann::json doc = nlohmann::json::parse(seed);
    if (c.target[0] == '-') {
        const nlohmann::json::json_pointer p(c.target.substr(1));
        nlohmann::json& parent = doc.at(p.parent_pointer());
        if (parent.is_object()) parent.erase(p.back());
        else parent.erase(static_cast<size_t>(std::stoul(p.back())));
        return doc.dump(1);
    }
    static const std::string marker = "@@HOSTILE@@";
    const nlohmann::json::json_pointer p(c.target);
    // The field exists in the seed, or is a new member of an object that does (e.g. "z" of a 2D task).
    if (!doc.contains(p) && !doc.at(p.parent_pointer()).is_object()) throw std::runtime_error(c.describe() + ": no such field");
    doc[p] = marker;
    std::string text = doc.dump(1);
    const size_t at = text.find("\"" + marker + "\"");
    return text.replace(at, marker.size() + 2, c.bad);
}

std::string editLines(const std::string& seed, const Case& c) {
    if (c.target == "=") return c.bad;
    std::vector<std::string> lines = split(seed, '\n');
    if (!lines.empty() && lines.back().empty()) lines.pop_back();
    const char op = c.target[0];
    const size_t n = static_cast<size_t>(std::stoul(op == '+' || op == '-' ? c.target.substr(1) : c.target));
    if (n < 1 || n > lines.size() + 1) throw std::runtime_error(c.describe() + ": no line " + std::to_string(n));
    if (op == '+') lines.insert(lines.begin() + static_cast<long>(n - 1), c.bad);
    else if (op == '-') lines.erase(lines.begin() + static_cast<long>(n - 1));
    else lines[n - 1] = c.bad;
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
}

// Reads the edited file with the reader of its kind.
void readAs(const std::string& kind, const std::filesystem::path& file) {
    if (kind == "workcell") {
        (void)readWorkcellFile(file);
    } else if (kind == "wup") {
        (void)inspectElementFile(file, defaultMachine());  // read, its units checked, worked into phases
    } else if (kind == "machine") {
        (void)readMachineFile(file);
    } else if (kind == "solution") {
        static const Instance instance = readInstanceFile(hostileDir() / "seeds" / "instance.json");
        (void)readWarmStartFile(file, instance);
    } else {
        (void)readInstanceFile(file);  // .json, .sd or .vrp by extension
    }
}

void expectMentions(const std::string& message, const Case& c, const std::vector<std::string>& extra = {}) {
    for (const std::string& w : c.expect) EXPECT_NE(message.find(w), std::string::npos) << c.describe() << "\n  '" << w << "' not in: " << message;
    for (const std::string& w : extra) EXPECT_NE(message.find(w), std::string::npos) << c.describe() << "\n  '" << w << "' not in: " << message;
}

TEST(HostileCorpus, HasAtLeast300CasesOfEveryKind) {
    std::map<std::string, int> perKind;
    for (const Case& c : corpus()) ++perKind[c.kind];
    EXPECT_GE(corpus().size(), 300u);
    for (const char* kind : {"instance", "matrix-instance", "workcell", "solution", "sd", "vrp", "wup", "machine", "cli"})
        EXPECT_GT(perKind[kind], 0) << kind;
}

TEST(HostileCorpus, TheSeedsThemselvesAreRead) {
    const std::filesystem::path dir = test::freshTempDir("corpus-seeds");
    for (const auto& [kind, extension] : std::vector<std::pair<std::string, std::string>>{
             {"instance", ".json"}, {"matrix-instance", ".json"}, {"workcell", ".json"}, {"solution", ".json"}, {"sd", ".sd"}, {"vrp", ".vrp"},
             {"wup", ".wup"}, {"machine", ".json"}}) {
        const std::filesystem::path file = dir / (kind + extension);
        std::ofstream(file, std::ios::binary) << seedText(kind);
        EXPECT_NO_THROW(readAs(kind, file)) << kind;
    }
}

TEST(HostileCorpus, EveryBadFileIsAnInputErrorNamingTheFileAndTheField) {
    const std::filesystem::path dir = test::freshTempDir("corpus");
    int checked = 0;
    for (const Case& c : corpus()) {
        if (c.kind == "cli") continue;
        const bool lines = c.kind == "sd" || c.kind == "vrp" || c.kind == "wup";
        const std::string text = lines ? editLines(seedText(c.kind), c) : editJson(seedText(c.kind), c);
        const std::string name = "case-" + std::to_string(c.line) + (lines ? "." + c.kind : std::string(".json"));
        const std::filesystem::path file = dir / name;
        std::ofstream(file, std::ios::binary) << text;
        ++checked;
        try {
            readAs(c.kind, file);
            ADD_FAILURE() << c.describe() << "\n  was accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.category(), ErrorCategory::Input) << c.describe() << "\n  " << e.what();
            const std::string message = e.what();
            EXPECT_EQ(message.find('\n'), std::string::npos) << c.describe() << "\n  not one line: " << message;
            expectMentions(message, c, {name});
        } catch (const std::exception& e) {
            ADD_FAILURE() << c.describe() << "\n  not a gantryplan::Error: " << e.what();
        }
    }
    EXPECT_GT(checked, 250);
}

// The CLI in-process: the same commands main() registers, parsed and run by runCommandLine.
int runCli(const std::vector<std::string>& args, std::string& stderrText) {
    CLI::App app{"gantryplan"};
    app.require_subcommand(1);
    int exitCode = 0;
    cli::addGenerateCommand(app, exitCode);
    cli::addSolveCommand(app, exitCode);
    cli::addPlanCommand(app, exitCode);
    cli::addBenchCommand(app, exitCode);
    cli::addTrainCommand(app, exitCode);
    cli::addWorkcellCommands(app, exitCode);
    cli::addCompareCommand(app, exitCode);
    cli::addReportCommand(app, exitCode);
    cli::addInspectCommand(app, exitCode);
    cli::addStateCommand(app, exitCode);
    cli::addReplanCommand(app, exitCode);
    cli::addSimulateCommand(app, exitCode);
    std::vector<std::string> words{"gantryplan"};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    const int rc = cli::runCommandLine(app, static_cast<int>(argv.size()), argv.data(), exitCode);
    (void)testing::internal::GetCapturedStdout();
    stderrText = testing::internal::GetCapturedStderr();
    return rc;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
    return s;
}

TEST(HostileCorpus, EveryBadCommandLineExitsWithCode2NamingTheOption) {
    const std::filesystem::path work = test::freshTempDir("corpus-cli"), out = work / "out";
    // The plan and state the state/replan rows start from: the default scenario, planned quickly.
    PlanSettings settings;
    settings.costs = "oracle";
    settings.solver = "nn";
    const Plan plan = planWorkcell(readWorkcellFile(defaultScenarioFile()), settings);
    PlanFileOptions files;
    files.scenarioFile = defaultScenarioFile();
    writePlanFiles(plan, work / "plan", files);
    writeExecutionStateFile(work / "state.json", executionStateAt(plan, 30));
    int checked = 0;
    for (const Case& c : corpus()) {
        if (c.kind != "cli") continue;
        std::string line = replaceAll(c.target, "{instance}", (hostileDir() / "seeds" / "instance.json").string());
        line = replaceAll(line, "{plan}", (work / "plan" / "plan.json").string());
        line = replaceAll(line, "{state}", (work / "state.json").string());
        line = replaceAll(line, "{workcell}", sourcePath("environments/scenarios/mixed-s123-000.json").string());
        line = replaceAll(line, "{wup}", (test::testDataDir() / "wup" / "wall-latin1-crlf.wup").string());
        line = replaceAll(line, "{out}", out.string());
        std::vector<std::string> args;
        for (const std::string& w : split(line, ' ')) args.push_back(w == "''" ? std::string() : w);
        std::string err;
        const int rc = runCli(args, err);
        ++checked;
        EXPECT_EQ(rc, std::stoi(c.bad)) << c.describe() << "\n  stderr: " << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.describe() << "\n  not one line: " << err;
        expectMentions(err, c);
        // Nothing is written on error.
        EXPECT_FALSE(std::filesystem::exists(out)) << c.describe() << "\n  wrote " << out;
    }
    EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace gantryplan
