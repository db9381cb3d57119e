// The two avatar-package targets (package: the manifest's bytes; mesh: head.glb's) share
// one set-up: a complete one-part package held in memory (a one-triangle skin, a 2x2
// texture, all 84 FDPs on its vertices), one of whose files each input replaces before
// load_package reads the whole package through PackageFiles. Nothing touches the disk
// per input, and the package is small, so a valid input costs microseconds, not the
// generic head's 35,000-vertex mesh and 1k texture (67 and 12 executions/s from disk).
// The disk front end, load_package(dir), is the same code with PackageFiles::disk()
// (tests/avatar/model/package_test.cpp).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "faceover/model/head.h"
#include "faceover/model/package.h"
#include "faceover/mpeg4/fdp.h"
#include "fuzz_target.h"

namespace faceover::fuzz {

inline const std::filesystem::path kPackageDir = "/fuzz/package";

/// The package's files by path under kPackageDir, written once by write_package (so they
/// are exactly what faceover-avatar writes) and read back into memory.
inline const std::map<std::filesystem::path, std::string>& tiny_package_files() {
  static const std::map<std::filesystem::path, std::string> files = [] {
    faceover::model::Head head;
    faceover::model::HeadPart skin;
    skin.part = faceover::model::Part::Skin;
    skin.mesh.positions = {{0.0f, 0.0f, 0.0f}, {0.1f, 0.0f, 0.0f}, {0.0f, 0.1f, 0.0f}};
    skin.mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    skin.mesh.uvs = {{0, 0}, {1, 0}, {0, 1}};
    skin.mesh.indices = {0, 1, 2};
    head.parts.push_back(skin);
    int v = 0;
    for (const auto& row : faceover::mpeg4::fdp_table()) {
      faceover::model::FdpLocation loc;
      loc.part = faceover::model::Part::Skin;
      loc.vertex = v;
      loc.position = skin.mesh.positions[static_cast<size_t>(v)];
      head.fdps[row.id.to_string()] = loc;
      v = (v + 1) % 3;
    }
    head.neck_ring = {glm::vec3(0, -0.1f, 0), glm::vec3(0.1f, -0.1f, 0), glm::vec3(0, -0.1f, 0.1f), glm::vec3(-0.1f, -0.1f, 0)};
    head.y_min = 0.0f;
    head.y_max = 0.1f;
    head.texture = faceover::ImageRGBA(2, 2, 0.5f, 0.4f, 0.3f, 1.0f);
    const auto dir = std::filesystem::temp_directory_path() / ("faceover_fuzz_package_" + std::to_string(::getpid()));
    faceover::model::write_package(dir, head, {});
    std::map<std::filesystem::path, std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::ifstream in(e.path(), std::ios::binary);
      out[kPackageDir / e.path().filename()] = std::string(std::istreambuf_iterator<char>(in), {});
    }
    std::filesystem::remove_all(dir);
    return out;
  }();
  return files;
}

/// Loads the package with the input as `file`: only faceover::Error may come back.
inline int load_package_with(const char* file, const uint8_t* data, size_t size) {
  const auto& base = tiny_package_files();
  const std::filesystem::path replaced = kPackageDir / file;
  const std::string input(reinterpret_cast<const char*>(data), size);
  faceover::model::PackageFiles files;
  files.read = [&](const std::filesystem::path& p) -> std::optional<std::string> {
    if (p == replaced) return input;
    const auto it = base.find(p);
    if (it == base.end()) return std::nullopt;
    return it->second;
  };
  files.exists = [&](const std::filesystem::path& p) { return p == replaced || base.count(p) != 0; };
  return expect_only_faceover_errors([&] { (void)faceover::model::load_package(kPackageDir, files); });
}

}  // namespace faceover::fuzz
