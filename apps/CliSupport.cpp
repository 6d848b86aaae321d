#include "CliSupport.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <new>
#include <sstream>

#include "pipeline/DataPaths.h"
#include "pipeline/Solvers.h"

namespace gantryplan::cli {

int exitCodeFor(ErrorCategory category) {
    switch (category) {
        case ErrorCategory::Input: return kExitInput;
        case ErrorCategory::Infeasible: return kExitInfeasible;
        case ErrorCategory::Io: return kExitIo;
        case ErrorCategory::Internal: return kExitInternal;
    }
    return kExitInternal;
}

void GeneratorOptions::addTo(CLI::App& command) {
    command.add_option("--seed", seed, "batch seed (instance k uses the stream (seed, k))")->capture_default_str();
    command.add_option("--capacity", capacity, "magazine capacity Q, nails")->capture_default_str();
    command.add_option("--demand-draw", demandDraw, "per-instance | per-task (docs/generator.md)")->capture_default_str();
    command.add_option("--frame-placement", framePlacement, "centered | random")->capture_default_str();
    command.add_option("--storage-placement", storagePlacement,
                       "perimeter-outside-span | perimeter-any | side-edges")
        ->capture_default_str();
    command.add_option("--demand-min", demandMin, "smallest standard task demand, nails")->capture_default_str();
    command.add_option("--demand-max", demandMax, "largest standard task demand, nails")->capture_default_str();
}

FloorFrameRules GeneratorOptions::rules() const {
    FloorFrameRules r;
    r.capacityNails = capacity;
    r.demandDraw = parseDemandDraw(demandDraw);
    r.framePlacement = parseFramePlacement(framePlacement);
    r.storagePlacement = parseStoragePlacement(storagePlacement);
    r.demandMin = demandMin;
    r.demandMax = demandMax;
    r.validate();
    return r;
}

void printProgress(const std::string& what, int done, int total) {
    const int width = 30, filled = total ? done * width / total : width;
    std::cerr << "\r" << what << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
              << total << std::flush;
    if (done == total) std::cerr << "\n";
}

std::function<void(int, int)> progressPrinter(const std::string& what) {
    return [what](int done, int total) { printProgress(what, done, total); };
}

void printWarning(const std::string& line) { std::cerr << "gantryplan: warning: " << line << "\n"; }

std::vector<std::string> splitCommaList(const std::string& text, const std::string& option) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) throw InputError(option + ": empty item in '" + text + "'");
        out.push_back(item);
    }
    return out;
}

std::vector<int> parseIntList(const std::string& text, const std::string& option) {
    std::vector<int> out;
    for (const std::string& item : splitCommaList(text, option)) {
        errno = 0;
        char* end = nullptr;
        const long value = std::strtol(item.c_str(), &end, 10);
        if (end != item.c_str() + item.size()) throw InputError(option + ": '" + item + "' is not an integer");
        if (errno == ERANGE || value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
            throw InputError(option + ": '" + item + "' is out of range");
        out.push_back(static_cast<int>(value));
    }
    return out;
}

std::vector<std::filesystem::path> instanceFiles(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path.string() + ": no such file or folder");
    if (!fs::is_directory(path, ec)) return {path};
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path)) {
        const std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".json" || ext == ".sd" || ext == ".vrp")) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(path.string() + ": folder holds no .json, .sd or .vrp instance");
    return files;
}

const SolverRegistry& solverRegistry() {
    static const SolverRegistry registry = shippedSolvers(defaultPolicyFile());
    return registry;
}

int runGuarded(const std::function<int()>& body) {
    try {
        return body();
    } catch (const Error& e) {
        std::cerr << "gantryplan: " << (e.category() == ErrorCategory::Internal ? "internal error: " : "error: ") << e.what()
                  << "\n";
        return exitCodeFor(e.category());
    } catch (const std::bad_alloc&) {
        std::cerr << "gantryplan: error: out of memory\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        std::cerr << "gantryplan: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

int runCommandLine(CLI::App& app, int argc, char** argv, const int& commandExitCode) {
    if (argc > 1 && argv[1][0] != '-') {
        const std::string word = argv[1];
        std::string known;
        bool found = false;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
            known += (known.empty() ? "" : ", ") + sub->get_name();
            found = found || sub->get_name() == word;
        }
        if (!found) {
            std::cerr << "gantryplan: error: unknown command '" << word << "' (commands: " << known << ")\n";
            return kExitInput;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, naming the option or argument CLI11 complains about.
        std::string message = e.what();
        std::replace(message.begin(), message.end(), '\n', ' ');
        std::cerr << "gantryplan: error: " << message << " (see --help)\n";
        return kExitInput;
    }
    return commandExitCode;
}

}  // namespace gantryplan::cli
