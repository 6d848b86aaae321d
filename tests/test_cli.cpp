// Runs the built `gantryplan` binary as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <regex>
#include <thread>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace {
struct CliRun {
    int exitCode;
    std::string out, err;
};

fs::path tempDir(const std::string& tag) {
    const auto dir = fs::temp_directory_path() / ("gantryplan-cli-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

CliRun run(const std::string& args, const fs::path& workDir, const std::string& env = "") {
    const fs::path errFile = workDir / "stderr.txt";
    const std::string cmd = "cd '" + workDir.string() + "' && " + env + " '" + std::string(GANTRYPLAN_BINARY) + "' " + args +
                            " 2>'" + errFile.string() + "'";
    FILE* pipe = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf{};
    size_t got;
    while ((got = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), got);
    const int status = pclose(pipe);
    return CliRun{WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, slurp(errFile)};
}

int lineCount(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// A `gantryplan` process in the background, its stdout and stderr in files of the work folder.
struct Background {
    pid_t pid = -1;
    fs::path out, err;
};

Background start(const std::string& args, const fs::path& workDir, const std::string& tag) {
    Background b{-1, workDir / (tag + ".out"), workDir / (tag + ".err")};
    // exec: the shell becomes the binary, so the pid is the binary's (to kill it).
    const std::string cmd = "cd '" + workDir.string() + "' && exec '" + std::string(GANTRYPLAN_BINARY) + "' " + args +
                            " >'" + b.out.string() + "' 2>'" + b.err.string() + "'";
    b.pid = ::fork();
    if (b.pid == 0) {
        ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    return b;
}

using Clock = std::chrono::steady_clock;

// The exit code once the process has ended (128 + signal if killed), or -1 after `seconds`.
int waitFor(Background& b, double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < deadline) {
        int status = 0;
        if (::waitpid(b.pid, &status, WNOHANG) == b.pid)
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
}

// The file's text once it contains `text`, or "" after `seconds`.
std::string waitForText(const fs::path& file, const std::string& text, double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < deadline) {
        const std::string content = slurp(file);
        if (content.find(text) != std::string::npos) return content;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return "";
}

// The port rank 0 chose when asked for port 0, read from its log ("" if it did not say in time).
std::string rendezvousPort(const Background& rankZero) {
    const std::string log = waitForText(rankZero.err, ", waiting for the other ranks", 30);
    std::smatch m;
    return std::regex_search(log, m, std::regex("rendezvous at 127\\.0\\.0\\.1:([0-9]+)")) ? m[1].str() : "";
}

std::string fingerprint(const std::string& out) {
    std::smatch m;
    return std::regex_search(out, m, std::regex("weights fingerprint ([0-9a-f]+)")) ? m[1].str() : "";
}
}  // namespace

TEST(Cli, HelpEverywhere) {
    const fs::path dir = tempDir("help");
    for (const std::string sub : {"", "generate ", "solve ", "plan ", "bench ", "bench table2 ", "bench capacity ", "compare ",
                                  "train ", "workcells ", "costs ", "report ", "inspect "}) {
        const CliRun r = run(sub + "--help", dir);
        EXPECT_EQ(r.exitCode, 0) << sub;
        EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << r.out;
        if (sub == "generate ") {
            for (const char* option : {"--frame", "--tasks", "--joists", "--blocking-rows", "--stud-spacing", "--openings", "--frames"})
                EXPECT_NE(r.out.find(option), std::string::npos) << option;
        }
    }
}

TEST(Cli, GenerateIsDeterministicAndSolveWritesSolutions) {
    const fs::path dir = tempDir("gen");
    ASSERT_EQ(run("generate --seed 123 --count 3 --out a", dir).exitCode, 0);
    ASSERT_EQ(run("generate --seed 123 --count 3 --out b", dir).exitCode, 0);
    for (const std::string f : {"frame-s123-000.json", "frame-s123-001.json", "frame-s123-002.json"}) {
        ASSERT_TRUE(fs::exists(dir / "a" / f));
        EXPECT_EQ(slurp(dir / "a" / f), slurp(dir / "b" / f));
    }
    const CliRun one = run("solve --solver nn --instance a/frame-s123-000.json --out s.json", dir);
    EXPECT_EQ(one.exitCode, 0) << one.err;
    EXPECT_NE(one.out.find("distance"), std::string::npos);
    EXPECT_NE(one.out.find("tour 1: 0 ->"), std::string::npos);
    EXPECT_NE(slurp(dir / "s.json").find("\"gantryplan.solution\""), std::string::npos);
    const CliRun all = run("solve --instance a --out sols --quiet", dir);
    EXPECT_EQ(all.exitCode, 0) << all.err;
    EXPECT_NE(all.out.find("mean over 3 instances"), std::string::npos) << all.out;
    EXPECT_TRUE(fs::exists(dir / "sols" / "frame-s123-002.solution.json"));
    const CliRun policy = run("solve --solver policy --instance a --out psols --quiet", dir);
    EXPECT_EQ(policy.exitCode, 0) << policy.err;
    EXPECT_NE(policy.out.find("decoded as one batch"), std::string::npos) << policy.out;
    EXPECT_TRUE(fs::exists(dir / "psols" / "frame-s123-002.solution.json"));
}

TEST(Cli, BadInputGivesOneLineErrorNonZeroExitAndNoOutputFile) {
    const fs::path dir = tempDir("bad");
    std::ofstream(dir / "broken.json") << "{\"schema\": \"gantryplan.instance\", \"version\": 1, \"capacity_nails\": -3}";
    const CliRun r = run("solve --instance broken.json --out out.json", dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("capacity_nails"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.json"));

    const CliRun missing = run("solve --instance nowhere.json --out out.json", dir);
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("nowhere.json: no such file"), std::string::npos) << missing.err;

    const CliRun solver = run("solve --solver magic --instance broken.json", dir);
    EXPECT_EQ(solver.exitCode, 2);
    EXPECT_NE(solver.err.find("unknown solver 'magic'"), std::string::npos) << solver.err;

    const CliRun count = run("generate --count 0 --out g", dir);
    EXPECT_EQ(count.exitCode, 2);
    EXPECT_FALSE(fs::exists(dir / "g"));

    const CliRun storage = run("generate --storage-placement middle --out g", dir);
    EXPECT_EQ(storage.exitCode, 2);
    EXPECT_NE(storage.err.find("storage placement 'middle'"), std::string::npos);

    // Usage errors: one line naming what is wrong, exit code 2, for every way of getting it wrong.
    for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
             {"solve", "--instance"},
             {"frobnicate", "frobnicate"},
             {"generate --count abc --out g", "--count"},
             {"bench capacity --capacities 60,abc", "--capacities"},
             {"bench capacity --capacities 99999999999", "--capacities"},
             {"plan --no-such-option", "--no-such-option"},
             // Values a library would loop on, wrap or divide by: refused in the parse, by option.
             {"solve --instance broken.json --time-limit nan", "--time-limit"},
             {"solve --instance broken.json --time-limit -1", "--time-limit"},
             {"solve --instance broken.json --iterations -5", "--iterations"},
             {"generate --seed -1 --out g", "--seed"},
             {"plan --threads 0", "--threads"},
             {"plan --sample-seconds 1e-9", "--sample-seconds"},
             {"plan --validation-step 1e-9", "--validation-step"},
             {"costs --workcell broken.json --rrt-range -1", "--rrt-range"},
             {"train --layers -1 --out t", "--layers"},
             {"train --embedding 0 --out t", "--embedding"}}) {
        const CliRun u = run(args, dir);
        EXPECT_EQ(u.exitCode, 2) << args;
        EXPECT_EQ(lineCount(u.err), 1) << args << ": " << u.err;
        EXPECT_NE(u.err.find(words), std::string::npos) << args << ": " << u.err;
    }
    EXPECT_FALSE(fs::exists(dir / "t.ckpt"));
    EXPECT_FALSE(fs::exists(dir / "t.log.csv"));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temp file: " << e.path();
}

TEST(Cli, InspectShowsAnElementAndRefusesABadOneWritingNothing) {
    const fs::path dir = tempDir("inspect");
    const std::string wall = std::string(GANTRYPLAN_SOURCE_DIR) + "/tests/data/wup/wall-latin1-crlf.wup";
    const CliRun ok = run("inspect '" + wall + "' --out seen", dir);
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_NE(ok.out.find("total: 7 nail lines, 86 nails in lines"), std::string::npos) << ok.out;
    EXPECT_TRUE(fs::exists(dir / "seen" / "element.svg"));
    EXPECT_TRUE(fs::exists(dir / "seen" / "element.json"));
    std::ofstream(dir / "cut.wup") << "VERSION 3.4;\nELM 1000,1000,100;\nPLI1 1000,1000,10,0,0,40,b,90;\nNR 10,10,10,900,-5,10;\n";
    for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
             {"inspect cut.wup --out bad", "cut.wup:4: NR: parameter 5 (a, spacing): must not be negative"},
             {"inspect nowhere.wup --out bad", "nowhere.wup"},
             {"inspect '" + wall + "' --machine nowhere.json --out bad", "nowhere.json"},
             {"plan --machine nowhere.json --out bad", "nowhere.json"}}) {
        const CliRun r = run(args, dir);
        EXPECT_EQ(r.exitCode, 2) << args;
        EXPECT_EQ(lineCount(r.err), 1) << args << ": " << r.err;
        EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir / "bad")) << args;
    }
    // plan --machine: the machine's magazine replaces the workcell's.
    std::string machine = slurp(std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/machines/default.json");
    machine.replace(machine.find("\"magazine_nails\": 100"), 21, "\"magazine_nails\": 37");
    std::ofstream(dir / "m.json") << machine;
    const CliRun plan = run("plan --machine m.json --costs oracle --solver nn --cache '' --out p", dir);
    EXPECT_EQ(plan.exitCode, 0) << plan.err;
    EXPECT_NE(plan.out.find("magazine 37 nails"), std::string::npos) << plan.out;
    // costs --machine: a travel height above the beams leaves no detour.
    machine.replace(machine.find("\"travel_height_m\": 0.5"), 22, "\"travel_height_m\": 1.5");
    std::ofstream(dir / "high.json") << machine;
    const std::string beams = std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/scenarios/beams-s123-000.json";
    const CliRun low = run("costs --workcell '" + beams + "' --costs oracle", dir);
    const CliRun high = run("costs --workcell '" + beams + "' --costs oracle --machine high.json", dir);
    EXPECT_EQ(low.out.find(" 0 longer than straight"), std::string::npos) << low.out;
    EXPECT_NE(high.out.find(" 0 longer than straight"), std::string::npos) << high.out;
}

