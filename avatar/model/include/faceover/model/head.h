// faceover/model/head.h — the head model every stage of the modeller works on, and the
// project's own generic head (the embedded default avatar).
//
// Coordinates: metres, MPEG-4 axes: +x is the face's LEFT (the viewer's right when
// facing it), +y up, +z out of the face. The generic head's origin is on the axis of
// its cylindrical unwrap: midway between the eyes in x and y, roughly at the ear
// canals in z. FDP ids are MPEG-4 strings ("3.7"); odd-numbered paired FDPs are on
// the face's left (x > 0), even-numbered on its right, also for 10.7/10.8.
//
// Texture coordinates (uv, (0,0) bottom-left of the texture image): the skin's head
// and neck are unwrapped cylindrically about y: u = 0.5 + atan2(x, z) / 2pi (the back
// seam at u = 0 and 1, the face at u = 0.5), v = kHeadV0 + (kHeadV1 - kHeadV0) *
// (y - y_min) / (y_max - y_min) (in the cranium's dome the axis follows the crown back
// by up to 12 mm, so that every ring encloses it). The ears, eyes, teeth, tongue, mouth
// cavity and eye sockets, which would overlap
// the head in a cylindrical unwrap, have their own islands above v = kHeadV1.
//
// Threading: plain values. Errors: faceover::Error.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "faceover/render/renderer.h"

namespace faceover::model {

/// The meshes a head is made of, in package order. Only Skin is conformed by the
/// RBF; the others move rigidly (paper §2.2: "taking care not to change the shape of
/// the eyeballs").
enum class Part : uint32_t {
  Skin = 1,        ///< head, neck and ears; the mouth line is open (upper and lower lip are not joined)
  LeftEye = 2,     ///< the face's left eyeball
  RightEye = 3,
  UpperTeeth = 4,
  LowerTeeth = 5,
  Tongue = 6,
  MouthCavity = 7, ///< a dark bag behind the lips, faces turned inward (seen from inside: its near wall never hides the teeth)
  /// The tissue behind the face's left lid opening (conjunctiva), seen past the ball at
  /// the corners of a half-shut lid: a bag round the back of the ball with its faces
  /// turned inward, so its near wall is culled and hides nothing. Moves with the
  /// eyeball's centre, never turns with the gaze. Optional: a package written before it
  /// existed has none (there those views show what is behind the head).
  LeftEyeSocket = 8,
  RightEyeSocket = 9,
};
/// "skin", "left_eye", "right_eye", "upper_teeth", "lower_teeth", "tongue", "mouth_cavity",
/// "left_eye_socket", "right_eye_socket".
const char* part_name(Part part);
/// The inverse of part_name; throws faceover::Error naming `name` if unknown.
Part part_from_name(const std::string& name);

/// Which side of the face's two open seams a skin vertex is on (paper §3.2.5: weights
/// must not join FDPs across a mesh discontinuity). The generic head labels its skin
/// from its construction (docs/modelling.md "Skin regions"): the lips between the
/// mouth corners, from the nose base down to the chin, are UpperLip above the open mouth
/// line (the line's own vertices included) and LowerLip below it (with the lower
/// lip's copies of the line); the lids inside the eye corners, within 1.9 opening
/// radii, are UpperEyelid above the eye's centre line and LowerEyelid below it;
/// everything else (the corners themselves included) is Face.
/// A conformed avatar inherits the labels by vertex index: conformance only moves
/// vertices, so the skin keeps the generic head's topology and order; packages store
/// them (regions.json).
enum class SkinRegion : uint8_t {
  Face = 1,
  UpperLip = 2,
  LowerLip = 3,
  UpperEyelid = 4,
  LowerEyelid = 5,
};
/// "face", "upper_lip", "lower_lip", "upper_eyelid", "lower_eyelid".
const char* skin_region_name(SkinRegion region);
/// The inverse of skin_region_name; throws faceover::Error naming `name` if unknown.
SkinRegion skin_region_from_name(const std::string& name);
/// The region across the seam from `region` (UpperLip <-> LowerLip, UpperEyelid <->
/// LowerEyelid); nullopt for Face.
std::optional<SkinRegion> opposite(SkinRegion region);

struct HeadPart {
  Part part = Part::Skin;
  render::Mesh mesh;  ///< positions, normals, uvs, indices (no vertex colours)
};

/// Where an FDP is on a head: a vertex of a part, or (for 7.1 top of spine and 11.5
/// hair thickness, which are not on any surface) a free point moved with the skin.
struct FdpLocation {
  std::optional<Part> part;      ///< empty for a free point
  int32_t vertex = -1;           ///< index into that part's mesh; -1 for a free point
  glm::vec3 position{0.0f};      ///< metres, the vertex position (or the free point)
};

/// Texture-space layout constants (see the file comment).
inline constexpr float kHeadV0 = 0.0f;
inline constexpr float kHeadV1 = 0.8f;

struct Head {
  std::vector<HeadPart> parts;               ///< Skin first, then the others in Part order
  std::map<std::string, FdpLocation> fdps;   ///< all 84 MPEG-4 FDPs
  std::array<glm::vec3, 4> neck_ring{};      ///< the dummy points held at zero displacement
  float y_min = 0.0f, y_max = 0.0f;          ///< the skin's vertical extent used by the unwrap
  ImageRGBA texture;                     ///< scene-linear RGBA (alpha 1), premultiplied
  /// One label per skin vertex (see SkinRegion); empty for a head that has none (a
  /// package written before the labels existed).
  std::vector<SkinRegion> skin_regions;

