// core/: the CSV reader, files, errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "TestHelpers.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Csv.h"
#include "gantryplan/core/Error.h"

using namespace gantryplan;
namespace fs = std::filesystem;

namespace {
std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Csv, EmptyCellsKeepTheirColumnAndQuotesAndCrlfAreRead) {
    const CsvTable t = CsvTable::parse("name,a,b,c\r\nX,,7,5\r\n\n\"Y, quoted\",\"say \"\"hi\"\"\",2,\r\n", "t.csv");
    ASSERT_EQ(t.rows(), 2u);
    EXPECT_EQ(t.header(), (std::vector<std::string>{"name", "a", "b", "c"}));
    EXPECT_EQ(t.cell(0, 1), "");
    EXPECT_EQ(t.number(0, *t.column("b")), 7.0);
    EXPECT_EQ(t.cell(1, 0), "Y, quoted");
    EXPECT_EQ(t.cell(1, 1), "say \"hi\"");
    EXPECT_EQ(t.cell(1, 3), "");
    EXPECT_EQ(t.lineOf(1), 4);
    EXPECT_TRUE(std::isnan(CsvTable::parse("v\nnan\n", "n.csv").number(0, 0)));
}

TEST(Csv, BadTablesNameFileLineAndColumn) {
    EXPECT_NE(messageOf([] { CsvTable::parse("a,b\n1,2,3\n", "r.csv"); }).find("r.csv: line 2 has 3 cells"), std::string::npos);
    EXPECT_NE(messageOf([] { CsvTable::parse("a\n\"open\n", "q.csv"); }).find("q.csv: line 2: unterminated"), std::string::npos);
    EXPECT_NE(messageOf([] { CsvTable::parse("", "e.csv"); }).find("e.csv: empty"), std::string::npos);
    const CsvTable t = CsvTable::parse("a,b\n1,x\n2,1e400\n", "n.csv");
    EXPECT_NE(messageOf([&] { t.number(0, 1); }).find("n.csv: line 2, column 'b': 'x' is not a number"), std::string::npos);
    EXPECT_NE(messageOf([&] { t.number(1, 1); }).find("out of range"), std::string::npos);
    EXPECT_NE(messageOf([&] { t.requireColumn("z"); }).find("no column 'z'"), std::string::npos);
}

