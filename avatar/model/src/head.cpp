// Head model helpers: part names, validation, normals.
#include "faceover/model/head.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>

#include <opencv2/core.hpp>

#include "faceover/support/error.h"
#include "faceover/support/parallel.h"

namespace faceover::model {

const char* part_name(Part part) {
  switch (part) {
    case Part::Skin: return "skin";
    case Part::LeftEye: return "left_eye";
    case Part::RightEye: return "right_eye";
    case Part::UpperTeeth: return "upper_teeth";
    case Part::LowerTeeth: return "lower_teeth";
    case Part::Tongue: return "tongue";
    case Part::MouthCavity: return "mouth_cavity";
    case Part::LeftEyeSocket: return "left_eye_socket";
    case Part::RightEyeSocket: return "right_eye_socket";
  }
  return "unknown";
}

Part part_from_name(const std::string& name) {
  for (Part p : {Part::Skin, Part::LeftEye, Part::RightEye, Part::UpperTeeth, Part::LowerTeeth, Part::Tongue,
                 Part::MouthCavity, Part::LeftEyeSocket, Part::RightEyeSocket})
    if (name == part_name(p)) return p;
  throw Error("unknown head part '" + name +
              "' (expected skin, left_eye, right_eye, upper_teeth, lower_teeth, tongue, mouth_cavity, "
              "left_eye_socket or right_eye_socket)");
}

const char* skin_region_name(SkinRegion region) {
  switch (region) {
    case SkinRegion::Face: return "face";
    case SkinRegion::UpperLip: return "upper_lip";
    case SkinRegion::LowerLip: return "lower_lip";
    case SkinRegion::UpperEyelid: return "upper_eyelid";
    case SkinRegion::LowerEyelid: return "lower_eyelid";
  }
  return "?";
}

SkinRegion skin_region_from_name(const std::string& name) {
  for (SkinRegion r : {SkinRegion::Face, SkinRegion::UpperLip, SkinRegion::LowerLip, SkinRegion::UpperEyelid,
                       SkinRegion::LowerEyelid})
    if (name == skin_region_name(r)) return r;
  throw Error("unknown skin region '" + name + "' (expected face, upper_lip, lower_lip, upper_eyelid or lower_eyelid)");
}

std::optional<SkinRegion> opposite(SkinRegion region) {
  switch (region) {
    case SkinRegion::UpperLip: return SkinRegion::LowerLip;
    case SkinRegion::LowerLip: return SkinRegion::UpperLip;
    case SkinRegion::UpperEyelid: return SkinRegion::LowerEyelid;
    case SkinRegion::LowerEyelid: return SkinRegion::UpperEyelid;
    case SkinRegion::Face: return std::nullopt;
  }
  return std::nullopt;
}

const HeadPart* Head::find_part(Part p) const {
  for (const auto& hp : parts)
    if (hp.part == p) return &hp;
  return nullptr;
}

HeadPart* Head::find_part(Part p) {
  return const_cast<HeadPart*>(std::as_const(*this).find_part(p));
}

const HeadPart& Head::part(Part p) const {
  if (const HeadPart* hp = find_part(p)) return *hp;
  throw Error(std::string("head has no part '") + part_name(p) + "'");
}

HeadPart& Head::part(Part p) {
  return const_cast<HeadPart&>(std::as_const(*this).part(p));
}

void Head::refresh_fdp_positions() {
  for (auto& [id, loc] : fdps)
    if (loc.part && loc.vertex >= 0) loc.position = part(*loc.part).mesh.positions.at(static_cast<size_t>(loc.vertex));
}

void Head::validate(const std::string& what) const {
  if (parts.empty() || parts.front().part != Part::Skin) throw Error(what + ": the first part must be the skin");
  for (const auto& hp : parts) {
    hp.mesh.validate(what + ": part " + part_name(hp.part));
    if (hp.mesh.uvs.size() != hp.mesh.positions.size())
      throw Error(what + ": part " + part_name(hp.part) + " has no texture coordinates");
  }
  for (const auto& [id, loc] : fdps) {
    if (!loc.part) continue;
    const auto& m = part(*loc.part).mesh;
    if (loc.vertex < 0 || static_cast<size_t>(loc.vertex) >= m.positions.size())
      throw Error(what + ": FDP " + id + " names vertex " + std::to_string(loc.vertex) + " of part " +
                  part_name(*loc.part) + ", which has " + std::to_string(m.positions.size()) + " vertices");
  }
  if (!skin_regions.empty() && skin_regions.size() != parts.front().mesh.positions.size())
    throw Error(what + ": " + std::to_string(skin_regions.size()) + " skin region labels for " +
                std::to_string(parts.front().mesh.positions.size()) + " skin vertices");
}

std::vector<std::vector<uint32_t>> texture_seam_groups(const render::Mesh& mesh) {
  struct Key {
    int64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    size_t operator()(const Key& k) const { return std::hash<int64_t>()(k.x * 73856093 ^ k.y * 19349663 ^ k.z * 83492791); }
  };
  // Only texture seams: vertices at one position whose uvs all differ. Vertices sharing
  // position AND uv (the upper and lower lip on the open mouth line) stay apart, which
  // also keeps them distinct in mesh files.
  std::unordered_map<Key, std::vector<uint32_t>, Hash> by_position;
  auto key = [](const glm::vec3& p) { return Key{std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6)}; };
  for (size_t i = 0; i < mesh.positions.size(); ++i) by_position[key(mesh.positions[i])].push_back(static_cast<uint32_t>(i));
  std::vector<std::vector<uint32_t>> groups;
  for (auto& [k, members] : by_position) {
    if (members.size() < 2) continue;
    bool seam = true;
    for (size_t a = 0; a < members.size() && seam; ++a)
      for (size_t b = a + 1; b < members.size() && seam; ++b)
        if (!mesh.uvs.empty() && glm::all(glm::equal(mesh.uvs[members[a]], mesh.uvs[members[b]]))) seam = false;
    if (seam) groups.push_back(std::move(members));
  }
  std::sort(groups.begin(), groups.end());  // a deterministic order
  return groups;
}

