#include "ViewerAssets.h"

#include <stdexcept>
#include <string>

namespace gantryplan::cli {

std::string_view viewerAsset(std::string_view name) {
    for (std::size_t i = 0; i < kViewerAssetsCount; ++i)
        if (name == kViewerAssets[i].name) return {kViewerAssets[i].data, kViewerAssets[i].size};
    throw std::logic_error("viewer/" + std::string(name) + " is not embedded in this build (apps/CMakeLists.txt)");
}

}  // namespace gantryplan::cli
