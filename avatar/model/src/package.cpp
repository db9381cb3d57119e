// Avatar packages: manifest JSON, glTF 2.0 mesh through assimp, EXR texture, FDP map.
#include "faceover/model/package.h"

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include <assimp/BaseImporter.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "faceover/model/texture.h"
#include "faceover/mpeg4/fdp.h"
#include "faceover/support/atomic_file.h"
#include "faceover/support/read_file.h"
#include "faceover/support/error.h"

namespace faceover::model {
namespace {

constexpr const char* kMesh = "head.glb";
constexpr const char* kTexture = "texture.exr";
constexpr const char* kFdps = "fdps.json";
constexpr const char* kRegions = "regions.json";
constexpr const char* kManifest = "manifest.json";

nlohmann::json vec(glm::vec3 v) { return {v.x, v.y, v.z}; }

glm::vec3 read_vec(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw Error(where + ": must be [x, y, z]");
  return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

// assimp (5.2) trusts a glb header's total and chunk lengths (0xffffffff made it clear
// ~4 GiB), and hands a file that is not glTF to its other importers; so the header is
// checked against the file first (glTF 2.0 spec, "GLB File Format Specification").
void check_glb_header(const std::string& bytes, const std::filesystem::path& p) {
  const uint64_t size = bytes.size();
  const auto* h = reinterpret_cast<const unsigned char*>(bytes.data());
  auto u32 = [&](int at) {
    return static_cast<uint32_t>(h[at]) | static_cast<uint32_t>(h[at + 1]) << 8 | static_cast<uint32_t>(h[at + 2]) << 16 |
           static_cast<uint32_t>(h[at + 3]) << 24;
  };
  if (size < 20 || bytes.compare(0, 4, "glTF") != 0)
    throw Error(p.string() + ": not a glTF 2.0 binary (no \"glTF\" header)");
  if (u32(4) != 2) throw Error(p.string() + ": glTF binary version " + std::to_string(u32(4)) + ", this build reads 2");
  if (u32(8) != size)
    throw Error(p.string() + ": the glTF header's length " + std::to_string(u32(8)) + " is not the file's " +
                std::to_string(size) + " bytes (cut or damaged)");
  if (bytes.compare(16, 4, "JSON") != 0 || u32(12) > size - 20)
    throw Error(p.string() + ": the first glTF chunk is not JSON within the file (damaged)");
}

// A package's mesh is glTF 2.0 and nothing else. Given bytes it cannot place, assimp 5.2
// falls back to asking every importer it has whether the bytes look like its format: the
// fuzzer found glb-headed files that its Wavefront OBJ reader accepted (from a stray
// "usemtl" in the JSON chunk), taking 50-100 ms each and handing back a mesh that was
// never glTF. So every importer but glTF 2.0's is removed before reading; assimp does not
// delete the importers it is told to forget, so they are deleted here.
void keep_only_the_gltf2_importer(Assimp::Importer& importer) {
  std::vector<Assimp::BaseImporter*> others;
  for (size_t i = 0; i < importer.GetImporterCount(); ++i)
    if (std::string_view(importer.GetImporterInfo(i)->mName) != "glTF2 Importer") others.push_back(importer.GetImporter(i));
  if (others.size() + 1 != importer.GetImporterCount())
    throw Error("this assimp has no glTF 2.0 importer (avatar packages need one)");
  for (Assimp::BaseImporter* p : others) {
    importer.UnregisterLoader(p);
    delete p;
  }
}

std::string read_bytes(const PackageFiles& files, const std::filesystem::path& p) {
  std::optional<std::string> bytes = files.read(p);
  if (!bytes) throw Error(p.string() + ": missing or unreadable");
  return std::move(*bytes);
}

nlohmann::json read_json(const PackageFiles& files, const std::filesystem::path& p) {
  const std::string text = read_bytes(files, p);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(p.string() + ": not valid JSON: " + e.what());
  }
}

std::string export_glb(const Head& head) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("avatar");
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial();
  const unsigned n = static_cast<unsigned>(head.parts.size());
  scene->mNumMeshes = n;
  scene->mMeshes = new aiMesh*[n];
  scene->mRootNode->mNumMeshes = n;
  scene->mRootNode->mMeshes = new unsigned[n];
  for (unsigned k = 0; k < n; ++k) {
    const render::Mesh& m = head.parts[k].mesh;
    auto* am = new aiMesh();
    scene->mMeshes[k] = am;
    scene->mRootNode->mMeshes[k] = k;
    am->mName = aiString(part_name(head.parts[k].part));
    am->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    am->mMaterialIndex = 0;
    am->mNumVertices = static_cast<unsigned>(m.positions.size());
    am->mVertices = new aiVector3D[am->mNumVertices];
    am->mNormals = new aiVector3D[am->mNumVertices];
    am->mTextureCoords[0] = new aiVector3D[am->mNumVertices];
    am->mNumUVComponents[0] = 2;
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      am->mVertices[v] = aiVector3D(m.positions[v].x, m.positions[v].y, m.positions[v].z);
      const glm::vec3 nn = m.normals.empty() ? glm::vec3(0, 0, 1) : m.normals[v];
      am->mNormals[v] = aiVector3D(nn.x, nn.y, nn.z);
      am->mTextureCoords[0][v] = aiVector3D(m.uvs[v].x, m.uvs[v].y, 0);
    }
    am->mNumFaces = static_cast<unsigned>(m.indices.size() / 3);
    am->mFaces = new aiFace[am->mNumFaces];
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      am->mFaces[f].mNumIndices = 3;
      am->mFaces[f].mIndices = new unsigned[3]{m.indices[f * 3], m.indices[f * 3 + 1], m.indices[f * 3 + 2]};
    }
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), "glb2");
  if (!blob) throw Error(std::string("assimp could not export glTF 2.0: ") + exporter.GetErrorString());
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace

