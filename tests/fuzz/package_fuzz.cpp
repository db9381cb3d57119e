// Avatar packages: the input replaces the manifest of a valid package (written once
// from the generic head), so load_package checks its fields, the mesh part counts
// against them, the texture and the FDP map.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "faceover/model/head.h"
#include "faceover/model/package.h"
#include "fuzz_target.h"

namespace {
// Built once (the generic head takes seconds, more under ASan): in LLVMFuzzerInitialize,
// which libFuzzer does not time, so the first input is not reported as a timeout; the
// replay ctest builds it on its first input.
const std::filesystem::path& package_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("faceover_fuzz_package_" + std::to_string(::getpid()));
    faceover::model::write_package(d, faceover::model::generate_generic_head(), {});
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)package_dir();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path& dir = package_dir();
  {
    std::ofstream out(dir / "manifest.json", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  return faceover::fuzz::expect_only_faceover_errors([&] { (void)faceover::model::load_package(dir); });
}
