#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gantryplan/core/Random.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan::test {

// tests/data of the source tree: the public benchmark files (with their licences) the tests read.
std::filesystem::path testDataDir();
// A fresh empty folder under the system temp dir, unique per call.
std::filesystem::path freshTempDir(const std::string& tag);

// Random instance with n tasks in the unit square x scale, demands in [1, maxDemand], capacity Q.
// Rows of a simple comma-separated file (no quoting) keyed by the first cell; the header is skipped.
std::map<std::string, std::vector<std::string>> readCsvByFirstColumn(const std::filesystem::path& file);

Instance randomInstance(Rng& rng, int n, int capacity, int maxDemand, double scale = 10.0);
// `instance` continued from a random start in the square [0, scale]^2 (Euclidean costs to every
// node) with a random magazine 0..Q.
Instance withRandomStart(Rng& rng, const Instance& instance, double scale = 10.0);
// `instance` continued from `at` with `magazineNails`, straight-line costs (x, y) from there.
Instance withStartAt(const Instance& instance, const Point3& at, int magazineNails);

}  // namespace gantryplan::test
