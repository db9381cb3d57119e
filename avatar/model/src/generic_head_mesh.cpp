// The generic head's mesh: the skin lathe with its relief, eye openings, open mouth line
// and crown, the ear shells, eyeballs, teeth, tongue and mouth cavity, and the skin's
// region labels. docs/modelling.md "The generic head" describes the construction.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "faceover/support/error.h"
#include "generic_head_parts.h"

namespace faceover::model::generic {
namespace {


// A flat-topped bump in x: ~1 for |x| < w, falling fast beyond.
float plateau(float x, float w) { return std::exp(-std::pow(std::abs(x) / w, 4.0f)); }

// Cross-sections below the cranium dome, bottom to top: half-width, front and back
// extent from the axis, and the superellipse exponent of the front half (below 2 the
// front narrows to a V: the jaw seen from below).
const Section kSections[] = {
    {-0.250f, 0.058f, 0.046f, 0.066f, 2.0f},  // base of the neck
    {-0.200f, 0.053f, 0.041f, 0.060f, 2.0f},
    {-0.160f, 0.050f, 0.039f, 0.057f, 2.0f},
    {-0.135f, 0.048f, 0.040f, 0.057f, 2.0f},  // throat
    {-0.124f, 0.052f, 0.056f, 0.059f, 1.7f},  // under the chin
    {-0.114f, 0.056f, 0.076f, 0.062f, 1.6f},  // chin
    {-0.095f, 0.062f, 0.084f, 0.068f, 1.75f}, // jaw angle height
    {-0.070f, 0.066f, 0.086f, 0.080f, 2.0f},  // mouth
    {-0.045f, 0.070f, 0.086f, 0.090f, 2.2f},
    {-0.020f, 0.073f, 0.085f, 0.097f, 2.4f},  // cheekbones
    {0.000f, 0.075f, 0.086f, 0.101f, 2.5f},   // eyes
    {0.035f, 0.075f, 0.089f, 0.103f, 2.5f},   // forehead: start of the dome
};

// The lathe: a point of cross-section `s` at parameter angle theta (0 = front).
glm::vec3 lathe(const Section& s, float theta, float dome_scale_x = 1, float dome_scale_zf = 1, float dome_scale_zb = 1) {
  const float sn = std::sin(theta), cs = std::cos(theta);
  const float pf = s.p_front, pb = 2.2f;
  const float p = cs >= 0 ? pf : pb;
  auto sp = [](float v, float e) { return std::copysign(std::pow(std::abs(v), 2.0f / e), v); };
  const float x = s.rx * dome_scale_x * sp(sn, cs >= 0 ? pf : pb);
  const float z = (cs >= 0 ? s.zf * dome_scale_zf : s.zb * dome_scale_zb) * sp(cs, p);
  return {x, s.y, z};
}

// The facial relief, added along z on the front of the head.
float relief(float x, float y) {
  const float ax = std::abs(x);
  float d = 0;
  // Brow ridge and forehead.
  d += 0.0045f * gauss(y - 0.019f, 0.006f) * plateau(x, 0.05f);
  d += 0.003f * gauss(y - 0.05f, 0.02f) * plateau(x, 0.04f);
  // Eye sockets, deepest towards the nose.
  d -= 0.010f * gauss2(ax, y, 0.030f, 0.001f, 0.016f, 0.011f);
  // Temples.
  d -= 0.004f * gauss2(ax, y, 0.064f, 0.015f, 0.010f, 0.018f);
  // Cheekbones and the hollows under them.
  d += 0.005f * gauss2(ax, y, 0.047f, -0.020f, 0.013f, 0.011f);
  d -= 0.0025f * gauss2(ax, y, 0.050f, -0.060f, 0.012f, 0.014f);
  // Nose: a ridge from the nasion to the tip, then under to the columella.
  if (y < 0.03f && y > -0.05f) {
    float h, sx;
    if (y >= -0.027f) {
      const float t = std::clamp((0.012f - y) / 0.039f, 0.0f, 1.0f);
      h = 0.005f + 0.0230f * std::pow(t, 1.25f);
      sx = 0.0050f + 0.0032f * t;
      if (y > 0.012f) h *= gauss(y - 0.012f, 0.006f);
    } else {
      const float t = std::clamp((y + 0.027f) / -0.018f, 0.0f, 1.0f);
      h = 0.0280f * std::pow(std::max(0.0f, std::cos(t * kPi / 2)), 0.7f);
      sx = 0.009f + 0.002f * t;
    }
    d += h * gauss(x, sx);
    // Alae (nostril wings) and the crease behind them.
    d += 0.0075f * gauss2(ax, y, 0.0135f, -0.037f, 0.0055f, 0.0050f);
    d -= 0.0015f * gauss2(ax, y, 0.0205f, -0.034f, 0.0018f, 0.0060f);
  }
  // Philtrum, lips with a groove at the mouth line, mentolabial sulcus, chin.
  d += 0.003f * gauss2(x, y, 0.0f, -0.049f, 0.010f, 0.005f);
  d += 0.0042f * gauss(y + 0.0565f, 0.0042f) * plateau(x, 0.022f);
  d += 0.0040f * gauss(y + 0.0685f, 0.0050f) * plateau(x, 0.020f);
  d -= 0.0018f * gauss(y - kMouthY, 0.0012f) * plateau(x, kMouthHalfW);
  d -= 0.0025f * gauss2(ax, y, kMouthHalfW + 0.004f, kMouthY, 0.003f, 0.004f);  // mouth corners
  d -= 0.0025f * gauss(y + 0.081f, 0.004f) * plateau(x, 0.018f);
  d += 0.0075f * gauss2(x, y, 0.0f, -0.101f, 0.016f, 0.009f);
  return d;
}

void add_tri(render::Mesh& m, uint32_t a, uint32_t b, uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// Flips every triangle if the mesh's normals point, on average, against `outward(p)`.
void orient(render::Mesh& m, const std::function<glm::vec3(glm::vec3)>& outward, size_t first_index = 0) {
  double score = 0;
  for (size_t t = first_index; t + 2 < m.indices.size(); t += 3) {
    const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    score += glm::dot(glm::cross(b - a, c - a), outward((a + b + c) / 3.0f));
  }
  if (score < 0)
    for (size_t t = first_index; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
}

// The lids' margins: the lid is a single sheet 1.2 mm off the ball, with its rim 1 mm
// off it, so a view from above or below (or across, at the corners, where the opening is
// wider than the ball) saw under the rim into the hollow head. Each rim edge gets a
// strip back to a ring just inside the ball, continuing the skin's surface: the lid's
// thickness, facing the ball, which closes the gap between rim and ball from any view.
// Its vertices are skin vertices (labelled and weighted as the lid they border), with
// their rim vertex's texture coordinates (SkinBuild::margin_of).
void add_lid_margins(SkinBuild& skin, float eye_z) {
  render::Mesh& mesh = skin.mesh;
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = mesh.indices[t + static_cast<size_t>(e)], b = mesh.indices[t + static_cast<size_t>((e + 1) % 3)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::map<uint32_t, uint32_t> margin;  // rim vertex -> its margin vertex
  auto margin_vertex = [&](uint32_t rim) {
    auto [it, fresh] = margin.try_emplace(rim, static_cast<uint32_t>(mesh.positions.size()));
    if (fresh) {
      const glm::vec3 p = mesh.positions[rim];
      const glm::vec3 centre(p.x >= 0 ? kEyeX : -kEyeX, kEyeY, eye_z);
      mesh.positions.push_back(centre + (kEyeR - kLidMarginInside) * glm::normalize(p - centre));
      skin.unwrap.push_back(skin.unwrap[rim]);
      skin.is_rim.push_back(0);
      skin.margin_of.emplace_back(it->second, rim);
    }
    return it->second;
  };
  const size_t kept = mesh.indices.size();
  for (size_t t = 0; t + 2 < kept; t += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = mesh.indices[t + static_cast<size_t>(e)], b = mesh.indices[t + static_cast<size_t>((e + 1) % 3)];
      if (!skin.is_rim[a] || !skin.is_rim[b] || uses.at({std::min(a, b), std::max(a, b)}) != 1) continue;
      // The neighbour across a -> b runs b -> a: the strip keeps the skin's winding.
      const uint32_t ma = margin_vertex(a), mb = margin_vertex(b);
      add_tri(mesh, b, a, ma);
      add_tri(mesh, b, ma, mb);
    }
  if (margin.empty()) throw Error("generic head: the eye openings have no rim edges");
}

}  // namespace

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}
float gauss(float d, float s) { return std::exp(-0.5f * d * d / (s * s)); }
float gauss2(float x, float y, float cx, float cy, float sx, float sy) { return gauss(x - cx, sx) * gauss(y - cy, sy); }
Section section_at(float y) {
  const int n = static_cast<int>(std::size(kSections));
  if (y <= kSections[0].y) return kSections[0];
  if (y >= kSections[n - 1].y) return kSections[n - 1];
  int i = 0;
  while (kSections[i + 1].y < y) ++i;
  // Catmull-Rom through the keyframes (clamped ends) keeps the profile smooth.
  auto at = [&](int k) { return kSections[std::clamp(k, 0, n - 1)]; };
  const Section p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
  const float t = (y - p1.y) / (p2.y - p1.y);
  auto cr = [t](float a, float b, float c, float d) {
    return 0.5f * ((2 * b) + (-a + c) * t + (2 * a - 5 * b + 4 * c - d) * t * t + (-a + 3 * b - 3 * c + d) * t * t * t);
  };
  return {y, cr(p0.rx, p1.rx, p2.rx, p3.rx), cr(p0.zf, p1.zf, p2.zf, p3.zf), cr(p0.zb, p1.zb, p2.zb, p3.zb),
          cr(p0.p_front, p1.p_front, p2.p_front, p3.p_front)};
}

float eye_rho(float x, float y) {
  const float dx = (std::abs(x) - kEyeX) / kEyeA;
  const float dy = (y - kEyeY) / (y > kEyeY ? kEyeBUp : kEyeBDown);
  return std::sqrt(dx * dx + dy * dy);
}

float eye_centre_z() {
  // The eyeball sits so its front is a few millimetres behind the brow-level surface.
  const Section s = section_at(kEyeY);
  float lo = 0, hi = kPi / 2;
  for (int i = 0; i < 40; ++i) {
    const float mid = 0.5f * (lo + hi);
    (lathe(s, mid).x < kEyeX ? lo : hi) = mid;
  }
  return lathe(s, lo).z - 0.0035f - kEyeR;
}

SkinBuild build_skin(int cols) {
  SkinBuild skin;
  skin.cols = cols;
  render::Mesh& mesh = skin.mesh;
  // Rows: coarse down the neck, 2 mm over the face (hitting the mouth line exactly),
  // then the dome by angle.
  std::vector<float> ys;
  for (float y = kYBottom; y < -0.135f; y += 0.006f) ys.push_back(y);
  const float fine = 0.002f;
  const int below = static_cast<int>(std::floor((kMouthY + 0.135f) / fine));
  for (int k = -below; kMouthY + k * fine < kYDome - 1e-6f; ++k) ys.push_back(kMouthY + k * fine);
  const int dome_rows = 34;
  std::vector<float> dome_t;
  for (int k = 0; k < dome_rows; ++k) dome_t.push_back(static_cast<float>(k) / dome_rows * (kPi / 2));
  const int first_dome = static_cast<int>(ys.size());
  for (float t : dome_t) ys.push_back(kYDome + kDomeH * std::sin(t));
  for (size_t r = 0; r < ys.size(); ++r)
    if (std::abs(ys[r] - kMouthY) < 1e-6f) skin.mouth_row = static_cast<int>(r);
  if (skin.mouth_row < 0) throw Error("generic head: no row on the mouth line");

  const float eye_z = eye_centre_z();
  const int rows = static_cast<int>(ys.size());
  skin.grid.assign(rows, std::vector<uint32_t>(cols + 1));
  skin.row_z_shift.assign(rows, 0.0f);
  for (int r = 0; r < rows; ++r) {
    Section s = section_at(std::min(ys[r], kYDome));
    float sx = 1, szf = 1, szb = 1, zshift = 0;
    if (r >= first_dome) {
      const float t = dome_t[r - first_dome];
      s.y = ys[r];
      sx = std::pow(std::cos(t), 0.55f);
      szf = std::pow(std::cos(t), 0.75f);
      szb = std::pow(std::cos(t), 0.62f);
      zshift = -0.012f * std::sin(t);  // the crown is behind the forehead
      skin.row_z_shift[r] = zshift;
    }
    for (int j = 0; j <= cols; ++j) {
      const int jj = j == cols ? 0 : j;
      const float theta = -kPi + 2 * kPi * static_cast<float>(jj) / cols;
      glm::vec3 p = lathe(s, theta, sx, szf, szb);
      p.z += zshift;
      const float front = smoothstep(0.2f, 0.6f, std::cos(theta));
      p.z += front * relief(p.x, p.y);
      // Eyelids: near the opening the skin follows the eyeball.
      const float rho = eye_rho(p.x, p.y);
      if (std::cos(theta) > 0.5f && rho < 1.9f) {
        const float rr = std::hypot(std::abs(p.x) - kEyeX, p.y - kEyeY);
        const float zb = eye_z + std::sqrt(std::max(kEyeR * kEyeR - rr * rr, 0.0f)) + 0.0012f;
        const float w = smoothstep(1.0f, 1.9f, rho);
        p.z = w * p.z + (1 - w) * std::max(zb, p.z - 0.012f);
        // Where the blend leaves the skin behind the eyeball's front (under the lower
        // lid, where the cheek's own surface is inside the ball) the ball showed
        // through as specks: the skin stays over the ball, with the same clearance.
        if (rr < kEyeR) p.z = std::max(p.z, zb);
      }
      skin.grid[r][j] = static_cast<uint32_t>(mesh.positions.size());
      mesh.positions.push_back(p);
    }
  }
  // The crown: one vertex per column at the same point, so each column's triangle
  // has its own place in the unwrap (a single pole vertex would fold the fan over).
  for (int j = 0; j < cols; ++j) {
    skin.poles.push_back(static_cast<uint32_t>(mesh.positions.size()));
    mesh.positions.push_back({0.0f, kYDome + kDomeH, -0.012f});
  }
  skin.pole = skin.poles[static_cast<size_t>(cols / 2)];

  // The lower lip's own copy of the mouth-line vertices between the corners.
  const int mouth_row = skin.mouth_row;
  for (int j = 0; j < cols; ++j) {
    const glm::vec3 p = mesh.positions[skin.grid[mouth_row][j]];
    if (p.z > 0 && std::abs(p.x) < kMouthHalfW) {
      skin.lower_lip[j] = static_cast<uint32_t>(mesh.positions.size());
      mesh.positions.push_back(p);
    }
  }
  if (skin.lower_lip.size() < 5) throw Error("generic head: mouth too narrow for the grid");
  skin.mouth_right_corner_col = skin.lower_lip.begin()->first - 1;
  skin.mouth_left_corner_col = skin.lower_lip.rbegin()->first + 1;

  // Quads, skipping the eye openings; quads below the mouth line use the lower lip.
  std::vector<uint8_t> used(mesh.positions.size(), 0), touches_hole(mesh.positions.size(), 0);
  for (int r = 0; r + 1 < rows; ++r)
    for (int j = 0; j < cols; ++j) {
      uint32_t a = skin.grid[r][j], bb = skin.grid[r][j + 1], c = skin.grid[r + 1][j + 1], d = skin.grid[r + 1][j];
      if (r + 1 == mouth_row) {
        if (skin.lower_lip.count(j)) d = skin.lower_lip[j];
        if (skin.lower_lip.count(j + 1)) c = skin.lower_lip[j + 1];
      }
      const glm::vec3 ctr = (mesh.positions[a] + mesh.positions[bb] + mesh.positions[c] + mesh.positions[d]) / 4.0f;
      if (ctr.z > 0.03f && eye_rho(ctr.x, ctr.y) < 1.0f) {
        for (uint32_t v : {a, bb, c, d}) touches_hole[v] = 1;
        continue;
      }
      add_tri(mesh, a, bb, c);
      add_tri(mesh, a, c, d);
      for (uint32_t v : {a, bb, c, d}) used[v] = 1;
    }
  for (int j = 0; j < cols; ++j) add_tri(mesh, skin.grid[rows - 1][j], skin.grid[rows - 1][j + 1], skin.poles[static_cast<size_t>(j)]);
  // Snap the vertices on the edge of each opening onto the lid ellipse. The unwrap
  // keeps their grid positions so the lid triangles cannot fold over in uv.
  skin.unwrap = mesh.positions;
  skin.is_rim.assign(mesh.positions.size(), 0);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!(used[v] && touches_hole[v])) continue;
    glm::vec3& p = mesh.positions[v];
    const float sgn = p.x >= 0 ? 1.0f : -1.0f;
    const float rho = eye_rho(p.x, p.y);
    if (rho <= 1e-4f) continue;
    const float dx = (std::abs(p.x) - kEyeX) / rho, dy = (p.y - kEyeY) / rho;
    p.x = sgn * (kEyeX + dx);
    p.y = kEyeY + dy;
    const float rr = std::hypot(dx, dy);
    p.z = eye_z + std::sqrt(std::max(kEyeR * kEyeR - rr * rr, 0.0f)) + 0.0010f;
    skin.is_rim[v] = 1;
  }
  add_lid_margins(skin, eye_z);
  skin.is_face_grid.assign(mesh.positions.size(), 1);
  orient(mesh, [](glm::vec3 p) { return glm::vec3(p.x, p.y > 0.03f ? p.y - 0.03f : 0.0f, p.z + 0.005f); });
  return skin;
}

// An ear: a thin shell (outer face with concha and helix rim, inner face toward the
// head) whose front edge is sunk into the side of the head.
void add_ear(SkinBuild& skin, bool left) {
  render::Mesh& mesh = skin.mesh;
  constexpr int rings = 10, segs = 36;
  const float tilt = 0.26f, flare = 0.50f;  // back tilt, rotation out from the head (rad)
  const glm::vec3 up = glm::normalize(glm::vec3(0, std::cos(tilt), -std::sin(tilt)));
  glm::vec3 fwd = glm::vec3(std::sin(flare), 0, std::cos(flare));  // right ear: +x is into the head
  fwd = glm::normalize(fwd - glm::dot(fwd, up) * up);
  const glm::vec3 out = glm::normalize(glm::cross(fwd, up));  // outward (-x) for the right ear
  const glm::vec3 base(-0.0772f, -0.014f, -0.016f);
  const size_t first_vertex = mesh.positions.size();
  const size_t first_index = mesh.indices.size();
  auto outline = [](float phi, float rho) {
    const float s = std::sin(phi), c = std::cos(phi);
    const float a = (0.0135f + 0.0050f * smoothstep(-0.4f, 0.4f, s)) * c;  // narrower lobe
    const float bb = (s > 0 ? 0.0345f : 0.0295f) * s;
    return glm::vec2(a * rho - 0.001f * (1 - rho), bb * rho);
  };
  auto height_front = [](float phi, float rho) {
    const float front = std::max(0.0f, std::cos(phi));
    float h = -0.0065f * (1 - rho * rho) * (1 - 0.5f * front);   // concha bowl
    h += 0.0042f * gauss(rho - 0.86f, 0.07f) * (1 - 0.8f * front);  // helix rim
    h += 0.0030f * gauss(rho - 0.55f, 0.08f) * std::max(0.0f, -std::cos(phi - 0.6f));  // antihelix
    return h;
  };
  auto height_back = [](float, float rho) { return -0.0035f - 0.004f * std::sqrt(std::max(0.0f, 1 - rho * rho)); };
  std::vector<std::vector<uint32_t>> front(rings + 1, std::vector<uint32_t>(segs)), back = front;
  auto ring_rho = [](int k) { return k == 0 ? 0.06f : static_cast<float>(k) / rings; };
  // The centres of the two shells (fans close the innermost rings).
  const uint32_t front_c = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.push_back(base + outline(0, 0).x * fwd + height_front(0, 0) * out);
  const uint32_t back_c = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.push_back(base + outline(0, 0).x * fwd + height_back(0, 0) * out);
  for (int k = 0; k <= rings; ++k)
    for (int s = 0; s < segs; ++s) {
      const float phi = 2 * kPi * s / segs, rho = ring_rho(k);
      const glm::vec2 ab = outline(phi, rho);
      const glm::vec3 p0 = base + ab.x * fwd + ab.y * up;
      front[k][s] = static_cast<uint32_t>(mesh.positions.size());
      mesh.positions.push_back(p0 + height_front(phi, rho) * out);
      // The shells meet at the rim; the back shell has its own copy of the rim
      // vertices there, for its own uv island.
      back[k][s] = static_cast<uint32_t>(mesh.positions.size());
      mesh.positions.push_back(k == rings ? mesh.positions[front[k][s]] : p0 + height_back(phi, rho) * out);
    }
  for (int s = 0; s < segs; ++s) add_tri(mesh, front_c, front[0][s], front[0][(s + 1) % segs]);
  for (int k = 0; k < rings; ++k)
    for (int s = 0; s < segs; ++s) {
      const int s1 = (s + 1) % segs;
      add_tri(mesh, front[k][s], front[k + 1][s], front[k + 1][s1]);
      add_tri(mesh, front[k][s], front[k + 1][s1], front[k][s1]);
    }
  const size_t back_index = mesh.indices.size();
  for (int s = 0; s < segs; ++s) add_tri(mesh, back_c, back[0][(s + 1) % segs], back[0][s]);
  for (int k = 0; k < rings; ++k)
    for (int s = 0; s < segs; ++s) {
      const int s1 = (s + 1) % segs;
      add_tri(mesh, back[k][s], back[k + 1][s1], back[k + 1][s]);
      add_tri(mesh, back[k][s], back[k][s1], back[k + 1][s1]);
    }
  // Orient each shell separately: outer faces out, inner faces toward the head.
  {
    render::Mesh tmp;
    tmp.positions = mesh.positions;
    tmp.indices.assign(mesh.indices.begin() + static_cast<long>(first_index), mesh.indices.begin() + static_cast<long>(back_index));
    orient(tmp, [&](glm::vec3) { return out; });
    std::copy(tmp.indices.begin(), tmp.indices.end(), mesh.indices.begin() + static_cast<long>(first_index));
    tmp.indices.assign(mesh.indices.begin() + static_cast<long>(back_index), mesh.indices.end());
    orient(tmp, [&](glm::vec3) { return -out; });
    std::copy(tmp.indices.begin(), tmp.indices.end(), mesh.indices.begin() + static_cast<long>(back_index));
  }
  SkinBuild::Ear& ear = skin.ears[left ? 0 : 1];
  ear.segments = segs;
  ear.rim = front[rings];
  // UVs: each ear has an island above the head (outer face left half, inner right half).
  const float u0 = left ? 0.01f : 0.22f, v0 = kHeadV1 + 0.015f, w = 0.20f, h = 0.17f;
  mesh.uvs.resize(mesh.positions.size());
  {
    const glm::vec2 q(0.5f + outline(0, 0).x / 0.04f, 0.5f);
    mesh.uvs[front_c] = {u0 + 0.5f * w * q.x, v0 + h * q.y};
    mesh.uvs[back_c] = {u0 + 0.5f * w + 0.5f * w * q.x, v0 + h * q.y};
  }
  for (int k = 0; k <= rings; ++k)
    for (int s = 0; s < segs; ++s) {
      const float phi = 2 * kPi * s / segs, rho = ring_rho(k);
      const glm::vec2 ab = outline(phi, rho);
      const glm::vec2 q(0.5f + ab.x / 0.04f, 0.5f + ab.y / 0.075f);  // [0,1]^2 over the ear
      mesh.uvs[front[k][s]] = {u0 + 0.5f * w * q.x, v0 + h * q.y};
      mesh.uvs[back[k][s]] = {u0 + 0.5f * w + 0.5f * w * q.x, v0 + h * q.y};
    }
  if (left) {
    for (size_t v = first_vertex; v < mesh.positions.size(); ++v) mesh.positions[v].x = -mesh.positions[v].x;
    for (size_t t = first_index; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
  }
  skin.is_rim.resize(mesh.positions.size(), 0);
  skin.is_face_grid.resize(mesh.positions.size(), 0);
  skin.unwrap.resize(mesh.positions.size(), glm::vec3(0.0f));
}

// Drops the vertices no triangle uses (inside the eye openings): mesh files keep only
// referenced vertices, and the FDP map must index what is stored.
void compact(SkinBuild& skin) {
  render::Mesh& mesh = skin.mesh;
  std::vector<uint8_t> used(mesh.positions.size(), 0);
  for (uint32_t i : mesh.indices) used[i] = 1;
  std::vector<uint32_t> remap(mesh.positions.size(), kGone);
  uint32_t n = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (used[v]) remap[v] = n++;
  auto keep = [&](auto& vec) {
    using T = typename std::decay_t<decltype(vec)>::value_type;
    std::vector<T> out;
    out.reserve(n);
    for (size_t v = 0; v < vec.size(); ++v)
      if (used[v]) out.push_back(vec[v]);
    vec = std::move(out);
  };
  keep(mesh.positions);
  if (!mesh.uvs.empty()) keep(mesh.uvs);
  keep(skin.is_rim);
  keep(skin.is_face_grid);
  keep(skin.unwrap);
  for (uint32_t& i : mesh.indices) i = remap[i];
  for (auto& row : skin.grid)
    for (uint32_t& v : row) v = remap[v];
  for (auto& [j, v] : skin.lower_lip) v = remap[v];
  for (auto& [m, rim] : skin.margin_of) m = remap[m], rim = remap[rim];
  skin.pole = remap[skin.pole];
  for (uint32_t& v : skin.poles) v = remap[v];
  for (auto& ear : skin.ears)
    for (uint32_t& v : ear.rim) v = remap[v];
}

// The faces of a closed pole-to-pole surface (eyeball, ellipsoid): vertex 0 is the front
// pole, then rings − 1 rings of `segs` vertices each, then the back pole at `back`.
void add_pole_to_pole_faces(render::Mesh& m, int rings, int segs, uint32_t back) {
  auto at = [&](int i, int s) { return static_cast<uint32_t>(1 + (i - 1) * segs + (s % segs)); };
  for (int s = 0; s < segs; ++s) add_tri(m, 0, at(1, s), at(1, s + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int s = 0; s < segs; ++s) {
      add_tri(m, at(i, s), at(i + 1, s), at(i + 1, s + 1));
      add_tri(m, at(i, s), at(i + 1, s + 1), at(i, s + 1));
    }
  for (int s = 0; s < segs; ++s) add_tri(m, at(rings - 1, s), back, at(rings - 1, s + 1));
}

render::Mesh make_eyeball(float centre_x, float centre_z) {
  render::Mesh m;
  const int rings = 20, segs = 32;
  // The front pole (the pupil, FDP 3.5/3.6) is vertex 0.
  m.positions.push_back({centre_x, kEyeY, centre_z + kEyeR});
  m.uvs.push_back({kEyeU, kEyeV});
  for (int i = 1; i < rings; ++i)
    for (int s = 0; s < segs; ++s) {
      const float a = kPi * i / rings, psi = 2 * kPi * s / segs;
      m.positions.push_back({centre_x + kEyeR * std::sin(a) * std::cos(psi), kEyeY + kEyeR * std::sin(a) * std::sin(psi),
                             centre_z + kEyeR * std::cos(a)});
      const float r_uv = 0.09f * a / kPi;
      m.uvs.push_back({kEyeU + r_uv * std::cos(psi), kEyeV + r_uv * std::sin(psi)});
    }
  const uint32_t back = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({centre_x, kEyeY, centre_z - kEyeR});
  m.uvs.push_back({kEyeU + 0.09f, kEyeV});
  add_pole_to_pole_faces(m, rings, segs, back);
  const glm::vec3 c(centre_x, kEyeY, centre_z);
  orient(m, [c](glm::vec3 p) { return p - c; });
  return m;
}

// A teeth arch: a rectangular tube swept round a horseshoe behind the lips.
render::Mesh make_teeth(float y_top, float y_bottom, float z_front, glm::vec2 uv0) {
  render::Mesh m;
  const int n = 40;
  const float depth = 0.0055f;
  for (int i = 0; i <= n; ++i) {
    const float phi = -1.25f + 2.5f * i / n;
    const glm::vec3 outer(0.023f * std::sin(phi), 0, z_front - 0.020f * (1 - std::cos(phi)));
    const glm::vec3 normal = glm::normalize(glm::vec3(std::sin(phi) * 0.020f / 0.023f, 0, std::cos(phi)));
    const glm::vec3 inner = outer - depth * normal;
    for (const glm::vec3& q : {outer + glm::vec3(0, y_top, 0), outer + glm::vec3(0, y_bottom, 0),
                               inner + glm::vec3(0, y_bottom, 0), inner + glm::vec3(0, y_top, 0)}) {
      m.positions.push_back(q);
      m.uvs.push_back(uv0 + glm::vec2(0.08f * i / n, 0.04f * (m.positions.size() % 4) / 4.0f));
    }
  }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = static_cast<uint32_t>(i * 4 + k), bb = static_cast<uint32_t>(i * 4 + (k + 1) % 4);
      add_tri(m, a, bb, bb + 4);
      add_tri(m, a, bb + 4, a + 4);
    }
  const glm::vec3 c(0, 0.5f * (y_top + y_bottom), z_front - 0.02f);
  orient(m, [c](glm::vec3 p) { return p - c; });
  return m;
}

// An ellipsoid (tongue, mouth cavity, eye sockets) with its axis along z: vertex 0 is the
// front pole. Each ring is a superellipse of exponent `ring_exponent` (2: an ellipse;
// higher: squarer, so a bag stays tall out to its sides). `facing` Inward turns its front
// faces to the inside: a bag seen from within (its near wall is culled, so it hides
// nothing in front of its far wall, and any ray that enters it ends on that wall).
render::Mesh make_ellipsoid(glm::vec3 centre, glm::vec3 radii, glm::vec2 uv0, float ring_exponent, Facing facing) {
  render::Mesh m;
  const int rings = 12, segs = 24;
  m.positions.push_back(centre + glm::vec3(0, 0, radii.z));
  m.uvs.push_back(uv0);
  for (int i = 1; i < rings; ++i)
    for (int s = 0; s < segs; ++s) {
      const float a = kPi * i / rings, psi = 2 * kPi * s / segs;
      auto ring = [ring_exponent](float v) { return std::copysign(std::pow(std::abs(v), 2.0f / ring_exponent), v); };
      m.positions.push_back(centre + glm::vec3(radii.x * std::sin(a) * ring(std::cos(psi)),
                                               radii.y * std::sin(a) * ring(std::sin(psi)), radii.z * std::cos(a)));
      m.uvs.push_back(uv0 + glm::vec2(0.06f * i / rings, 0.04f * s / segs));
    }
  const uint32_t back = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back(centre - glm::vec3(0, 0, radii.z));
  m.uvs.push_back(uv0 + glm::vec2(0.06f, 0));
  add_pole_to_pole_faces(m, rings, segs, back);
  const float sign = facing == Facing::Outward ? 1.0f : -1.0f;
  orient(m, [centre, sign](glm::vec3 p) { return sign * (p - centre); });
  return m;
}


// The labels of docs/modelling.md "Skin regions", from how the skin was built: which
// grid row a vertex is in (the mouth line is a row), the lower lip's copies of that
// row, and the lid ellipses.
std::vector<SkinRegion> label_skin_regions(const SkinBuild& skin, const render::Mesh& skin_mesh, float chin_y,
                                           float nose_base_y) {
  constexpr int kNotGrid = -1;
  std::vector<int> row_of(skin_mesh.positions.size(), kNotGrid);
  for (size_t row = 0; row < skin.grid.size(); ++row)
    for (uint32_t v : skin.grid[row])
      if (v != kGone) row_of[v] = static_cast<int>(row);
  std::vector<uint8_t> lower_copy(skin_mesh.positions.size(), 0);
  for (const auto& [col, v] : skin.lower_lip) lower_copy[v] = 1;
  const float corner_x = std::abs(skin_mesh.positions[skin.grid[static_cast<size_t>(skin.mouth_row)][static_cast<size_t>(skin.mouth_left_corner_col)]].x);
  std::vector<SkinRegion> regions(skin_mesh.positions.size(), SkinRegion::Face);
  for (size_t v = 0; v < skin_mesh.positions.size(); ++v) {
    if (!skin.is_face_grid[v]) continue;
    const glm::vec3 p = skin_mesh.positions[v];
    if (p.z <= 0.02f) continue;
    const bool in_mouth = std::abs(p.x) < corner_x - 1e-5f && p.y >= chin_y - 0.002f && p.y <= nose_base_y;
    if (in_mouth && (lower_copy[v] || row_of[v] != kNotGrid)) {
      regions[v] = lower_copy[v] || row_of[v] < skin.mouth_row ? SkinRegion::LowerLip : SkinRegion::UpperLip;
      continue;
    }
    const bool inside_corners = std::abs(std::abs(p.x) - kEyeX) < kEyeA - 1e-5f;
    if (inside_corners && eye_rho(p.x, p.y) < 1.9f)
      regions[v] = p.y > kEyeY ? SkinRegion::UpperEyelid : SkinRegion::LowerEyelid;
  }
  return regions;
}


}  // namespace faceover::model::generic
