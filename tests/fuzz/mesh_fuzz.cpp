// Avatar meshes: the input replaces head.glb of a small valid package, whose manifest
// lists one part ("skin", 3 vertices, 1 triangle: the seed, tests/fuzz/corpus/mesh/,
// written by tests/fuzz/mesh_seed.py) and a 2x2 texture, so each run goes through
// assimp's glTF 2.0 reader and load_package's walk over the meshes, counts, normals,
// texture coordinates and faces, and, for a mesh that matches, on to the texture and
// the FDP map. (The package target fuzzes the manifest; this one the mesh bytes.)
#include <nlohmann/json.hpp>

#include "faceover/model/texture.h"
#include "package_input.h"

namespace {
// Built once (the generic head takes seconds, more under ASan): in LLVMFuzzerInitialize,
// which libFuzzer does not time, so the first input is not reported as a timeout; the
// replay ctest builds it on its first input.
const std::filesystem::path& package_dir() {
  static const std::filesystem::path dir = [] {
    auto d = faceover::fuzz::write_generic_package("mesh");
    faceover::model::write_exr(d / "tiny.exr", faceover::ImageRGBA(2, 2, 0.5f, 0.4f, 0.3f, 1.0f), "lin_rec709");
    nlohmann::json m;
    {
      std::ifstream in(d / "manifest.json");
      in >> m;
    }
    m["mesh"]["parts"] = nlohmann::json::array({{{"name", "skin"}, {"vertices", 3}, {"triangles", 1}}});
    m["texture"]["file"] = "tiny.exr";
    m["skin_regions"] = nullptr;
    m["puppetry"] = nullptr;
    std::ofstream(d / "manifest.json", std::ios::trunc) << m.dump(2) << "\n";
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
  return faceover::fuzz::load_package_with(package_dir(), "head.glb", data, size);
}