TEST(Cli, PlanDefaultRunsTheShippedScenarioEndToEnd) {
    const fs::path dir = tempDir("plan");
    const CliRun r = run("plan", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("scenario beams-s123-000"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("path costs (rrtstar)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("re-validated"), std::string::npos) << r.out;
    for (const char* f : {"plan.json", "trajectory.csv", "trajectory.json", "program.gcode", "plan.svg", "plan.html"})
        EXPECT_FALSE(slurp(dir / "plan-out" / f).empty()) << f;
    EXPECT_NE(slurp(dir / "plan-out" / "plan.json").find("\"gantryplan.plan\""), std::string::npos);
    EXPECT_NE(slurp(dir / "plan-out" / "plan.svg").find("</svg>"), std::string::npos);
    EXPECT_NE(slurp(dir / "plan-out" / "plan.html").find("id=\"plan-scene\""), std::string::npos);
    EXPECT_NE(r.out.find("plan.html}"), std::string::npos) << r.out;
}

TEST(Cli, LoadsTorchOnlyWhenAPolicyDecodes) {
    // The dynamic loader lists every library it loads (LD_DEBUG=files, on stderr): a plan that
    // decodes no policy never loads the policy library or torch; a policy solve loads both.
    const fs::path dir = tempDir("lazy-torch");
    const CliRun plan = run("plan --costs oracle --solver exact --cache ''", dir, "LD_DEBUG=files");
    ASSERT_EQ(plan.exitCode, 0) << plan.err.substr(0, 2000);
    EXPECT_EQ(plan.err.find("libtorch"), std::string::npos);
    EXPECT_EQ(plan.err.find("libgantryplan_policy"), std::string::npos);
    const std::string instance = std::string(GANTRYPLAN_SOURCE_DIR) + "/tests/data/benchmarks/sdvrp/SET-4/eil22.sd";
    const CliRun solve = run("solve --solver policy --instance '" + instance + "'", dir, "LD_DEBUG=files");
    ASSERT_EQ(solve.exitCode, 0) << solve.err.substr(0, 2000);
    EXPECT_NE(solve.err.find("libgantryplan_policy"), std::string::npos);
    EXPECT_NE(solve.err.find("libtorch_cpu"), std::string::npos);
    // --explain plans the decode and prints it: nothing decoded, nothing loaded, nothing written.
    const CliRun explain =
        run("solve --solver policy --explain --out never.json --instance '" + instance + "'", dir, "LD_DEBUG=files");
    ASSERT_EQ(explain.exitCode, 0) << explain.err.substr(0, 2000);
    EXPECT_EQ(explain.err.find("libtorch"), std::string::npos);
    EXPECT_EQ(explain.err.find("libgantryplan_policy"), std::string::npos);
    EXPECT_EQ(explain.out.rfind("policy on 'eil22' (21 tasks", 0), 0u) << explain.out;
    EXPECT_NE(explain.out.find("the whole frame by the frame model under 4 symmetries"), std::string::npos) << explain.out;
    EXPECT_FALSE(fs::exists(dir / "never.json"));
}

TEST(Cli, ACutMapIsRefusedOnOneLineWithOctoMapsReasonAndNothingElseOnStderr) {
    // OctoMap prints its own "ERROR: ..." to stderr while it reads; that is captured and becomes
    // the reason in our one line.
    const fs::path dir = tempDir("cut-map");
    const std::string whole = slurp(fs::path(GANTRYPLAN_SOURCE_DIR) / "environments" / "scenarios" / "maps" / "geb079.bt");
    std::ofstream(dir / "cut.bt", std::ios::binary) << whole.substr(0, 3000);
    const CliRun r = run("workcells --map cut.bt --map-window 0 0 5 5 --out cells", dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("cut.bt: cannot read binary OctoMap (.bt): Tree size mismatch"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "cells"));
}

TEST(Cli, ReportDrawsATrainingLogAndRefusesBadOnes) {
    const fs::path dir = tempDir("report");
    const std::string log = std::string(GANTRYPLAN_SOURCE_DIR) + "/models/paper-q100.log.csv";
    const CliRun r = run("report --log '" + log + "' --out curve.svg", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("wrote curve.svg"), std::string::npos) << r.out;
    EXPECT_NE(slurp(dir / "curve.svg").find("<polyline class=\"series validation\""), std::string::npos);

    std::ofstream(dir / "bad.log.csv") << "step,instances,elapsed_s,instances_per_s,train_cost,baseline_cost,val_greedy_cost,val_gap\n"
                                          "10,512,1,512,30,31,25,0.1\n20,1024,2,512,30,31,oops,0.1\n";
    const CliRun bad = run("report --log bad.log.csv --out bad.svg", dir);
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("bad.log.csv: line 3, column 'val_greedy_cost'"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad.svg"));
    const CliRun missing = run("report --log nowhere.log.csv --out none.svg", dir);
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("nowhere.log.csv: no such file"), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(dir / "none.svg"));
}

TEST(Cli, BenchWritesTablesAndRejectsUnknownSolvers) {
    const fs::path dir = tempDir("bench");
    const CliRun r = run("bench table2 --count 2 --solvers exact,nn --out b", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(slurp(dir / "b" / "table2.csv").find("exact,"), std::string::npos);
    EXPECT_NE(slurp(dir / "b" / "table2.md").find("| nn |"), std::string::npos);
    const CliRun c = run("bench capacity --count 1 --capacities 60 --out c", dir);
    ASSERT_EQ(c.exitCode, 0) << c.err;
    EXPECT_NE(slurp(dir / "c" / "capacity.csv").find("60,27.2099,exact"), std::string::npos);
    const CliRun bad = run("bench table2 --count 2 --solvers nope --out d", dir);
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_FALSE(fs::exists(dir / "d"));
    const CliRun badRegions = run("bench table2 --count 2 --solvers nn --regions-from -1 --out e", dir);
    EXPECT_EQ(badRegions.exitCode, 2);
    EXPECT_NE(badRegions.err.find("--regions-from"), std::string::npos) << badRegions.err;
    EXPECT_FALSE(fs::exists(dir / "e"));
    // bench files reads its reference table with the CSV reader: empty cells keep their column.
    ASSERT_EQ(run("generate --count 2 --out inst", dir).exitCode, 0);
    std::ofstream(dir / "ref.csv") << "instance,a,b,c\nframe-s123-000,,19.5,5\nframe-s123-001,1,20.5,5\n";
    const CliRun f = run("bench files --instances inst --reference ref.csv --column b --solver nn --out f", dir);
    ASSERT_EQ(f.exitCode, 0) << f.err;
    EXPECT_NE(slurp(dir / "f" / "files.csv").find("frame-s123-000,19.5,"), std::string::npos) << slurp(dir / "f" / "files.csv");
}

TEST(Cli, TrainWritesModelLogAndCheckpointAndThePolicySolvesWithIt) {
    const fs::path dir = tempDir("train");
    const std::string tiny = "--embedding 16 --heads 2 --layers 1 --feed-forward 32 --batch 4 --validation 8 --eval-every 1";
    const CliRun r = run("train --out m/tiny --steps 2 --reference none " + tiny, dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "m" / "tiny.pt"));
    EXPECT_TRUE(fs::exists(dir / "m" / "tiny.ckpt"));
    EXPECT_NE(slurp(dir / "m" / "tiny.log.csv").find("step,instances"), std::string::npos);
    const CliRun resumed = run("train --out m/tiny --steps 3 --resume --reference none " + tiny, dir);
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("resumed"), std::string::npos) << resumed.err;
    // A different architecture cannot resume this checkpoint.
    const CliRun other = run("train --out m/tiny --steps 4 --resume --reference none --embedding 32 --heads 2 --layers 1 "
                             "--feed-forward 32 --batch 4 --validation 8", dir);
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_NE(other.err.find("architecture"), std::string::npos) << other.err;
    ASSERT_EQ(run("generate --count 1 --out inst", dir).exitCode, 0);
    const std::string model = "GANTRYPLAN_POLICY='" + (dir / "m" / "tiny.pt").string() + "'";
    for (const std::string solver : {"policy", "policy-multistart", "policy-sample"}) {
        const CliRun p = run("solve --solver " + solver + " --instance inst/frame-s123-000.json", dir, model);
        EXPECT_EQ(p.exitCode, 0) << solver << ": " << p.err;
        EXPECT_NE(p.out.find("tour 1: 0 ->"), std::string::npos) << p.out;
    }
    const CliRun missing = run("solve --solver policy --instance inst/frame-s123-000.json", dir,
                               "GANTRYPLAN_POLICY='" + (dir / "none.pt").string() + "'");
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("no such policy file"), std::string::npos) << missing.err;
}

TEST(Cli, TrainDistributedBadInputNamesTheOptionOrVariableWithExitCode2) {
    const fs::path dir = tempDir("trainbad");
    const std::string tiny = "--embedding 16 --heads 2 --layers 1 --feed-forward 32 --batch 4 --validation 4 --reference none --steps 1";
    struct Case {
        std::string args, env, named;
    };
    const std::vector<Case> cases = {
        {"--world-size 2 --rank 2", "", "--rank"},
        {"--world-size 2 --rank 1 --master nohost", "", "--master"},
        {"--world-size 2 --master 127.0.0.1:99999", "", "--master"},
        {"--world-size 2 --rank 1 --master 127.0.0.1:0", "", "--master"},
        {"--world-size 2 --sampling batch", "", "--sampling"},
        {"", "WORLD_SIZE=abc", "WORLD_SIZE"},
        {"", "WORLD_SIZE=2 RANK=2", "RANK"},
        {"", "WORLD_SIZE=2 RANK=1 MASTER_PORT=x", "MASTER_PORT"},
    };
    for (const Case& c : cases) {
        const CliRun r = run("train --out m/x " + c.args + " " + tiny, dir, c.env);
        EXPECT_EQ(r.exitCode, 2) << c.env << " " << c.args << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(c.named), std::string::npos) << c.named << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "m"));
    // The command line wins over the launchers' variables.
    const CliRun wins = run("train --out m/x --world-size 1 --rank 0 " + tiny, dir, "WORLD_SIZE=abc RANK=7");
    EXPECT_EQ(wins.exitCode, 0) << wins.err;
}

