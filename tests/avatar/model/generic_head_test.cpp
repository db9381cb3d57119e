// The generic head: size, parts, all 84 FDPs, open mouth line, symmetry, unwrap.
#include <cmath>
#include <set>
#include <tuple>
#include <map>

#define GLM_ENABLE_EXPERIMENTAL  // glm::intersectRayTriangle
#include <glm/gtx/intersect.hpp>
#include <gtest/gtest.h>

#include "faceover/model/head.h"
#include "faceover/mpeg4/fdp.h"
#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

TEST(GenericHead, HasSkinOfThousandsOfVerticesAndSeparateRigidParts) {
  const Head& h = testing::generic_head();
  EXPECT_GT(h.part(Part::Skin).mesh.positions.size(), 5000u);
  for (Part p : {Part::LeftEye, Part::RightEye, Part::UpperTeeth, Part::LowerTeeth, Part::Tongue, Part::MouthCavity,
                 Part::LeftEyeSocket, Part::RightEyeSocket})
    EXPECT_GT(h.part(p).mesh.indices.size(), 100u) << part_name(p);
  EXPECT_NO_THROW(h.validate("generic"));
  // Every vertex is used by a triangle (mesh files drop unused ones).
  for (const auto& hp : h.parts) {
    std::vector<bool> used(hp.mesh.positions.size(), false);
    for (uint32_t i : hp.mesh.indices) used[i] = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << part_name(hp.part);
  }
}

TEST(GenericHead, LocatesEveryMpeg4Fdp) {
  const Head& h = testing::generic_head();
  for (const auto& row : mpeg4::fdp_table()) {
    const std::string id = row.id.to_string();
    ASSERT_TRUE(h.fdps.count(id)) << id;
    const FdpLocation& loc = h.fdps.at(id);
    if (loc.part) {
      const auto& P = h.part(*loc.part).mesh.positions;
      ASSERT_GE(loc.vertex, 0) << id;
      EXPECT_EQ(P.at(static_cast<size_t>(loc.vertex)), loc.position) << id;
    } else {
      EXPECT_TRUE(id == "7.1" || id == "11.5") << id << " should be on a surface";
    }
  }
  EXPECT_EQ(h.fdps.size(), 84u);
}

TEST(GenericHead, FdpsAreWhereTheirNamesSay) {
  const Head& h = testing::generic_head();
  auto P = [&](const char* id) { return h.fdps.at(id).position; };
  const auto& skin = h.part(Part::Skin).mesh.positions;
  float max_z = -1, max_y = -1;
  for (const auto& p : skin) {
    max_z = std::max(max_z, p.z);
    max_y = std::max(max_y, p.y);
  }
  EXPECT_NEAR(P("9.3").z, max_z, 0.002f) << "nose tip is the most forward point";
  EXPECT_NEAR(P("11.4").y, max_y, 1e-6f) << "top of skull is the highest point";
  EXPECT_LT(P("2.1").y, P("8.2").y);
  EXPECT_LT(P("8.2").y, P("2.2").y);
  EXPECT_LT(P("2.2").y, P("8.1").y);
  EXPECT_LT(P("8.1").y, P("9.15").y);
  EXPECT_LT(P("9.15").y, P("3.5").y);
  EXPECT_LT(P("3.5").y, P("4.3").y);
  EXPECT_LT(P("4.3").y, P("11.1").y);
  EXPECT_GT(P("3.7").x, P("3.11").x) << "left eye: outer corner further left (+x) than inner";
  EXPECT_GT(P("3.1").y, P("3.3").y);
  EXPECT_LT(P("11.6").z, -0.08f);
  for (const char* ear : {"10.1", "10.3", "10.5", "10.7", "10.9"}) EXPECT_GT(P(ear).x, 0.06f) << ear;
  EXPECT_GT(P("10.1").y, P("10.5").y);
  EXPECT_LT(P("10.3").z, P("10.9").z) << "back of the ear behind its upper contact point";
}

