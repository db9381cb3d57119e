// Where the reference CANDIDE-3.1.6 model lives (never committed; see
// shared/reference/candide3/README.md). Tests that compare against it skip, with a
// message, only when the file is absent.
#pragma once

#include <filesystem>
#include <string>

inline std::filesystem::path candide_reference_path() {
  return std::filesystem::path(FACEOVER_SOURCE_DIR "/../shared/reference/candide3/candide3_v3.1.6.wfm");
}
