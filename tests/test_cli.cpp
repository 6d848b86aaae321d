// Runs the built `gantryplan` binary as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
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
}  // namespace

TEST(Cli, HelpEverywhere) {
    const fs::path dir = tempDir("help");
    for (const std::string sub : {"", "generate ", "solve ", "plan ", "bench ", "bench table2 ", "bench capacity ", "compare ",
                                  "train ", "workcells ", "costs ", "report "}) {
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
             {"plan --no-such-option", "--no-such-option"}}) {
        const CliRun u = run(args, dir);
        EXPECT_EQ(u.exitCode, 2) << args;
        EXPECT_EQ(lineCount(u.err), 1) << args << ": " << u.err;
        EXPECT_NE(u.err.find(words), std::string::npos) << args << ": " << u.err;
    }
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temp file: " << e.path();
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
