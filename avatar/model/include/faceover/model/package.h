// faceover/model/package.h — the avatar package: what `faceover-avatar build` writes
// and what the plugin loads.
//
// A package is a folder:
//   manifest.json   {"format": "faceover-avatar", "version": 1, "name", "units": "metres",
//                    "axes", "mesh": {"file": "head.glb", "parts": [{"name", "vertices",
//                    "triangles"}, ...]}, "texture": {"file": "texture.exr",
//                    "colour_space": <OCIO name>, "uv_origin": "bottom-left"},
//                    "fdp_map": "fdps.json", "skin_regions": null | "regions.json",
//                    "neck_ring": [[x,y,z] x4],
//                    "unwrap": {"y_min", "y_max"}, "puppetry": null | "<file>"}
//   head.glb        glTF 2.0 binary written and read by assimp: one mesh per part in
//                   manifest order, positions (m), normals, one uv set, triangles
//   texture.exr     RGBA half, ZIP, scene-linear (the manifest's colour space)
//   fdps.json       {"format": "faceover-fdp-map", "version": 1, "fdps": {"3.7":
//                    {"part": "skin", "vertex": 1234, "position": [x,y,z]}, ...}}
//                   (7.1 and 11.5 are free points: "part": null, "vertex": -1)
//   regions.json    {"format": "faceover-skin-regions", "version": 1, "vertices": N,
//                    "runs": [["face", 1200], ["upper_lip", 14], ...]}: Head::skin_regions
//                   run-length coded in skin vertex order (absent in older packages)
// "puppetry" is reserved for the puppetry data: the puppetry module writes its file
// into the folder and passes its name as PackageInfo::puppetry_file; the loader keeps
// the name (checking the file exists) and does not read it.
// Every file is written atomically, the manifest last, so a folder with a manifest
// is complete.
//
// Threading: free functions, no shared state. Errors: faceover::Error naming the
// file (and field) at fault.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "faceover/model/head.h"

namespace faceover::model {

struct PackageInfo {
  std::string name = "avatar";
  std::string texture_colour_space = "lin_rec709";  ///< the working space the texture is in
  std::optional<std::string> puppetry_file;         ///< relative to the package folder
};

struct AvatarPackage {
  std::filesystem::path dir;
  PackageInfo info;
  Head head;
};

/// Writes `head` as a package into `dir` (created if needed; existing package
/// files are replaced).
void write_package(const std::filesystem::path& dir, const Head& head, const PackageInfo& info);

/// Where load_package reads a package's files from: the folder on disk (disk()), or
/// bytes held in memory (the fuzz targets, tests/fuzz/package_input.h).
struct PackageFiles {
  /// The bytes of the file at a path under the package folder; nullopt when it cannot be read.
  std::function<std::optional<std::string>(const std::filesystem::path&)> read;
  /// Whether such a file is there (the puppetry file is checked, not read).
  std::function<bool(const std::filesystem::path&)> exists;
  static PackageFiles disk();
};

/// Loads and validates a package: manifest fields, mesh part counts against the
/// manifest, texture, FDP map (all 84 FDPs, vertices in range).
AvatarPackage load_package(const std::filesystem::path& dir);
/// The same checks on files given by `files` (paths are `dir` / the manifest's names;
/// `dir` also names them in errors): load_package(dir) is this with PackageFiles::disk().
AvatarPackage load_package(const std::filesystem::path& dir, const PackageFiles& files);

}  // namespace faceover::model
