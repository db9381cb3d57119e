// The two avatar-package targets (package: the manifest's bytes; mesh: head.glb's) share
// one set-up: a package on disk, built once, one of whose files each input replaces
// before load_package reads the whole package back.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "faceover/model/head.h"
#include "faceover/model/package.h"
#include "fuzz_target.h"

namespace faceover::fuzz {

/// A package of the generic head in its own temporary folder (`tag` and the process id
/// name it). Takes seconds, more under ASan: call it from LLVMFuzzerInitialize, which
/// libFuzzer does not time, so the first input is not reported as a timeout.
inline std::filesystem::path write_generic_package(const std::string& tag) {
  auto dir = std::filesystem::temp_directory_path() / ("faceover_fuzz_" + tag + "_" + std::to_string(::getpid()));
  faceover::model::write_package(dir, faceover::model::generate_generic_head(), {});
  return dir;
}

/// Writes the input over `dir/file` and loads the package: only faceover::Error may come back.
inline int load_package_with(const std::filesystem::path& dir, const char* file, const uint8_t* data, size_t size) {
  {
    std::ofstream out(dir / file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  return expect_only_faceover_errors([&] { (void)faceover::model::load_package(dir); });
}

}  // namespace faceover::fuzz
