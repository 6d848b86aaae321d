#include "ViewerAssets.h"

#include <string>

#include "gantryplan/core/Error.h"

namespace gantryplan {

std::string_view viewerAsset(std::string_view name) {
    for (std::size_t i = 0; i < kViewerAssetsCount; ++i)
        if (name == kViewerAssets[i].name) return {kViewerAssets[i].data, kViewerAssets[i].size};
    throw InternalError("viewer/" + std::string(name) + " is not embedded in this build (pipeline/CMakeLists.txt)");
}

}  // namespace gantryplan