TEST(GenericHead, PairedFdpsAreMirrorImages) {
  const Head& h = testing::generic_head();
  for (const auto& row : mpeg4::fdp_table()) {
    const std::string id = row.id.to_string(), partner = row.partner.to_string();
    const glm::vec3 a = h.fdps.at(id).position, b = h.fdps.at(partner).position;
    EXPECT_NEAR(a.x, -b.x, 1e-5f) << id << " / " << partner;
    EXPECT_NEAR(a.y, b.y, 1e-5f) << id;
    EXPECT_NEAR(a.z, b.z, 1e-5f) << id;
    if (row.side == mpeg4::Side::Left) {
      EXPECT_GT(a.x, 0.0f) << id;
    }
    if (row.side == mpeg4::Side::Right) {
      EXPECT_LT(a.x, 0.0f) << id;
    }
  }
}

TEST(GenericHead, LipsAreNotJoinedAlongTheMouthLine) {
  const Head& h = testing::generic_head();
  const auto& m = h.part(Part::Skin).mesh;
  const FdpLocation upper = h.fdps.at("2.2"), lower = h.fdps.at("2.3");
  EXPECT_NE(upper.vertex, lower.vertex);
  EXPECT_EQ(upper.position, lower.position) << "closed (neutral) but separate";
  // No triangle links the lower lip's mouth-line vertices to anything above the
  // line, nor the upper lip's to anything below it.
  const float y_line = upper.position.y;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = m.indices[t + c];
      for (int d = 0; d < 3; ++d) {
        const glm::vec3 q = m.positions[m.indices[t + d]];
        if (static_cast<int32_t>(v) == lower.vertex) {
          EXPECT_LE(q.y, y_line + 1e-6f);
        }
        if (static_cast<int32_t>(v) == upper.vertex) {
          EXPECT_GE(q.y, y_line - 1e-6f);
        }
      }
    }
  }
}

TEST(GenericHead, SkinRegionsLabelTheLipsAndLidsAndTheirFdps) {
  const Head& h = testing::generic_head();
  const auto& skin = h.part(Part::Skin).mesh.positions;
  ASSERT_EQ(h.skin_regions.size(), skin.size());
  auto region_of = [&](const char* id) { return h.skin_regions[static_cast<size_t>(h.fdps.at(id).vertex)]; };
  for (const char* id : {"2.2", "2.6", "2.7", "8.1", "8.5", "8.6"}) EXPECT_EQ(region_of(id), SkinRegion::UpperLip) << id;
  for (const char* id : {"2.3", "2.8", "2.9", "8.2", "8.7", "8.8", "2.1"}) EXPECT_EQ(region_of(id), SkinRegion::LowerLip) << id;
  for (const char* id : {"3.1", "3.2", "3.13", "3.14"}) EXPECT_EQ(region_of(id), SkinRegion::UpperEyelid) << id;
  for (const char* id : {"3.3", "3.4", "3.9", "3.10"}) EXPECT_EQ(region_of(id), SkinRegion::LowerEyelid) << id;
  for (const char* id : {"2.4", "2.5", "3.7", "3.8", "3.11", "3.12", "9.3"}) EXPECT_EQ(region_of(id), SkinRegion::Face) << id;
  // Every labelled lip vertex is on its own side of the mouth line; lids of their eye's centre line.
  const float mouth_y = h.fdps.at("2.2").position.y;
  size_t wrong_side = 0;
  for (size_t v = 0; v < skin.size(); ++v) {
    const SkinRegion r = h.skin_regions[v];
    if ((r == SkinRegion::UpperLip && skin[v].y < mouth_y - 1e-6f) || (r == SkinRegion::LowerLip && skin[v].y > mouth_y + 1e-6f) ||
        (r == SkinRegion::UpperEyelid && skin[v].y <= 0.0f) || (r == SkinRegion::LowerEyelid && skin[v].y > 0.0f))
      ++wrong_side;
  }
  EXPECT_EQ(wrong_side, 0u);
  EXPECT_EQ(opposite(SkinRegion::UpperLip), SkinRegion::LowerLip);
  EXPECT_FALSE(opposite(SkinRegion::Face));
  EXPECT_EQ(skin_region_from_name(skin_region_name(SkinRegion::LowerEyelid)), SkinRegion::LowerEyelid);
}