TEST(Cli, TrainKilledRankEndsItsPeerWithinTheTimeoutAndBothRanksResumeFromTheCheckpoint) {
    const fs::path dir = tempDir("killrank");
    constexpr int kTimeoutSeconds = 10;
    const std::string tiny = "--embedding 16 --heads 2 --layers 1 --feed-forward 32 --batch 4 --validation 8 --eval-every 1 "
                             "--reference none --checkpoint-minutes 0 --world-size 2 --timeout-seconds " +
                             std::to_string(kTimeoutSeconds);
    // Rank 1 writes nothing: its own --out prefix stays empty.
    Background zero = start("train --rank 0 --master 127.0.0.1:0 --out m/run --steps 100000 " + tiny, dir, "rank0");
    const std::string port = rendezvousPort(zero);
    ASSERT_FALSE(port.empty()) << slurp(zero.err);
    Background one = start("train --rank 1 --master 127.0.0.1:" + port + " --out m/rank1 --steps 100000 " + tiny, dir, "rank1");
    const std::string progress = waitForText(zero.err, "step 3  instances 24", 60);
    ASSERT_FALSE(progress.empty()) << slurp(zero.err) << slurp(one.err);
    ::kill(one.pid, SIGKILL);
    const auto killed = Clock::now();
    const int code = waitFor(zero, kTimeoutSeconds + 20);
    const double seconds = std::chrono::duration<double>(Clock::now() - killed).count();
    EXPECT_EQ(waitFor(one, 10), 128 + SIGKILL);
    if (code == -1) {  // still running: do not leave it behind
        ::kill(zero.pid, SIGKILL);
        waitFor(zero, 10);
    }
    EXPECT_EQ(code, 5) << slurp(zero.err);
    EXPECT_LT(seconds, kTimeoutSeconds);
    const std::string err = slurp(zero.err);
    const std::string lastLine = err.substr(err.rfind('\n', err.size() - 2) + 1);
    EXPECT_NE(lastLine.find("gantryplan: error: rank 0 of 2:"), std::string::npos) << err;
    EXPECT_EQ(err.find("gantryplan: error"), err.rfind("gantryplan: error")) << "one error line: " << err;

    // The last checkpoint is whole: it exports, and both ranks resume from it.
    ASSERT_EQ(run("train --export --out m/run", dir).exitCode, 0);
    EXPECT_TRUE(fs::exists(dir / "m" / "run.pt"));
    int lastStep = 0;
    const std::regex stepLine("step ([0-9]+)  instances");
    for (auto it = std::sregex_iterator(err.begin(), err.end(), stepLine); it != std::sregex_iterator(); ++it)
        lastStep = std::stoi((*it)[1].str());
    const std::string more = " --resume --steps " + std::to_string(lastStep + 3) + " ";
    Background resumedZero = start("train --rank 0 --master 127.0.0.1:0 --out m/run" + more + tiny, dir, "resumed0");
    const std::string resumePort = rendezvousPort(resumedZero);
    ASSERT_FALSE(resumePort.empty()) << slurp(resumedZero.err);
    Background resumedOne = start("train --rank 1 --master 127.0.0.1:" + resumePort + " --out m/rank1" + more + tiny, dir, "resumed1");
    EXPECT_EQ(waitFor(resumedZero, 60), 0) << slurp(resumedZero.err);
    EXPECT_EQ(waitFor(resumedOne, 10), 0) << slurp(resumedOne.err);
    EXPECT_NE(slurp(resumedZero.err).find("resumed m/run.ckpt at step"), std::string::npos) << slurp(resumedZero.err);
    const std::string rankZeroWeights = fingerprint(slurp(resumedZero.out));
    EXPECT_FALSE(rankZeroWeights.empty()) << slurp(resumedZero.out);
    EXPECT_EQ(fingerprint(slurp(resumedOne.out)), rankZeroWeights) << "the ranks ended with different weights";
    for (const char* suffix : {".ckpt", ".pt", ".log.csv"}) EXPECT_FALSE(fs::exists(dir / "m" / (std::string("rank1") + suffix)));
}

