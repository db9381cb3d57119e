// Shared fixtures of the model tests: the generic head (generated once per process)
// and a known smooth, left-right symmetric deformation of it.
#pragma once

#include <algorithm>
#include <cmath>

#include "faceover/model/head.h"

namespace faceover::model::testing {

inline const Head& generic_head() {
  static const Head h = [] {
    GenericHeadOptions o;
    o.texture_size_px = 512;
    return generate_generic_head(o);
  }();
  return h;
}

/// A smooth displacement field, odd in x for the x component and even for y and z
/// (so the deformed head is still symmetric, as the mirroring assumes), fading out
/// down the neck. Amplitude up to ~8 mm: a wider jaw, a longer and more prominent
/// nose, a higher crown, a flatter back of the head.
inline glm::vec3 known_field(glm::vec3 p) {
  const float fade = std::clamp((p.y + 0.20f) / 0.07f, 0.0f, 1.0f);
  const float f = fade * fade * (3 - 2 * fade);
  glm::vec3 d;
  d.x = p.x * (0.02f - 0.9f * p.y - 6.0f * p.y * p.y);          // jaw wider, temples narrower
  d.y = 0.06f * p.y + 0.8f * p.x * p.x;                          // longer face, cheeks lifted
  d.z = 0.08f * p.z * (1.0f + 2.0f * p.y) +                      // flatter back of the head
        0.15f * std::max(p.z, 0.0f) * std::exp(-std::pow((p.y + 0.03f) / 0.035f, 2.0f));  // nose/mid-face forward
  return f * d;
}

/// The generic head deformed by known_field: skin vertex by vertex, the rigid parts
/// translated by the field at their centroids; FDPs refreshed.
inline Head deformed_head() {
  Head h = generic_head();
  for (auto& hp : h.parts) {
    if (hp.part == Part::Skin) {
      for (auto& p : hp.mesh.positions) p += known_field(p);
    } else {
      glm::vec3 c(0);
      for (const auto& p : hp.mesh.positions) c += p;
      c /= static_cast<float>(hp.mesh.positions.size());
      const glm::vec3 t = known_field(c);
      for (auto& p : hp.mesh.positions) p += t;
    }
    compute_normals(hp.mesh);
  }
  for (auto& [id, loc] : h.fdps)
    if (!loc.part) loc.position += known_field(loc.position);
  h.refresh_fdp_positions();
  return h;
}

}  // namespace faceover::model::testing
