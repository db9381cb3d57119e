// Where the reference CANDIDE-3.1.6 model lives (never committed; see
// shared/reference/candide3/README.md). Tests that compare against it skip, with a
// message, only when the file is absent: its terms forbid shipping or committing it, so
// it exists only where ../shared sits beside the checkout (as in CI), and there is
// nothing to compare against elsewhere.
#pragma once

#include <filesystem>
#include <string>

inline std::filesystem::path candide_reference_path() {
  return std::filesystem::path(FACEOVER_SOURCE_DIR "/../shared/reference/candide3/candide3_v3.1.6.wfm");
}
