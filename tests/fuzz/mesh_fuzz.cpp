// Avatar meshes: the input replaces head.glb of a small valid package held in memory
// (package_input.h), whose manifest lists one part ("skin", 3 vertices, 1 triangle: the
// seed, tests/fuzz/corpus/mesh/, written by tests/fuzz/mesh_seed.py), so each run goes
// through load_package's glb header check, assimp's glTF 2.0 reader (from memory) and
// the walk over the meshes, counts, normals, texture coordinates and faces, and, for a
// mesh that matches, on to the texture and the FDP map. (The package target fuzzes the
// manifest; this one the mesh bytes.)
#include "package_input.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)faceover::fuzz::tiny_package_files();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return faceover::fuzz::load_package_with("head.glb", data, size);
}