  /// Throws faceover::Error naming the part if the head has none.
  [[nodiscard]] const HeadPart& part(Part p) const;
  [[nodiscard]] HeadPart& part(Part p);
  /// The part, or nullptr: for the optional parts (the eye sockets).
  [[nodiscard]] const HeadPart* find_part(Part p) const;
  [[nodiscard]] HeadPart* find_part(Part p);
  /// Recomputes the FDP positions from their vertices (after moving vertices).
  void refresh_fdp_positions();
  /// Throws faceover::Error naming `what` and the part/FDP at fault if a mesh is
  /// malformed, a part is missing, an FDP names a vertex that does not exist or the
  /// skin regions do not match the skin's vertex count.
  void validate(const std::string& what) const;
};

/// Area-weighted vertex normals; vertices at the same position (seams) share theirs
/// unless `weld` is false.
void compute_normals(render::Mesh& mesh, bool weld = true);
/// The texture seams: groups of vertices at one position whose uvs all differ (they
/// share a normal). Vertices at one position with one uv (the lips' copies of the
/// open mouth line) are not a seam.
std::vector<std::vector<uint32_t>> texture_seam_groups(const render::Mesh& mesh);
/// compute_normals for a mesh whose positions change while its triangles and uvs stay
/// (puppet::Deformer, every tick): the seam groups and each vertex's triangles are read
/// once at construction, and compute() spreads the work over cv::parallel_for_. Each
/// vertex sums its triangles' face normals in index order, as one thread would, so the
/// result is the same bit for bit on any number of threads (lockstep layers depend on
/// it). compute() uses scratch of its own: one call at a time per instance.
class VertexNormals {
 public:
  VertexNormals() = default;
  /// Throws faceover::Error if an index names no vertex.
  explicit VertexNormals(const render::Mesh& mesh, bool weld = true);
  /// `mesh` must have the vertex count and triangles this was built from (checked: an
  /// Error otherwise); only its positions are read, its normals written.
  void compute(render::Mesh& mesh);
  /// Restricts later compute() calls to the normals of `vertices` (each computed bit for
  /// bit as without the restriction; the others' normals are left as they were): only
  /// their triangles' face normals and their seams' sums. For a caller that draws a
  /// simplified mesh over a few of the vertices (the plugin's live layer: 4,500 of the
  /// skin's 35,000). An empty list lifts it. Throws faceover::Error if a vertex does not
  /// exist.
  void only(const std::vector<uint32_t>& vertices);

 private:
  bool restricted_ = false;
  std::vector<uint32_t> wanted_;            // only(): the vertices and their seam partners, sorted
  std::vector<uint32_t> wanted_triangles_;  // and every triangle they have, sorted
  std::vector<uint32_t> wanted_groups_;     // and the seam groups they are in
  std::vector<std::vector<uint32_t>> seam_groups_;
  std::vector<uint32_t> corner_offsets_;    // per vertex + 1, into corner_triangles_
  std::vector<uint32_t> corner_triangles_;  // each vertex's triangles, in index order
  std::vector<glm::vec3> face_normals_, sums_;  // compute()'s scratch
};

/// Options of the generator (the defaults make the embedded default avatar).
struct GenericHeadOptions {
  int columns = 240;           ///< samples around the head (per 360 degrees)
  int texture_size_px = 1024;  ///< the square skin texture
};

/// Builds the project's generic head procedurally (deterministic; see
/// docs/modelling.md "The generic head"): a lathe of superelliptic cross-sections
/// (cranium, face, jaw, neck) carrying the facial relief as displacements (brow,
/// eye sockets with open lids, nose, cheekbones, lips with an open mouth line, chin),
/// two ear shells, two eyeballs, upper and lower teeth arches, a tongue, a mouth
/// cavity, all 84 FDPs
/// and a neutral skin texture painted in 3-D and baked into the unwrap.
Head generate_generic_head(const GenericHeadOptions& options = {});

/// The cylindrical angle about the head's y axis used by the unwrap and the texture
/// blend: 0 at the front (+z), +pi/2 at the face's left (+x), +-pi at the back.
float cylinder_angle_rad(glm::vec3 p);

}  // namespace faceover::model