// Whether a ray from `from` along `dir` meets a triangle of `m`. It starts a hundredth of
// a millimetre off `from`: the parts' vertices lie on the rows and rings of the meshes'
// own edges (the mouth line, the balls' equators), where a ray along an edge can slip
// between its two triangles.
bool ray_meets(const render::Mesh& m, glm::vec3 from, glm::vec3 dir) {
  from += glm::vec3(1.1e-5f, 1.3e-5f, 0.7e-5f);
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    glm::vec2 bary;
    float distance = 0;
    if (glm::intersectRayTriangle(from, dir, m.positions[m.indices[t]], m.positions[m.indices[t + 1]],
                                  m.positions[m.indices[t + 2]], bary, distance) && distance > 0)
      return true;
  }
  return false;
}

// How many of the part's front faces look at its centroid: a bag seen from inside.
double share_facing_inward(const render::Mesh& m) {
  glm::dvec3 c(0);
  for (const auto& p : m.positions) c += glm::dvec3(p);
  c /= static_cast<double>(m.positions.size());
  size_t inward = 0, n = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3, ++n) {
    const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], d = m.positions[m.indices[t + 2]];
    inward += glm::dot(glm::dvec3(glm::cross(b - a, d - a)), glm::dvec3((a + b + d) / 3.0f) - c) < 0;
  }
  return static_cast<double>(inward) / static_cast<double>(n);
}

TEST(GenericHead, MouthCavityAndTeethSitBehindTheLips) {
  const Head& h = testing::generic_head();
  const float lips_z = std::min(h.fdps.at("8.1").position.z, h.fdps.at("8.2").position.z);
  const float corner_x = h.fdps.at("8.3").position.x;
  const render::Mesh& skin = h.part(Part::Skin).mesh;
  for (Part p : {Part::MouthCavity, Part::UpperTeeth, Part::LowerTeeth, Part::Tongue})
    for (const auto& q : h.part(p).mesh.positions) {
      ASSERT_LT(q.z, lips_z - 0.003f) << part_name(p);
      // Teeth and tongue within the mouth's width.
      if (p != Part::MouthCavity) {
        ASSERT_LT(std::abs(q.x), corner_x + 0.002f) << part_name(p);
      }
    }
  // The cavity is wider than the mouth (a pulled corner seen from the side still ends
  // on it) and inside the head: the skin is in front of every vertex and beside it.
  float cavity_x = 0;
  for (const auto& q : h.part(Part::MouthCavity).mesh.positions) {
    cavity_x = std::max(cavity_x, std::abs(q.x));
    ASSERT_TRUE(ray_meets(skin, q, {0, 0, 1})) << "cavity vertex at " << q.x << " " << q.y << " " << q.z;
    ASSERT_TRUE(ray_meets(skin, q, {q.x >= 0 ? 1.0f : -1.0f, 0, 0})) << "cavity vertex at " << q.x << " " << q.y << " " << q.z;
  }
  EXPECT_GT(cavity_x, corner_x + 0.015f);
  EXPECT_EQ(share_facing_inward(h.part(Part::MouthCavity).mesh), 1.0);
  // The cavity encloses the teeth vertically.
  float cy0 = 1, cy1 = -1, ty0 = 1, ty1 = -1;
  for (const auto& q : h.part(Part::MouthCavity).mesh.positions) cy0 = std::min(cy0, q.y), cy1 = std::max(cy1, q.y);
  for (Part p : {Part::UpperTeeth, Part::LowerTeeth})
    for (const auto& q : h.part(p).mesh.positions) ty0 = std::min(ty0, q.y), ty1 = std::max(ty1, q.y);
  EXPECT_LT(cy0, ty0);
  EXPECT_GT(cy1, ty1);
}

