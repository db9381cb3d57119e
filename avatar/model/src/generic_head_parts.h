// The generic head's building blocks (private to faceover::model): the layout constants
// every part is placed by, the skin's construction record, and the three stages that
// generate_generic_head (generic_head.cpp) runs: the mesh (generic_head_mesh.cpp), the
// FDP placement table (generic_head_fdps.cpp) and the painting (generic_head_paint.cpp).
// Every dimension is in metres, MPEG-4 axes, and was tuned by looking at renders.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numbers>
#include <vector>

#include "faceover/model/head.h"

namespace faceover::model::generic {

inline constexpr float kPi = std::numbers::pi_v<float>;

// Layout of the features (all on the face, x > 0 is the face's left).
inline constexpr float kEyeX = 0.032f, kEyeY = 0.0f;        // eye centres
inline constexpr float kEyeA = 0.0135f;                     // half-width of the lid opening
inline constexpr float kEyeBUp = 0.0058f, kEyeBDown = 0.0046f;
inline constexpr float kEyeR = 0.0122f;                     // eyeball radius
inline constexpr float kLidMarginInside = 0.0003f;          // the lid margins' inner ring, inside the ball
inline constexpr float kEyeU = 0.53f, kEyeV = 0.9f;         // the iris island's centre in uv
inline constexpr float kMouthY = -0.062f;                   // the mouth line (rows hit it exactly)
inline constexpr float kMouthHalfW = 0.0245f;
inline constexpr float kYBottom = -0.25f, kYDome = 0.035f, kDomeH = 0.083f;
inline constexpr uint32_t kGone = 0xffffffffu;              // a grid vertex dropped by compact()

float smoothstep(float e0, float e1, float x);
float gauss(float d, float s);
float gauss2(float x, float y, float cx, float cy, float sx, float sy);
/// The lid ellipse's normalised radius at (x, y): 1 on the rim, < 1 in the opening.
float eye_rho(float x, float y);
/// How far in z the eyeballs' centres are (behind the brow-level surface).
float eye_centre_z();

/// One keyframe of the lathe: half-width, front and back extent, front exponent.
struct Section {
  float y, rx, zf, zb, p_front;
};
/// The skin's cross-section at height y (Catmull-Rom through the keyframes).
Section section_at(float y);

/// What the skin's construction knows that later stages need.
struct SkinBuild {
  render::Mesh mesh;
  std::vector<uint8_t> is_rim;         // vertex on an eyelid rim
  std::vector<uint8_t> is_face_grid;   // vertex of the head grid (not an ear)
  std::vector<glm::vec3> unwrap;       // positions before the lid rims were snapped: the unwrap uses them
  int cols = 0, mouth_row = -1;
  std::vector<std::vector<uint32_t>> grid;  // [row][col]
  std::map<int, uint32_t> lower_lip;        // mouth column -> duplicated (lower lip) vertex
  std::vector<std::pair<uint32_t, uint32_t>> margin_of;  // lid margin vertex -> the rim vertex it hangs from
  int mouth_left_corner_col = -1, mouth_right_corner_col = -1;
  uint32_t pole = 0;             // the crown vertex of the front column (FDP 11.4)
  std::vector<uint32_t> poles;   // the crown, one per column
  std::vector<float> row_z_shift; // per row: how far the dome's ring centre is behind the axis
  struct Ear {
    std::vector<uint32_t> rim;  // rim ring vertices, by angle (0 = front, pi/2 = top)
    int segments = 0;
  } ears[2];                    // [0] = left (x > 0), [1] = right
};


/// The head grid with the eye openings, the open mouth line and the crown.
SkinBuild build_skin(int columns);
/// An ear shell on the left (x > 0) or right side, appended to the skin.
void add_ear(SkinBuild& skin, bool left);
/// Drops the vertices no triangle uses (inside the eye openings).
void compact(SkinBuild& skin);
render::Mesh make_eyeball(float centre_x, float centre_z);
render::Mesh make_teeth(float y_top, float y_bottom, float z_front, glm::vec2 uv0);
enum class Facing { Outward = 1, Inward = 2 };
render::Mesh make_ellipsoid(glm::vec3 centre, glm::vec3 radii, glm::vec2 uv0, float ring_exponent = 2.0f,
                            Facing facing = Facing::Outward);
/// The labels of docs/modelling.md "Skin regions".
std::vector<SkinRegion> label_skin_regions(const SkinBuild& skin, const render::Mesh& skin_mesh, float chin_y,
                                           float nose_base_y);

/// Places all 84 FDPs on `head` (its parts built from `skin`) by the table in
/// generic_head_fdps.cpp. Throws faceover::Error naming an FDP that finds no vertex.
void place_fdps(Head& head, const SkinBuild& skin);

/// Paints the neutral texture (skin from 3-D position, iris, grain) into head.texture.
void paint_texture(Head& head, const SkinBuild& skin, int size_px);

}  // namespace faceover::model::generic
