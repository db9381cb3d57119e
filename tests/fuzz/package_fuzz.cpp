// Avatar packages: the input replaces the manifest of a valid package (written once
// from the generic head), so load_package checks its fields, the mesh part counts
// against them, the texture and the FDP map.
#include "package_input.h"

namespace {
// Built once: in LLVMFuzzerInitialize (see write_generic_package); the replay ctest
// builds it on its first input.
const std::filesystem::path& package_dir() {
  static const std::filesystem::path dir = faceover::fuzz::write_generic_package("package");
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)package_dir();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return faceover::fuzz::load_package_with(package_dir(), "manifest.json", data, size);
}
