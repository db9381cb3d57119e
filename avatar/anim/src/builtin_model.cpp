// faceover's own CANDIDE-style face model: the 84 MPEG-4 FDPs on an average adult
// face, in millimetres, and the FACS action units as 3-D FDP displacements.
//
// Authorship: positions were set from adult anthropometric proportions (interpupillary
// distance 63, intercanthal 32, biocular 90, mouth width 50, nose width 35, pupil to
// subnasale 43, subnasale to stomion 20, stomion to menton 45, face depth from the
// cornea: nasal tip +35, lips +12..+17, tragion −85; cf. Farkas, Anthropometry of the
// Head and Face, 1994, for the kind of norms used), not from CANDIDE-3's coordinates.
// The action units were authored from the FACS appearance changes (Ekman, Friesen &
// Hager 2002): which points move, in which direction, with depth. AU26 is not
// hand-set but computed: the mandible rotates 10° about the temporomandibular axis
// with a 3 mm forward glide of the condyle. docs/animation.md lists the choices; the
// tests compare placement and directions with the reference CANDIDE-3 where present.
#include <map>
#include <numbers>
#include <set>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "faceover/anim/face_model.h"
#include "faceover/support/error.h"

namespace faceover::anim {
namespace {

using mpeg4::FdpId;
using Eigen::Vector3d;

struct Point {
  const char* id;
  double x, y, z;
};

// Points on the face's left (x > 0) and on the midline; right-side points are mirrored
// from their left partner (mpeg4::mirror).
constexpr Point kLeftAndMid[] = {
    // chin, jaw, inner lips
    {"2.1", 0, -108, -2}, {"2.2", 0, -62.5, 11}, {"2.3", 0, -63.5, 11}, {"2.4", 23, -63, 1},
    {"2.6", 11.5, -62.8, 8.5}, {"2.8", 11.5, -63.8, 8.5}, {"2.10", 0, -94, 8}, {"2.11", 17, -101, -4},
    {"2.13", 50, -80, -65},
    // eyes (3.11 is the left eye's inner corner, 3.7 its outer corner)
    {"3.1", 31.5, 5.5, 1.5}, {"3.3", 31.5, -5.5, 1}, {"3.5", 31.5, 0, 0}, {"3.7", 45, 1, -10},
    {"3.9", 31.5, -9, -1.5}, {"3.11", 16, 0, -3}, {"3.13", 31.5, 10, -1},
    // brows
    {"4.1", 12, 17, 9}, {"4.3", 30, 22, 7}, {"4.5", 48, 16, -6},
    // cheeks
    {"5.1", 40, -40, -4}, {"5.3", 46, -18, -10},
    // tongue (resting, behind the teeth)
    {"6.1", 0, -63, 2}, {"6.2", 0, -64, -25}, {"6.3", 17, -63, -25},
    // top of spine
    {"7.1", 0, -65, -95},
    // outer lips (8.10 is the left Cupid's-bow peak)
    {"8.1", 0, -55, 17}, {"8.2", 0, -73, 14}, {"8.3", 25, -63, -2}, {"8.5", 13, -57, 14},
    {"8.7", 13, -70, 11}, {"8.10", 5, -53.5, 16},
    // nose and teeth (9.5 and 9.7 are the left points)
    {"9.1", 17.5, -38, 8}, {"9.3", 0, -33, 35}, {"9.5", 9, -42, 15}, {"9.7", 7, 8, 9},
    {"9.8", 0, -57, 7}, {"9.9", 0, -71, 6}, {"9.10", 0, -63, 8}, {"9.11", 0, -64, 7.5},
    {"9.12", 0, -14, 24}, {"9.13", 9, -14, 15}, {"9.15", 0, -43, 17},
    // ears
    {"10.1", 74, 18, -88}, {"10.3", 82, -8, -112}, {"10.5", 72, -48, -90}, {"10.7", 68, -40, -84},
    {"10.9", 68, 12, -82},
    // hairline and skull (11.3 is the left border)
    {"11.1", 0, 68, 8}, {"11.3", 42, 60, -18}, {"11.4", 0, 115, -80}, {"11.5", 0, 123, -80},
    {"11.6", 0, 30, -185},
};

// Points inside the head or the mouth: carried by the model, left out of the surface mesh.
const std::set<std::string> kInterior = {"6.1", "6.2", "6.3", "6.4", "7.1", "9.8", "9.9", "9.10", "9.11", "11.5", "11.6"};
const std::set<std::string> kUpperInnerLip = {"2.2", "2.6", "2.7"};
const std::set<std::string> kLowerInnerLip = {"2.3", "2.8", "2.9"};

struct Move {
  const char* id;  // left or midline point; its mirror gets the x-mirrored move
  double dx, dy, dz;
};

// Displacements at activation 1 in mm, +x = face's left, +y up, +z forward.
const std::map<int, std::vector<Move>> kActions = {
    // AU1 inner brow raiser (frontalis, medial part).
    {1, {{"4.1", 0, 6, -0.5}, {"4.3", 0, 3, -0.3}, {"4.5", 0, 0.5, 0}, {"3.13", 0, 1, 0}}},
    // AU2 outer brow raiser (frontalis, lateral part): the brow slides up the curved forehead.
    {2, {{"4.5", 0.5, 7, -1.5}, {"4.3", 0, 5, -1}, {"4.1", 0, 1.5, 0}, {"3.13", 0, 2, 0}}},
    // AU4 brow lowerer (corrugator, depressors): down, together and slightly forward;
    // the eye cover fold is pushed down, narrowing the eye opening.
    {4, {{"4.1", -3, -5, 1.5}, {"4.3", -1.5, -4, 1}, {"4.5", -0.5, -2, 0}, {"3.13", 0, -1.5, 0.5}, {"3.1", 0, -1, 0}}},
    // AU6 cheek raiser (orbicularis oculi, orbital part): cheeks up and forward, lower lid up.
    {6, {{"5.3", 0.5, 3, 1}, {"5.1", 0.5, 2.5, 1.5}, {"3.9", 0, 2, 0.5}, {"3.3", 0, 1.5, 0.3}, {"3.7", 0, 0.7, 0}}},
    // AU9 nose wrinkler (levator labii superioris alaeque nasi): nose sides and upper lip
    // up, brows pulled down at the root of the nose.
    // The infraorbital skin bunches up, raising the lower lids (narrowing the eye).
    {9, {{"9.1", 1, 3, -0.5}, {"9.5", 0.5, 3, 0}, {"9.3", 0, 2.5, 0}, {"9.15", 0, 2, 0}, {"9.13", 0, 2, 0.5},
         {"9.12", 0, 1, 0.5}, {"4.1", -1.5, -3, 1}, {"4.3", -0.5, -1.5, 0.5}, {"3.11", 0, 1, 0}, {"3.3", 0, 1, 0},
         {"8.1", 0, 2, 0.5}, {"8.10", 0, 2.5, 0.5}, {"8.5", 0, 2, 0}, {"2.2", 0, 1.5, 0}, {"2.6", 0, 1.5, 0},
         {"5.1", 0, 1.5, 0.5}, {"3.9", 0, 1, 0}}},
    // AU12 lip corner puller (zygomaticus major): corners up, out and back along the
    // muscle towards the cheekbone; cheeks bulge.
    {12, {{"8.3", 5, 4, -3}, {"2.4", 4.5, 4, -3}, {"8.5", 2, 2, -0.5}, {"8.7", 2, 1.5, -0.5}, {"2.6", 2, 1.5, -0.5},
          {"2.8", 2, 1.2, -0.5}, {"8.10", 0.5, 0.5, 0}, {"5.1", 1, 2.5, 1.5}, {"5.3", 0, 1, 0.5},
          {"3.9", 0, 0.7, 0.2}, {"8.1", 0, 0.3, -0.3}, {"8.2", 0, 0.2, -0.3}}},
    // "AU16" as the paper's Fig. 6 uses it, lip pucker (FACS AU18, orbicularis oris
    // incisivii): lips pushed forward, corners drawn towards the midline.
    {16, {{"8.1", 0, 0, 6}, {"8.2", 0, 0, 6}, {"2.2", 0, -0.5, 5}, {"2.3", 0, 0.5, 5}, {"8.3", -7, 0, 3},
          {"2.4", -6, 0, 3}, {"8.5", -3, 0, 5}, {"8.7", -3, 0, 5}, {"2.6", -3, 0, 4.5}, {"2.8", -3, 0, 4.5},
          {"8.10", -1, 0, 5.5}, {"5.1", -1, 0, -0.5}}},
    // AU20 lip stretcher (risorius, platysma): corners pulled sideways and back, lips flattened.
    {20, {{"8.3", 6, -1, -2}, {"2.4", 6, -1, -2}, {"8.5", 3, -0.5, -1}, {"8.7", 3, -0.5, -1}, {"2.6", 3, -0.3, -1},
          {"2.8", 3, -0.3, -1}, {"8.1", 0, -0.5, -1}, {"8.2", 0, 0.5, -1}, {"8.10", 1, -0.5, -1},
          {"5.1", 1, -0.5, 0}, {"2.11", 0.5, 0, 0}}},
    // AU45 blink: the upper lid comes down over the cornea to meet the lower lid.
    {45, {{"3.1", 0, -9.5, 1}, {"3.13", 0, -4, 0.5}, {"3.3", 0, 1.5, 0}, {"3.9", 0, 0.5, 0}}},
};

// AU26: points carried by the mandible, with the fraction of its motion they follow.
constexpr std::pair<const char*, double> kMandible[] = {
    {"2.1", 1}, {"2.10", 1}, {"2.11", 1}, {"2.13", 1}, {"8.2", 1}, {"8.7", 1}, {"2.3", 1}, {"2.8", 1},
    {"9.9", 1}, {"9.11", 1}, {"6.1", 0.7}, {"6.2", 0.7}, {"6.3", 0.7}, {"8.3", 0.45}, {"2.4", 0.45},
};
constexpr double kJawAngleDeg = 10.0;
const Vector3d kJawPivot(0, -22, -78);       // temporomandibular joint axis, ≈ 12 mm in front of the tragion
const Vector3d kCondyleGlide(0, -1.0, 3.0);  // forward (and slightly down) glide at full opening

Vector3d mirrored(const Vector3d& v) { return {-v.x(), v.y(), v.z()}; }

FaceModel build() {
  FaceModel m;
  m.name = "faceover-builtin-1";
  std::map<std::string, int> index;  // FDP id → vertex
  auto add_vertex = [&](FdpId id, const Vector3d& p) {
    const int v = static_cast<int>(m.vertices.size());
    m.vertices.push_back(p);
    m.fdp_vertices[static_cast<size_t>(id.dense_index())] = {v};
    index[id.to_string()] = v;
  };
  for (const Point& pt : kLeftAndMid) {
    const FdpId id = FdpId::parse(pt.id);
    add_vertex(id, {pt.x, pt.y, pt.z});
    const FdpId mid = mpeg4::mirror(id);
    if (mid != id) add_vertex(mid, mirrored({pt.x, pt.y, pt.z}));
  }
  if (m.vertices.size() != static_cast<size_t>(mpeg4::kFdpCount))
    throw Error("built-in face model: " + std::to_string(m.vertices.size()) + " FDPs placed, 84 expected");

  auto add_move = [&](std::vector<VertexDisplacement>& out, const std::string& id, const Vector3d& d) {
    out.push_back({index.at(id), d});
    const FdpId f = FdpId::parse(id);
    const FdpId g = mpeg4::mirror(f);
    if (g != f) out.push_back({index.at(g.to_string()), mirrored(d)});
  };
  for (const auto& [au, moves] : kActions) {
    auto& list = m.actions[au];
    for (const Move& mv : moves) add_move(list, mv.id, {mv.dx, mv.dy, mv.dz});
  }
  {
    auto& list = m.actions[26];
    const Eigen::AngleAxisd open(kJawAngleDeg * std::numbers::pi / 180.0, Vector3d::UnitX());
    for (const auto& [id, follow] : kMandible) {
      const Vector3d p = m.vertices[static_cast<size_t>(index.at(id))];
      const Vector3d moved = open * (p - kJawPivot) + kJawPivot + kCondyleGlide;
      add_move(list, id, follow * (moved - p));
    }
  }

  // Wireframe: Delaunay triangulation of the frontal projection of the surface points,
  // without the triangles that would close the mouth opening.
  std::map<int, std::string> id_of;
  for (const auto& [id, v] : index) id_of[v] = id;
  std::vector<int> surface;
  for (const auto& [v, id] : id_of)
    if (!kInterior.contains(id)) surface.push_back(v);
  cv::Subdiv2D subdiv(cv::Rect(-200, -200, 400, 400));
  std::map<std::pair<float, float>, int> by_xy;
  for (int v : surface) {
    const cv::Point2f p(static_cast<float>(m.vertices[static_cast<size_t>(v)].x()),
                        static_cast<float>(m.vertices[static_cast<size_t>(v)].y()));
    by_xy[{p.x, p.y}] = v;
    subdiv.insert(p);
  }
  std::vector<cv::Vec6f> tris;
  subdiv.getTriangleList(tris);
  for (const cv::Vec6f& t : tris) {
    std::array<int, 3> tri{};
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      auto it = by_xy.find({t[2 * k], t[2 * k + 1]});
      if (it == by_xy.end()) {
        ok = false;
        break;
      }
      tri[static_cast<size_t>(k)] = it->second;
    }
    if (!ok) continue;
    bool upper = false, lower = false;
    for (int v : tri) {
      upper |= kUpperInnerLip.contains(id_of[v]);
      lower |= kLowerInnerLip.contains(id_of[v]);
    }
    if (upper && lower) continue;
    m.triangles.push_back(tri);
  }
  m.validate();
  return m;
}

}  // namespace

FaceModel builtin_face_model() {
  static const FaceModel model = build();
  return model;
}

}  // namespace faceover::anim
