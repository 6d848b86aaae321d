#pragma once
// The plan viewer's files (viewer/: the page template, its script, the vendored three.js and its
// licence), compiled into the binary at build time by cmake/EmbedFiles.cmake so that writing
// plan.html looks nothing up at run time.
#include <cstddef>
#include <string_view>

namespace gantryplan {

struct EmbeddedFile {
    const char* name;  // path under viewer/
    const char* data;
    std::size_t size;
};
extern const EmbeddedFile kViewerAssets[];
extern const std::size_t kViewerAssetsCount;

// The bytes of viewer/<name>; throws InternalError when the build did not embed that file.
std::string_view viewerAsset(std::string_view name);

}  // namespace gantryplan