TEST(GenericHead, EyeSocketsAreBagsRoundTheBackOfTheBallsHiddenFromTheFront) {
  const Head& h = testing::generic_head();
  const render::Mesh& skin = h.part(Part::Skin).mesh;
  for (auto [socket, ball, corner_a, corner_b] : {std::tuple{Part::LeftEyeSocket, Part::LeftEye, "3.7", "3.11"},
                                                  std::tuple{Part::RightEyeSocket, Part::RightEye, "3.8", "3.12"}}) {
    const render::Mesh& m = h.part(socket).mesh;
    EXPECT_EQ(share_facing_inward(m), 1.0) << part_name(socket);
    // Wider than the lid opening, corner to corner.
    float x0 = 1, x1 = -1;
    for (const auto& q : m.positions) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
    const float a = h.fdps.at(corner_a).position.x, b = h.fdps.at(corner_b).position.x;
    EXPECT_LT(x0, std::min(a, b) - 0.002f) << part_name(socket);
    EXPECT_GT(x1, std::max(a, b) + 0.002f) << part_name(socket);
    // Seen from the front every vertex is behind the skin or the eyeball, or in the lid
    // opening on the bag's near wall, which faces away and is culled: the socket never
    // shows outside the opening.
    render::Mesh in_front = skin;
    const render::Mesh& eye = h.part(ball).mesh;
    const uint32_t base = static_cast<uint32_t>(in_front.positions.size());
    in_front.positions.insert(in_front.positions.end(), eye.positions.begin(), eye.positions.end());
    for (uint32_t i : eye.indices) in_front.indices.push_back(base + i);
    size_t through_opening = 0;
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const glm::vec3 q = m.positions[v];
      if (ray_meets(in_front, q, {0, 0, 1})) continue;
      ++through_opening;
      EXPECT_LT(m.normals[v].z, 0.0f) << part_name(socket) << " vertex at " << q.x << " " << q.y << " " << q.z;
      EXPECT_LT(std::abs(q.x - 0.5f * (a + b)), 0.5f * std::abs(a - b)) << part_name(socket) << " vertex at " << q.x;
    }
    EXPECT_LT(through_opening, m.positions.size() / 4) << part_name(socket);
  }
}

