// Avatar packages: write -> load round trip through assimp/OpenEXR, and errors that
// name the file.
#include "faceover/model/package.h"

#include <chrono>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("faceover_pkg_" + name);
  std::filesystem::remove_all(d);
  return d;
}

std::string load_error(const std::filesystem::path& d) {
  try {
    (void)load_package(d);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Package, WriteThenLoadRoundTripsEveryPart) {
  const Head& h = testing::generic_head();
  const auto d = fresh_dir("roundtrip");
  PackageInfo info;
  info.name = "test";
  write_package(d, h, info);
  for (const char* f : {"manifest.json", "head.glb", "texture.exr", "fdps.json"}) EXPECT_TRUE(std::filesystem::exists(d / f)) << f;
  const AvatarPackage p = load_package(d);
  EXPECT_EQ(p.info.name, "test");
  EXPECT_EQ(p.info.texture_colour_space, "lin_rec709");
  EXPECT_FALSE(p.info.puppetry_file.has_value());
  ASSERT_EQ(p.head.parts.size(), h.parts.size());
  for (size_t k = 0; k < h.parts.size(); ++k) {
    const auto& a = h.parts[k].mesh;
    const auto& b = p.head.parts[k].mesh;
    EXPECT_EQ(p.head.parts[k].part, h.parts[k].part);
    ASSERT_EQ(a.positions.size(), b.positions.size()) << part_name(h.parts[k].part);
    EXPECT_EQ(a.indices, b.indices);
    for (size_t v = 0; v < a.positions.size(); ++v) {
      ASSERT_LT(glm::distance(a.positions[v], b.positions[v]), 1e-7f);
      ASSERT_LT(glm::distance(a.uvs[v], b.uvs[v]), 1e-6f);
      ASSERT_LT(glm::distance(a.normals[v], b.normals[v]), 1e-5f);
    }
  }
  ASSERT_EQ(p.head.fdps.size(), 84u);
  for (const auto& [id, loc] : h.fdps) {
    const FdpLocation& l = p.head.fdps.at(id);
    EXPECT_EQ(l.vertex, loc.vertex) << id;
    EXPECT_EQ(l.part, loc.part) << id;
    EXPECT_LT(glm::distance(l.position, loc.position), 1e-6f) << id;
  }
  for (int i = 0; i < 4; ++i) EXPECT_LT(glm::distance(p.head.neck_ring[i], h.neck_ring[i]), 1e-6f);
  ASSERT_EQ(p.head.texture.pixels.size(), h.texture.pixels.size());
  for (size_t i = 0; i < h.texture.pixels.size(); i += 97) EXPECT_NEAR(p.head.texture.pixels[i], h.texture.pixels[i], 2e-3f);
  std::filesystem::remove_all(d);
}

TEST(Package, RoundTripsTheSkinRegionLabels) {
  const Head& h = testing::generic_head();
  const auto d = std::filesystem::temp_directory_path() / "faceover_pkg_regions_test";
  std::filesystem::remove_all(d);
  write_package(d, h, {});
  const AvatarPackage pkg = load_package(d);
  EXPECT_EQ(pkg.head.skin_regions, h.skin_regions);
  // A label file that does not fit the skin is refused, naming it.
  std::ofstream(d / "regions.json") << R"({"format": "faceover-skin-regions", "version": 1, "runs": [["face", 3]]})";
  try {
    (void)load_package(d);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("regions.json"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(d);
}

TEST(Package, KeepsThePuppetryFileName) {
  const auto d = fresh_dir("puppetry");
  PackageInfo info;
  info.puppetry_file = "puppetry.json";
  EXPECT_NO_THROW(write_package(d, testing::generic_head(), info));
  EXPECT_NE(load_error(d).find("puppetry.json"), std::string::npos) << "named but missing";
  std::ofstream(d / "puppetry.json") << "{}";
  EXPECT_EQ(load_package(d).info.puppetry_file, std::optional<std::string>("puppetry.json"));
  std::filesystem::remove_all(d);
}

TEST(Package, ErrorsNameTheFileAtFault) {
  const Head& h = testing::generic_head();
  const auto d = fresh_dir("errors");
  EXPECT_NE(load_error(d).find(d.string()), std::string::npos);
  write_package(d, h, {});
  // A manifest that disagrees with the mesh.
  {
    std::ifstream in(d / "manifest.json");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto pos = text.find("\"vertices\": ");
    text.replace(pos, 12, "\"vertices\": 1");
    std::ofstream(d / "manifest.json") << text;
  }
  std::string e = load_error(d);
  EXPECT_NE(e.find("head.glb"), std::string::npos) << e;
  write_package(d, h, {});
  std::ofstream(d / "fdps.json") << "{\"format\": \"faceover-fdp-map\", \"version\": 1, \"fdps\": {}}";
  e = load_error(d);
  EXPECT_NE(e.find("fdps.json"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  write_package(d, h, {});
  std::ofstream(d / "texture.exr") << "not an exr";
  e = load_error(d);
  EXPECT_NE(e.find("texture.exr"), std::string::npos) << e;
  std::ofstream(d / "manifest.json") << "{";
  e = load_error(d);
  EXPECT_NE(e.find("manifest.json"), std::string::npos) << e;
  std::filesystem::remove_all(d);
}

// Found by the mesh fuzz target (tests/fuzz/crashes/mesh/): assimp trusts the glb
// header's total length, so 0xffffffff made it clear ~4 GiB and run for more than
// 10 s; and a head.glb that is not a glTF binary at all went on to assimp's other
// importers (OBJ, PLY, ...). The header is checked against the file first.
TEST(Package, MeshWhoseGlbHeaderDisagreesWithTheFileIsRefusedNamingIt) {
  const Head& h = testing::generic_head();
  const auto d = fresh_dir("glb_header");
  write_package(d, h, {});
  const auto glb = d / "head.glb";
  std::string bytes;
  {
    std::ifstream in(glb, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), {});
  }
  ASSERT_GT(bytes.size(), 20u);
  auto write = [&](const std::string& b) { std::ofstream(glb, std::ios::binary | std::ios::trunc) << b; };
  std::string huge = bytes;
  huge.replace(8, 4, std::string(4, '\xff'));  // total length 0xffffffff
  write(huge);
  const auto t0 = std::chrono::steady_clock::now();
  std::string e = load_error(d);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_NE(e.find(glb.string()), std::string::npos) << e;
  EXPECT_NE(e.find("length"), std::string::npos) << e;
  std::string chunk = bytes;
  chunk.replace(12, 4, std::string(4, '\xff'));  // the JSON chunk runs past the end
  write(chunk);
  e = load_error(d);
  EXPECT_NE(e.find(glb.string()), std::string::npos) << e;
  EXPECT_NE(e.find("chunk"), std::string::npos) << e;
  write("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");  // an OBJ named head.glb
  e = load_error(d);
  EXPECT_NE(e.find(glb.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not a glTF 2.0 binary"), std::string::npos) << e;
  write(bytes);
  EXPECT_EQ(load_error(d), "");
  std::filesystem::remove_all(d);
}

// Found by the mesh fuzzer: a file with a sound glb header whose JSON chunk held text that
// assimp's Wavefront OBJ reader accepted ("usemtl", "v ..." lines). assimp fell back to
// sniffing every importer it has and read it as OBJ; the package then failed only on the
// part count, or loaded outright where the counts happened to match. Only glTF 2.0's
// reader may see a package's mesh.
TEST(Package, AGlbHeadedFileThatAnotherFormatWouldReadIsRefusedAsGltf) {
  const Head& h = testing::generic_head();
  const auto d = fresh_dir("glb_obj");
  write_package(d, h, {});
  const auto glb = d / "head.glb";
  std::string obj = "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nusemtl skin\nf 1/1/1 2/2/1 3/3/1\n";
  while (obj.size() % 4) obj += ' ';
  auto u32 = [](uint32_t v) { return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)}; };
  const std::string bytes = "glTF" + u32(2) + u32(uint32_t(20 + obj.size())) + u32(uint32_t(obj.size())) + "JSON" + obj;
  std::ofstream(glb, std::ios::binary | std::ios::trunc) << bytes;
  const std::string e = load_error(d);
  EXPECT_NE(e.find(glb.string()), std::string::npos) << e;
  EXPECT_NE(e.find("cannot read the mesh"), std::string::npos) << e;  // not "has 1 meshes"
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace faceover::model
