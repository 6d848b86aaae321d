#pragma once
// On-disk cache of path-cost matrices keyed by a hash of the workcell (its JSON, plus the bytes of
// a referenced OctoMap file), the builder and its settings. One JSON file per key.
#include <filesystem>
#include <optional>

#include "gantryplan/costmap/PathCostMatrix.h"

namespace gantryplan {

std::string costMatrixCacheKey(const CostMatrixBuilder& builder, const Workcell& workcell, const CostMapOptions& options);

// One entry as buildCached reads it: `key` and `builder` must be the ones it was written for and
// the paths must fit `workcell` (every pair once, each running between its nodes' points inside
// the workspace). A damaged or foreign entry is an InputError naming the file and the field.
PathCostMatrix readCostMatrixCacheEntry(const std::filesystem::path& file, const std::string& key, const std::string& builder,
                                        const Workcell& workcell);

// Returns the cached matrix when present and readable; otherwise builds it and stores it
// (written atomically). An empty cacheDir disables caching.
PathCostMatrix buildCached(const CostMatrixBuilder& builder, const Workcell& workcell, const CostMapOptions& options,
                           const std::filesystem::path& cacheDir);

}  // namespace gantryplan