TEST(GenericHead, TheLidsHaveMarginsFromTheRimToInsideTheBall) {
  const Head& h = testing::generic_head();
  const render::Mesh& skin = h.part(Part::Skin).mesh;
  // The openings' border edges (edges of one triangle) on the lids lie inside the balls:
  // from any side the gap between lid and ball is closed.
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (size_t t = 0; t + 2 < skin.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = skin.indices[t + static_cast<size_t>(e)], b = skin.indices[t + static_cast<size_t>((e + 1) % 3)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  const glm::vec3 centre[2] = {h.fdps.at("3.5").position, h.fdps.at("3.6").position};
  size_t border = 0;
  for (const auto& [ab, n] : uses) {
    if (n != 1) continue;
    for (uint32_t v : {ab.first, ab.second}) {
      const glm::vec3 p = skin.positions[v];
      if (std::abs(std::abs(p.x) - std::abs(centre[0].x)) > 0.02f || std::abs(p.y) > 0.015f || p.z < 0.04f) continue;
      const glm::vec3 c = p.x > 0 ? centre[0] - glm::vec3(0, 0, 0.0122f) : centre[1] - glm::vec3(0, 0, 0.0122f);
      EXPECT_LT(glm::distance(p, c), 0.0122f) << "border vertex " << v << " at " << p.x << " " << p.y << " " << p.z;
      ++border;
    }
  }
  EXPECT_GT(border, 40u);
}

TEST(GenericHead, HeadIsUnwrappedCylindricallyAboutY) {
  const Head& h = testing::generic_head();
  const auto& m = h.part(Part::Skin).mesh;
  int checked = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec2 uv = m.uvs[v];
    ASSERT_GE(uv.x, 0.0f);
    ASSERT_LE(uv.x, 1.0f);
    ASSERT_GE(uv.y, 0.0f);
    ASSERT_LE(uv.y, 1.0f);
    if (uv.y >= kHeadV1 || uv.x <= 0.0f || uv.x >= 1.0f) continue;  // islands, seam
    if (m.positions[v].y > 0.035f) continue;  // the dome, whose axis follows the crown back
    const glm::vec3 p = m.positions[v];
    if (std::hypot(p.x, p.z) < 1e-4f) continue;  // the pole
    // The lid rims are snapped onto the lid ellipse after the unwrap (so the lid
    // triangles cannot fold over in uv); skip the eye openings.
    const glm::vec3 le = h.fdps.at("3.5").position, re = h.fdps.at("3.6").position;
    if (std::hypot(p.x - le.x, p.y - le.y) < 0.022f || std::hypot(p.x - re.x, p.y - re.y) < 0.022f) continue;
    const float u = 0.5f + std::atan2(p.x, p.z) / (2.0f * 3.14159265f);
    const float vv = kHeadV0 + (kHeadV1 - kHeadV0) * (p.y - h.y_min) / (h.y_max - h.y_min);
    EXPECT_NEAR(uv.x, u, 1e-4f);
    EXPECT_NEAR(uv.y, vv, 1e-4f);
    ++checked;
  }
  EXPECT_GT(checked, 5000);
  // The texture is opaque everywhere and not a flat colour.
  float lo = 1e9f, hi = -1e9f;
  for (size_t i = 0; i < h.texture.pixels.size(); i += 4) {
    EXPECT_FLOAT_EQ(h.texture.pixels[i + 3], 1.0f);
    lo = std::min(lo, h.texture.pixels[i]);
    hi = std::max(hi, h.texture.pixels[i]);
  }
  EXPECT_GT(hi - lo, 0.3f);
}

TEST(GenericHead, SkinUnwrapHasNoOverlappingTriangles) {
  // Draw the skin in texture space, each triangle adding 1: any texel covered twice
  // would get two photo samples (and fold the texture).
  const auto& skin = testing::generic_head().part(Part::Skin).mesh;
  render::Mesh flat;
  for (const auto& uv : skin.uvs) flat.positions.push_back({uv.x, uv.y, 0.0f});
  flat.indices = skin.indices;
  flat.colours.assign(flat.positions.size(), glm::vec4(1.0f));
  render::Renderer r(512, 512);
  render::DrawItem it;
  it.mesh = &flat;
  it.shading = render::Shading::Unlit;
  it.blend = render::Blend::Additive;
  it.depth_test = false;
  const ImageRGBA cover = r.render({it}, render::Camera::plane(0, 1, 0, 1));
  int covered = 0, twice = 0;
  for (size_t i = 3; i < cover.pixels.size(); i += 4) {
    covered += cover.pixels[i] > 0.5f;
    twice += cover.pixels[i] > 1.5f;
  }
  EXPECT_GT(covered, 512 * 512 * 7 / 10);
  EXPECT_EQ(twice, 0);
}

TEST(GenericHead, IsDeterministicAndRejectsBadOptions) {
  GenericHeadOptions o;
  o.texture_size_px = 64;
  const Head a = generate_generic_head(o), b = generate_generic_head(o);
  EXPECT_EQ(a.part(Part::Skin).mesh.positions, b.part(Part::Skin).mesh.positions);
  o.columns = 63;
  EXPECT_THROW(generate_generic_head(o), Error);
}

}  // namespace
}  // namespace faceover::model
