// The project's generic head, generated procedurally: the mesh (generic_head_mesh.cpp),
// its cylindrical unwrap, the FDPs (generic_head_fdps.cpp), the skin region labels and
// the painted texture (generic_head_paint.cpp). docs/modelling.md describes the
// construction; every dimension is in metres and was tuned by looking at renders.
#include "faceover/support/error.h"
#include "generic_head_parts.h"

namespace faceover::model {

using namespace generic;

Head generate_generic_head(const GenericHeadOptions& options) {
  if (options.columns < 64 || options.columns > 1024 || options.columns % 2 != 0)
    throw Error("generic head: columns must be even, 64..1024");
  if (options.texture_size_px < 64 || options.texture_size_px > 8192)
    throw Error("generic head: texture_size_px must be 64..8192");
  SkinBuild build = build_skin(options.columns);
  add_ear(build, true);
  add_ear(build, false);
  compact(build);
  render::Mesh& skin = build.mesh;
  // Cylindrical unwrap of the head grid.
  const float y_min = kYBottom, y_max = kYDome + kDomeH;
  skin.uvs.resize(skin.positions.size());
  auto head_uv = [&](glm::vec3 p, float u) { return glm::vec2(u, kHeadV0 + (kHeadV1 - kHeadV0) * (p.y - y_min) / (y_max - y_min)); };
  for (size_t row = 0; row < build.grid.size(); ++row)
    for (int col = 0; col <= build.cols; ++col) {
      const uint32_t v = build.grid[row][col];
      if (v == kGone) continue;
      // In the dome the rings shrink round a centre that moves back with the crown;
      // the unwrap's axis follows it so every ring still encloses its axis (else u
      // would fold over near the crown).
      glm::vec3 q = build.unwrap[v];
      q.z -= build.row_z_shift[row];
      float u = 0.5f + cylinder_angle_rad(q) / (2 * kPi);
      if (col == 0) u = 0.0f;
      if (col == build.cols) u = 1.0f;
      skin.uvs[v] = head_uv(build.unwrap[v], u);
    }
  for (int j = 0; j < build.cols; ++j)
    skin.uvs[build.poles[static_cast<size_t>(j)]] = head_uv(skin.positions[build.pole], (j + 0.5f) / static_cast<float>(build.cols));
  for (auto [j, v] : build.lower_lip) skin.uvs[v] = skin.uvs[build.grid[build.mouth_row][j]];
  for (auto [margin, rim] : build.margin_of) skin.uvs[margin] = skin.uvs[rim];
  compute_normals(skin);

  const float eye_z = eye_centre_z();
  Head head;
  head.y_min = y_min;
  head.y_max = y_max;
  head.parts.push_back({Part::Skin, skin});
  head.parts.push_back({Part::LeftEye, make_eyeball(kEyeX, eye_z)});
  head.parts.push_back({Part::RightEye, make_eyeball(-kEyeX, eye_z)});
  // Teeth and tongue sit behind the lips.
  const glm::vec3 mouth_front = skin.positions[build.grid[build.mouth_row][build.cols / 2]];
  const float teeth_z = mouth_front.z - 0.011f;
  head.parts.push_back({Part::UpperTeeth, make_teeth(kMouthY + 0.0085f, kMouthY - 0.0003f, teeth_z, {0.65f, 0.82f})});
  head.parts.push_back({Part::LowerTeeth, make_teeth(kMouthY - 0.0009f, kMouthY - 0.0090f, teeth_z - 0.0012f, {0.65f, 0.87f})});
  head.parts.push_back({Part::Tongue, make_ellipsoid({0.0f, kMouthY - 0.0085f, teeth_z - 0.027f}, {0.019f, 0.0055f, 0.026f}, {0.76f, 0.82f})});
  // The mouth cavity is a bag seen from inside (docs/modelling.md "Behind the
  // openings"): its near wall is culled, so the teeth and tongue show against its far
  // wall, and every ray between the lips ends on it. Squarish in front view, so it stays
  // tall out to its sides, wider than the mouth, so a pulled corner seen from the side
  // still ends on it, and centred a little above the mouth line, so a view from below
  // through the lips does; inside the cheeks all round (GenericHead.MouthCavity...).
  head.parts.push_back({Part::MouthCavity, make_ellipsoid({0.0f, kMouthY + 0.003f, teeth_z - 0.021f}, {0.044f, 0.020f, 0.024f},
                                                          {0.84f, 0.82f}, 3.0f, Facing::Inward)});
  // Behind each lid opening, which is wider than the ball (kEyeA > kEyeR), a socket: a
  // bag seen from inside round the back of the ball, wider than the opening corner to
  // corner and taller than the ball, so a ray past the ball (at the corners of a
  // half-shut lid) ends on its far wall. Its front stays inside the ball or behind the
  // skin everywhere (GenericHead.EyeSocketsAreBags...): a bag poking through the skin
  // would show its inside at a grazing view. docs/modelling.md "Behind the openings".
  const glm::vec3 socket_radii(0.0165f, 0.016f, 0.011f);
  const float socket_z = eye_z - 0.006f;
  head.parts.push_back({Part::LeftEyeSocket, make_ellipsoid({kEyeX, kEyeY, socket_z}, socket_radii, {0.76f, 0.90f}, 2.0f, Facing::Inward)});
  head.parts.push_back({Part::RightEyeSocket, make_ellipsoid({-kEyeX, kEyeY, socket_z}, socket_radii, {0.84f, 0.90f}, 2.0f, Facing::Inward)});
  for (auto& hp : head.parts)
    if (hp.part != Part::Skin) compute_normals(hp.mesh);


  place_fdps(head, build);
  const render::Mesh& skin_mesh = head.part(Part::Skin).mesh;
  head.skin_regions = label_skin_regions(build, skin_mesh, head.fdps.at("2.1").position.y, head.fdps.at("9.15").position.y);

  // Dummy points round the neck, above its cut edge.
  const float neck_y = kYBottom + 0.004f;
  const Section neck = section_at(neck_y);
  head.neck_ring = {glm::vec3(neck.rx, neck_y, -0.008f), glm::vec3(-neck.rx, neck_y, -0.008f), glm::vec3(0, neck_y, neck.zf),
                    glm::vec3(0, neck_y, -neck.zb)};

  paint_texture(head, build, options.texture_size_px);
  head.validate("generic head");
  return head;
}

}  // namespace faceover::model