VertexNormals::VertexNormals(const render::Mesh& mesh, bool weld) {
  if (weld) seam_groups_ = texture_seam_groups(mesh);
  const size_t n = mesh.positions.size(), corners = mesh.indices.size() / 3 * 3;
  corner_offsets_.assign(n + 1, 0);
  for (size_t i = 0; i < corners; ++i) {
    if (mesh.indices[i] >= n) throw Error("normals: index " + std::to_string(i) + " names vertex " +
                                          std::to_string(mesh.indices[i]) + " of " + std::to_string(n));
    ++corner_offsets_[mesh.indices[i] + 1];
  }
  for (size_t v = 0; v < n; ++v) corner_offsets_[v + 1] += corner_offsets_[v];
  // A triangle appears twice in a vertex's list where it names the vertex twice, as
  // it adds its normal twice there.
  corner_triangles_.resize(corners);
  std::vector<uint32_t> fill(corner_offsets_.begin(), corner_offsets_.end() - 1);
  for (size_t i = 0; i < corners; ++i) corner_triangles_[fill[mesh.indices[i]]++] = static_cast<uint32_t>(i / 3);
}

void VertexNormals::only(const std::vector<uint32_t>& vertices) {
  restricted_ = !vertices.empty();
  wanted_.clear();
  wanted_triangles_.clear();
  wanted_groups_.clear();
  if (!restricted_) return;
  const size_t n = corner_offsets_.size() - 1;
  std::vector<uint8_t> want(n, 0);
  for (uint32_t v : vertices) {
    if (v >= n) throw Error("normals: only(): vertex " + std::to_string(v) + " of " + std::to_string(n));
    want[v] = 1;
  }
  // A seam's members share one sum: any member wanted wants them all.
  for (size_t g = 0; g < seam_groups_.size(); ++g)
    if (std::any_of(seam_groups_[g].begin(), seam_groups_[g].end(), [&](uint32_t i) { return want[i] != 0; })) {
      wanted_groups_.push_back(static_cast<uint32_t>(g));
      for (uint32_t i : seam_groups_[g]) want[i] = 1;
    }
  std::vector<uint8_t> tri(corner_triangles_.empty() ? 0 : corner_triangles_.size() / 3, 0);
  for (uint32_t v = 0; v < n; ++v) {
    if (!want[v]) continue;
    wanted_.push_back(v);
    for (uint32_t k = corner_offsets_[v]; k < corner_offsets_[v + 1]; ++k) tri[corner_triangles_[k]] = 1;
  }
  for (uint32_t t = 0; t < tri.size(); ++t)
    if (tri[t]) wanted_triangles_.push_back(t);
}

void VertexNormals::compute(render::Mesh& mesh) {
  const auto& p = mesh.positions;
  const auto& idx = mesh.indices;
  if (p.size() + 1 != corner_offsets_.size() || idx.size() / 3 * 3 != corner_triangles_.size())
    throw Error("normals: the mesh has " + std::to_string(p.size()) + " vertices and " + std::to_string(idx.size() / 3) +
                " triangles, not those these normals were built for");
  const auto n_tri = idx.size() / 3;
  // Every vertex and triangle, or only() the wanted ones: the same sums either way.
  const size_t tris = restricted_ ? wanted_triangles_.size() : n_tri;
  const size_t vertices = restricted_ ? wanted_.size() : p.size();
  const auto triangle = [&](size_t k) { return restricted_ ? wanted_triangles_[k] : static_cast<uint32_t>(k); };
  const auto vertex = [&](size_t k) { return restricted_ ? wanted_[k] : static_cast<uint32_t>(k); };
  face_normals_.resize(n_tri);
  sums_.resize(p.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(tris)), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const uint32_t t = triangle(static_cast<size_t>(k));
      const uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
      face_normals_[t] = glm::cross(p[b] - p[a], p[c] - p[a]);  // area-weighted
    }
  }, parallel_stripes(tris));
  cv::parallel_for_(cv::Range(0, static_cast<int>(vertices)), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const uint32_t v = vertex(static_cast<size_t>(k));
      glm::vec3 sum(0.0f);
      for (uint32_t c = corner_offsets_[v]; c < corner_offsets_[v + 1]; ++c) sum += face_normals_[corner_triangles_[c]];
      sums_[v] = sum;
    }
  }, parallel_stripes(vertices));
  // Vertices duplicated for a uv seam share a normal so the seam does not show in shading.
  const size_t groups = restricted_ ? wanted_groups_.size() : seam_groups_.size();
  for (size_t g = 0; g < groups; ++g) {
    const auto& members = seam_groups_[restricted_ ? wanted_groups_[g] : g];
    glm::vec3 sum(0.0f);
    for (uint32_t i : members) sum += sums_[i];
    for (uint32_t i : members) sums_[i] = sum;
  }
  mesh.normals.resize(p.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(vertices)), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const uint32_t v = vertex(static_cast<size_t>(k));
      const float l = glm::length(sums_[v]);
      mesh.normals[v] = l > 0 ? sums_[v] / l : glm::vec3(0, 0, 1);
    }
  }, parallel_stripes(vertices));
}

void compute_normals(render::Mesh& mesh, bool weld) { VertexNormals(mesh, weld).compute(mesh); }

float cylinder_angle_rad(glm::vec3 p) { return std::atan2(p.x, p.z); }

}  // namespace faceover::model