void write_package(const std::filesystem::path& dir, const Head& head, const PackageInfo& info) {
  head.validate("package " + dir.string());
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create the package folder: " + ec.message());
  write_file_atomic(dir / kMesh, export_glb(head));
  write_exr(dir / kTexture, head.texture, info.texture_colour_space);
  nlohmann::json fd;
  fd["format"] = "faceover-fdp-map";
  fd["version"] = 1;
  nlohmann::json fdps = nlohmann::json::object();
  for (const auto& [id, loc] : head.fdps) {
    nlohmann::json e;
    e["part"] = loc.part ? nlohmann::json(part_name(*loc.part)) : nlohmann::json(nullptr);
    e["vertex"] = loc.vertex;
    e["position"] = vec(loc.position);
    fdps[id] = e;
  }
  fd["fdps"] = fdps;
  write_file_atomic(dir / kFdps, fd.dump(1) + "\n");
  if (!head.skin_regions.empty()) {
    // Run-length: the labels come in long runs along the skin's rows.
    nlohmann::json runs = nlohmann::json::array();
    for (size_t v = 0; v < head.skin_regions.size();) {
      size_t end = v;
      while (end < head.skin_regions.size() && head.skin_regions[end] == head.skin_regions[v]) ++end;
      runs.push_back({skin_region_name(head.skin_regions[v]), end - v});
      v = end;
    }
    nlohmann::json rj;
    rj["format"] = "faceover-skin-regions";
    rj["version"] = 1;
    rj["vertices"] = head.skin_regions.size();
    rj["runs"] = runs;
    write_file_atomic(dir / kRegions, rj.dump() + "\n");
  }
  nlohmann::json m;
  m["format"] = "faceover-avatar";
  m["version"] = 1;
  m["name"] = info.name;
  m["units"] = "metres";
  m["axes"] = "MPEG-4: +x the face's left, +y up, +z out of the face";
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& hp : head.parts)
    parts.push_back({{"name", part_name(hp.part)}, {"vertices", hp.mesh.positions.size()}, {"triangles", hp.mesh.indices.size() / 3}});
  m["mesh"] = {{"file", kMesh}, {"parts", parts}};
  m["texture"] = {{"file", kTexture}, {"colour_space", info.texture_colour_space}, {"uv_origin", "bottom-left"}};
  m["fdp_map"] = kFdps;
  m["skin_regions"] = head.skin_regions.empty() ? nlohmann::json(nullptr) : nlohmann::json(kRegions);
  m["neck_ring"] = nlohmann::json::array();
  for (const auto& p : head.neck_ring) m["neck_ring"].push_back(vec(p));
  m["unwrap"] = {{"y_min", head.y_min}, {"y_max", head.y_max}};
  m["puppetry"] = info.puppetry_file ? nlohmann::json(*info.puppetry_file) : nlohmann::json(nullptr);
  write_file_atomic(dir / kManifest, m.dump(2) + "\n");
}