TEST(Cli, TheShippedMapScenarioRegeneratesUnchanged) {
    // The map placement starts from the paper frame's open workcell; only the map path differs
    // (written relative to the output folder).
    const fs::path dir = tempDir("map");
    const std::string scenarios = std::string(GANTRYPLAN_SOURCE_DIR) + "/environments/scenarios/";
    const CliRun r = run("workcells --map '" + scenarios + "maps/geb079.bt' --map-window -2 1.7 8 6.9 --count 1 --out cells", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto withoutMapPath = [](std::string text) {
        const auto at = text.find("\"file\":");
        return at == std::string::npos ? text : text.substr(0, at) + text.substr(text.find('\n', at));
    };
    const std::string shipped = slurp(scenarios + "map-geb079-s123-000.json");
    ASSERT_NE(shipped.find("\"file\": \"maps/geb079.bt\""), std::string::npos);
    EXPECT_EQ(withoutMapPath(slurp(dir / "cells" / "map-geb079-s123-000.json")), withoutMapPath(shipped));
}

TEST(Cli, GenerateAndWorkcellsTakeFramesOfEveryKindAndSize) {
    const fs::path dir = tempDir("frames");
    const CliRun wall = run("generate --frame wall --openings 2 --wall-length 7 --count 2 --out w", dir);
    ASSERT_EQ(wall.exitCode, 0) << wall.err;
    const std::string panel = slurp(dir / "w" / "wall-s123-001.json");
    EXPECT_NE(panel.find("wall-panel"), std::string::npos);
    EXPECT_NE(panel.find("king-header=4"), std::string::npos) << "two openings, two header ends each";
    const CliRun multi = run("generate --frame multi --tasks 100 --count 1 --out m", dir);
    ASSERT_EQ(multi.exitCode, 0) << multi.err;
    EXPECT_NE(multi.out.find("--tasks 100: 2 frames"), std::string::npos) << multi.out;
    EXPECT_TRUE(fs::exists(dir / "m" / "multi-s123-000.json"));
    const CliRun cells = run("workcells --frame wall --family clamps --count 1 --out c", dir);
    ASSERT_EQ(cells.exitCode, 0) << cells.err;
    EXPECT_NE(slurp(dir / "c" / "clamps-wall-s123-000.json").find("\"clamp 1\""), std::string::npos);
    // A bad size: one line naming the option, exit code 2, nothing written.
    const CliRun bad = run("workcells --frame floor --joists 41 --out bad", dir);
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("--joists"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(Cli, StateReplanAndSimulateRunFromTheCommandLine) {
    const fs::path dir = tempDir("replan");
    ASSERT_EQ(run("plan --costs oracle --cache '' --out p", dir).exitCode, 0);
    const CliRun state = run("state --plan p/plan.json --time 40 --out s.json", dir);
    ASSERT_EQ(state.exitCode, 0) << state.err;
    const CliRun replan = run("replan --plan p/plan.json --state s.json --add-obstacle box:3.0,2.0,0,3.4,2.4,1.0:stack --out r", dir);
    ASSERT_EQ(replan.exitCode, 0) << replan.err;
    EXPECT_NE(replan.out.find("change: obstacle 'stack' added"), std::string::npos) << replan.out;
    EXPECT_TRUE(fs::exists(dir / "r" / "plan.json"));
    EXPECT_TRUE(fs::exists(dir / "r" / "program.gcode"));
    // A state of another plan: one line naming the state file and its field, nothing written.
    std::string text = slurp(dir / "s.json");
    text.replace(text.find("\"plan_id\": \"") + 12, 4, "beef");
    std::ofstream(dir / "other.json") << text;
    const CliRun other = run("replan --plan p/plan.json --state other.json --out bad", dir);
    EXPECT_EQ(other.exitCode, 2) << other.err;
    EXPECT_EQ(lineCount(other.err), 1) << other.err;
    EXPECT_NE(other.err.find("other.json"), std::string::npos) << other.err;
    EXPECT_NE(other.err.find("plan_id"), std::string::npos) << other.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
    const CliRun sim = run("simulate --disruptions 8", dir);
    EXPECT_EQ(sim.exitCode, 0) << sim.out << sim.err;
    EXPECT_NE(sim.out.find("all checks passed"), std::string::npos) << sim.out;
}

TEST(Cli, PlansAnElementAndRefusesWhatDoesNotApplyWritingNothing) {
    const fs::path dir = tempDir("plan-element");
    const std::string wall = std::string(GANTRYPLAN_SOURCE_DIR) + "/tests/data/wup/wall-latin1-crlf.wup";
    const CliRun ok = run("plan --element '" + wall + "' --cache '' --out planned", dir);
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_NE(ok.out.find("phase PLA1 (unit 20 stapler)"), std::string::npos) << ok.out;
    EXPECT_NE(ok.out.find("as written"), std::string::npos) << ok.out;
    for (const char* file : {"plan.json", "plan.svg", "frame.gcode", "PLI1.gcode", "PLA1.gcode", "PLA1.csv"})
        EXPECT_TRUE(fs::exists(dir / "planned" / file)) << file;
    const CliRun compared = run("compare --element '" + wall + "' --cache '' --out compared", dir);
    EXPECT_EQ(compared.exitCode, 0) << compared.err;
    EXPECT_NE(compared.out.find("| PLA1 |"), std::string::npos) << compared.out;
    EXPECT_TRUE(fs::exists(dir / "compared" / "compare.md"));
    const CliRun continued = run("replan --element '" + wall + "' --phase PLI1 --time 60 --cancel-task 4 --add-obstacle box:0.7,0.2,0,0.85,1.4,1:stack --add-line 2.2,1.5,2.2,2.5,0.2 --cache '' --out continued", dir);
    EXPECT_EQ(continued.exitCode, 0) << continued.err;
    EXPECT_NE(continued.out.find("2 phases"), std::string::npos) << continued.out;
    EXPECT_TRUE(fs::exists(dir / "continued" / "PLI1.gcode"));
    const CliRun stateRun = run("state --element '" + wall + "' --phase PLI1 --time 60 --cache '' --out s.json", dir);
    EXPECT_EQ(stateRun.exitCode, 0) << stateRun.err;
    EXPECT_NE(slurp((dir / "s.json").string()).find("gantryplan.element_state"), std::string::npos);
    const CliRun simulated = run("simulate --element '" + wall + "' --disruptions 6 --cache ''", dir);
    EXPECT_EQ(simulated.exitCode, 0) << simulated.err;
    EXPECT_NE(simulated.out.find("0 lost, 0 doubled"), std::string::npos) << simulated.out;
    for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
             {"plan --element '" + wall + "' --scenario x.json --out bad", "--element and --scenario"},
             {"plan --element '" + wall + "' --solver policy --cache '' --out bad", "does not plan nail lines"},
             {"plan --element '" + wall + "' --polish 2 --out bad", "--polish does not apply to --element"},
             {"plan --element nowhere.wup --out bad", "nowhere.wup"},
             {"compare --element '" + wall + "' --solvers ls --out bad", "--solvers does not apply to --element"},
             {"replan --element '" + wall + "' --out bad", "--element needs --phase"},
             {"replan --element '" + wall + "' --phase PLI1 --map x.bt --out bad", "--map does not apply to --element"},
             {"replan --element '" + wall + "' --phase PLI1 --add-obstacle cylinder:1,1,0.1,0,1 --out bad", "takes boxes"},
             {"replan --out bad", "--plan is required"},
             {"state --element '" + wall + "' --time 3 --out bad", "--element needs --phase and --time"},
             {"simulate --element '" + wall + "' --jobs 2", "--jobs does not apply to --element"},
             {"replan --element '" + wall + "' --phase PLI1 --add-line 1,1,2,x,0.1 --out bad", "--add-line takes"},
             {"replan --element '" + wall + "' --phase PLI1 --add-line 1,1,2,2,0 --out bad", "SPACING > 0"},
             {"replan --element '" + wall + "' --phase PLI1 --add-line 0,0,1e6,0,0.001 --out bad", "more than 10000 nails"}}) {
        const CliRun r = run(args, dir);
        EXPECT_EQ(r.exitCode, 2) << args;
        EXPECT_EQ(lineCount(r.err), 1) << args << ": " << r.err;
        EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir / "bad")) << args;
    }
    // Known only once the element is planned: after its progress lines, one error line.
    for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
             {"replan --element '" + wall + "' --phase PLX --cache '' --out bad", "--phase PLX is not a phase of the plan (frame, PLI1, PLA1)"},
             {"replan --element '" + wall + "' --phase PLI1 --failed-nail 2-0 --cache '' --out bad", "--failed-nail takes TASK:NAIL"},
             {"replan --element '" + wall + "' --phase PLI1 --time 1 --failed-nail 2:0 --cache '' --out bad", "was not shot by"}}) {
        const CliRun r = run(args, dir);
        EXPECT_EQ(r.exitCode, 2) << args;
        const std::string last = r.err.substr(r.err.rfind("gantryplan: error:"));
        EXPECT_EQ(lineCount(last), 1) << args << ": " << r.err;
        EXPECT_NE(last.find(words), std::string::npos) << args << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir / "bad")) << args;
    }
}
