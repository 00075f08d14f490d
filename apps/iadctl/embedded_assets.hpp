#pragma once
// The page of `iadctl serve` (apps/iadctl/web/), embedded in the binary at build time
// (cmake/embed_assets.cmake): the server serves these and nothing from the file system.
#include <cstddef>
#include <string_view>

namespace iadctl {

struct EmbeddedAsset {
  std::string_view name;  ///< the file's name: index.html, app.js, style.css
  std::string_view body;  ///< its bytes
};

extern const EmbeddedAsset kAssets[];
extern const std::size_t kAssetCount;

}  // namespace iadctl