PackageFiles PackageFiles::disk() {
  PackageFiles f;
  f.read = read_file_bytes;
  f.exists = [](const std::filesystem::path& p) { return std::filesystem::exists(p); };
  return f;
}

AvatarPackage load_package(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw Error(dir.string() + ": not a folder (an avatar package is a folder)");
  return load_package(dir, PackageFiles::disk());
}

AvatarPackage load_package(const std::filesystem::path& dir, const PackageFiles& files) {
  const auto mpath = dir / kManifest;
  const nlohmann::json m = read_json(files, mpath);
  const std::string ms = mpath.string();
  auto field = [&](const nlohmann::json& j, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw Error(ms + ": missing field " + where + key);
    return j[key];
  };
  if (field(m, "format", "") != "faceover-avatar") throw Error(ms + ": format must be \"faceover-avatar\"");
  if (field(m, "version", "") != 1) throw Error(ms + ": unsupported version (this build reads version 1)");
  AvatarPackage pkg;
  pkg.dir = dir;
  pkg.info.name = m.value("name", std::string("avatar"));
  const auto& mesh = field(m, "mesh", "");
  const auto& tex = field(m, "texture", "");
  pkg.info.texture_colour_space = field(tex, "colour_space", "texture.").get<std::string>();
  if (m.contains("puppetry") && m["puppetry"].is_string()) {
    pkg.info.puppetry_file = m["puppetry"].get<std::string>();
    if (!files.exists(dir / *pkg.info.puppetry_file))
      throw Error(ms + ": puppetry names " + *pkg.info.puppetry_file + ", which is not in the package");
  }

  // Mesh.
  const auto mesh_path = dir / field(mesh, "file", "mesh.").get<std::string>();
  const auto& parts = field(mesh, "parts", "mesh.");
  if (!parts.is_array() || parts.empty()) throw Error(ms + ": mesh.parts must be a non-empty array");
  const std::string glb = read_bytes(files, mesh_path);
  check_glb_header(glb, mesh_path);
  Assimp::Importer importer;
  keep_only_the_gltf2_importer(importer);
  // From memory, so assimp opens no other file (a glb is self-contained).
  const aiScene* scene = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  if (!scene) throw Error(mesh_path.string() + ": cannot read the mesh: " + importer.GetErrorString());
  if (scene->mNumMeshes != parts.size())
    throw Error(mesh_path.string() + ": has " + std::to_string(scene->mNumMeshes) + " meshes, the manifest lists " +
                std::to_string(parts.size()) + " parts");
  Head& head = pkg.head;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* am = scene->mMeshes[k];
    const std::string pname = field(parts[k], "name", "mesh.parts[].").get<std::string>();
    HeadPart hp;
    try {
      hp.part = part_from_name(pname);
    } catch (const Error& e) {
      throw Error(ms + ": mesh.parts[" + std::to_string(k) + "]: " + e.what());
    }
    const size_t nv = field(parts[k], "vertices", "mesh.parts[].").get<size_t>();
    const size_t nt = field(parts[k], "triangles", "mesh.parts[].").get<size_t>();
    if (am->mNumVertices != nv || am->mNumFaces != nt)
      throw Error(mesh_path.string() + ": mesh " + std::to_string(k) + " (" + pname + ") has " +
                  std::to_string(am->mNumVertices) + " vertices / " + std::to_string(am->mNumFaces) +
                  " triangles, the manifest says " + std::to_string(nv) + " / " + std::to_string(nt));
    if (!am->HasNormals() || !am->HasTextureCoords(0))
      throw Error(mesh_path.string() + ": mesh " + pname + " lacks normals or texture coordinates");
    render::Mesh& rm = hp.mesh;
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      rm.positions.push_back({am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z});
      rm.normals.push_back({am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z});
      rm.uvs.push_back({am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y});
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      if (am->mFaces[f].mNumIndices != 3) throw Error(mesh_path.string() + ": mesh " + pname + " has a non-triangle face");
      for (int c = 0; c < 3; ++c) rm.indices.push_back(am->mFaces[f].mIndices[c]);
    }
    head.parts.push_back(std::move(hp));
  }
  // Texture.
  const auto tex_path = dir / field(tex, "file", "texture.").get<std::string>();
  head.texture = read_exr_bytes(read_bytes(files, tex_path), tex_path.string());
  // Neck ring and unwrap.
  const auto& ring = field(m, "neck_ring", "");
  if (!ring.is_array() || ring.size() != 4) throw Error(ms + ": neck_ring must hold 4 points");
  for (size_t i = 0; i < 4; ++i) head.neck_ring[i] = read_vec(ring[i], ms + ": neck_ring[" + std::to_string(i) + "]");
  const auto& unwrap = field(m, "unwrap", "");
  head.y_min = field(unwrap, "y_min", "unwrap.").get<float>();
  head.y_max = field(unwrap, "y_max", "unwrap.").get<float>();
  // FDP map.
  const auto fpath = dir / field(m, "fdp_map", "").get<std::string>();
  const nlohmann::json fj = read_json(files, fpath);
  const std::string fs = fpath.string();
  if (!fj.is_object() || fj.value("format", std::string()) != "faceover-fdp-map")
    throw Error(fs + ": format must be \"faceover-fdp-map\"");
  if (!fj.contains("fdps") || !fj["fdps"].is_object()) throw Error(fs + ": missing the \"fdps\" object");
  for (const auto& [id, e] : fj["fdps"].items()) {
    if (!mpeg4::find_fdp(id)) throw Error(fs + ": \"" + id + "\" is not an MPEG-4 FDP id");
    FdpLocation loc;
    if (!e.is_object() || !e.contains("vertex") || !e.contains("position") || !e.contains("part"))
      throw Error(fs + ": FDP " + id + " needs part, vertex and position");
    if (!e["part"].is_null()) loc.part = part_from_name(e["part"].get<std::string>());
    loc.vertex = e["vertex"].get<int32_t>();
    loc.position = read_vec(e["position"], fs + ": FDP " + id + ".position");
    head.fdps[id] = loc;
  }
  for (const auto& row : mpeg4::fdp_table())
    if (!head.fdps.count(row.id.to_string())) throw Error(fs + ": FDP " + row.id.to_string() + " is missing");
  // Skin regions (optional: packages from before the labels have none).
  if (m.contains("skin_regions") && m["skin_regions"].is_string()) {
    const auto rpath = dir / m["skin_regions"].get<std::string>();
    const nlohmann::json rj = read_json(files, rpath);
    const std::string rs = rpath.string();
    if (!rj.is_object() || rj.value("format", std::string()) != "faceover-skin-regions")
      throw Error(rs + ": format must be \"faceover-skin-regions\"");
    if (!rj.contains("runs") || !rj["runs"].is_array()) throw Error(rs + ": missing the \"runs\" array");
    for (const auto& run : rj["runs"]) {
      if (!run.is_array() || run.size() != 2 || !run[0].is_string() || !run[1].is_number_unsigned())
        throw Error(rs + ": each run must be [\"<region>\", <count>]");
      SkinRegion region;
      try {
        region = skin_region_from_name(run[0].get<std::string>());
      } catch (const Error& e) {
        throw Error(rs + ": " + e.what());
      }
      head.skin_regions.insert(head.skin_regions.end(), run[1].get<size_t>(), region);
    }
    if (head.skin_regions.size() != head.part(Part::Skin).mesh.positions.size())
      throw Error(rs + ": labels " + std::to_string(head.skin_regions.size()) + " vertices, the skin has " +
                  std::to_string(head.part(Part::Skin).mesh.positions.size()));
  }
  try {
    head.validate(dir.string());
  } catch (const Error& e) {
    throw Error(fs + ": " + e.what());
  }
  return pkg;
}

}  // namespace faceover::model
