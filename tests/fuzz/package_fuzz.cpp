// Avatar packages: the input replaces the manifest of a small valid package held in
// memory (package_input.h), so load_package checks its fields, the mesh part counts
// against them, the texture and the FDP map. Seeds: the small package's own manifest
// (tiny_manifest.json) and a full-size one from faceover-avatar default.
#include "package_input.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)faceover::fuzz::tiny_package_files();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return faceover::fuzz::load_package_with("manifest.json", data, size);
}