TEST(AtomicFile, NeverReplacesWhatIsNotARegularFile) {
    const fs::path dir = test::freshTempDir("atomic");
    writeFileAtomically(dir / "a" / "b.txt", "one");
    writeFileAtomically(dir / "a" / "b.txt", "two");
    EXPECT_EQ(readTextFile(dir / "a" / "b.txt"), "two");
    // A symbolic link, a folder and a device are refused and left as they were.
    fs::create_symlink(dir / "a" / "b.txt", dir / "link");
    EXPECT_THROW(writeFileAtomically(dir / "link", "x"), InputError);
    EXPECT_TRUE(fs::is_symlink(dir / "link"));
    EXPECT_EQ(readTextFile(dir / "a" / "b.txt"), "two");
    EXPECT_NE(messageOf([&] { writeFileAtomically(dir / "a", "x"); }).find("is a folder"), std::string::npos);
    EXPECT_NE(messageOf([] { writeFileAtomically("/dev/null", "x"); }).find("/dev/null: is not a regular file"), std::string::npos);
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    for (const auto& e : fs::recursive_directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

namespace {
// Sets written into a folder the user shares (a file, and a sub-folder of their own when asked),
// the writer killed at random moments twelve times.
void writeSetsKilledAtRandom(bool withSubFolder) {
    namespace fs = std::filesystem;
    const fs::path dir = test::freshTempDir("shared-set") / "out";
    fs::create_directories(dir);
    std::ofstream(dir / "notes.txt") << "mine";
    if (withSubFolder) {
        fs::create_directories(dir / "photos");
        std::ofstream(dir / "photos" / "table.jpg") << "a photo";
    }
    struct stat before {};
    ASSERT_EQ(::stat((dir / "notes.txt").c_str(), &before), 0);
    const std::vector<std::string> names{"a.json", "b.csv", "c.json", "d.gcode", "e.svg", "f.html"};
    auto set = [&](int generation) {
        std::vector<NamedFile> files;
        for (const std::string& n : names) files.push_back({n, "generation " + std::to_string(generation) + "\n" + std::string(1 << 20, 'x')});
        return files;
    };
    auto generationOf = [&](const std::string& name) {
        std::ifstream in(dir / name);
        std::string word;
        int g = -1;
        in >> word >> g;
        return g;
    };
    writeFileSetAtomically(dir, set(0), "a.json");
    Rng rng(7);
    for (int run = 0; run < 12; ++run) {
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            for (int g = 1;; ++g) writeFileSetAtomically(dir, set(g), "a.json");
        }
        ::usleep(static_cast<useconds_t>(rng.uniformInt(2000, 60000)));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        // Whatever moment the kill came, the folder holds one whole set and the user's file.
        const int g = generationOf(names.front());
        ASSERT_GE(g, 0) << "run " << run << ": no " << names.front();
        for (const std::string& n : names) EXPECT_EQ(generationOf(n), g) << "run " << run << ": " << n << " of another set";
        struct stat after {};
        ASSERT_EQ(::stat((dir / "notes.txt").c_str(), &after), 0);
        EXPECT_EQ(after.st_ino, before.st_ino) << "the user's file was replaced, not kept";
    }
    // The next writer cleans what the killed ones left beside the folder.
    writeFileSetAtomically(dir, set(1000), "a.json");
    std::vector<std::string> beside;
    for (const auto& e : fs::directory_iterator(dir.parent_path())) beside.push_back(e.path().filename().string());
    EXPECT_EQ(beside, std::vector<std::string>{"out"});
    EXPECT_EQ(readTextFile(dir / "notes.txt"), "mine");
    if (withSubFolder) EXPECT_EQ(readTextFile(dir / "photos" / "table.jpg"), "a photo");  // back where it was, whatever the kills
}
}  // namespace

TEST(AtomicFile, ASetSharingAFolderWithTheUsersFilesAppearsWholeEvenWhenItsWriterIsKilled) { writeSetsKilledAtRandom(false); }

TEST(AtomicFile, ASetSharingAFolderWithTheUsersSubFoldersAppearsWholeEvenWhenItsWriterIsKilled) { writeSetsKilledAtRandom(true); }

TEST(AtomicFile, ReadsOnlyBoundedRegularFiles) {
    const fs::path dir = test::freshTempDir("read");
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    // A FIFO or /dev/zero would block or never end: refused at once.
    EXPECT_NE(messageOf([&] { readTextFile(dir / "fifo"); }).find("is not a regular file"), std::string::npos);
    EXPECT_NE(messageOf([] { readTextFile("/dev/zero"); }).find("/dev/zero: is not a regular file"), std::string::npos);
    EXPECT_NE(messageOf([&] { readTextFile(dir / "none.json"); }).find("none.json: no such file"), std::string::npos);
    std::ofstream(dir / "big") << std::string(100, 'x');
    EXPECT_NE(messageOf([&] { readTextFile(dir / "big", 10); }).find("100 bytes, more than the 10"), std::string::npos);
    EXPECT_EQ(readTextFile(dir / "big").size(), 100u);
}

TEST(Error, CategoriesAreSetWhereTheErrorIsThrown) {
    try {
        throw IoError("x");
    } catch (const Error& e) {
        EXPECT_EQ(e.category(), ErrorCategory::Io);
    }
    EXPECT_EQ(toString(ErrorCategory::Infeasible), "infeasible");
    EXPECT_THROW(readTextFile("/nonexistent/file"), InputError);
}
