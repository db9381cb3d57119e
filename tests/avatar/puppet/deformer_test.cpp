// Per-tick deformation of the generic head.
#include "faceover/puppet/deformer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "faceover/render/renderer.h"
#include "faceover/support/error.h"
#include "puppet_fixtures.h"

namespace faceover::puppet {
namespace {

using model::Part;
using model::SkinRegion;

FacePose open_jaw(const mpeg4::Fapu& fapu, double value) {
  anim::FapFileFrame f;
  f.mask.set(3 - 1);
  f.value[3 - 1] = value;
  // The lower lip goes with the chin, as the chain writes an opening mouth.
  for (int n : {5, 10, 11}) {
    f.mask.set(static_cast<size_t>(n - 1));
    f.value[static_cast<size_t>(n - 1)] = -value * 0.8;
  }
  return pose_from_faps(f, fapu);
}

class DeformerTest : public ::testing::TestWithParam<WeightMethod> {
 protected:
  Deformer make() const { return Deformer(testing::generic_head(), testing::weights(GetParam())); }
};

FacePose lids(const mpeg4::Fapu& fapu, double top, double bottom) {
  anim::FapFileFrame f;
  for (int n : {19, 20, 21, 22}) f.mask.set(static_cast<size_t>(n - 1));
  f.value[19 - 1] = f.value[20 - 1] = top;     // close_t_l/r_eyelid: 3.1/3.2 down, IRISD
  f.value[21 - 1] = f.value[22 - 1] = bottom;  // close_b_l/r_eyelid: 3.3/3.4 up
  return pose_from_faps(f, fapu);
}

// Pixels of eyeball seen from the front in a close, unlit, non-antialiased render of
// one eye (0.1 mm per pixel): the skin drawn white, both eyeballs red, nothing else.
int visible_eyeball_pixels(render::Renderer& r, const model::Head& posed, const char* eye_fdp) {
  const glm::vec3 c = testing::generic_head().fdps.at(eye_fdp).position;
  std::vector<render::Mesh> meshes;
  for (Part part : {Part::Skin, Part::LeftEye, Part::RightEye}) {
    render::Mesh m = posed.part(part).mesh;
    m.uvs.clear();
    m.colours.assign(m.positions.size(), part == Part::Skin ? glm::vec4(1) : glm::vec4(1, 0, 0, 1));
    meshes.push_back(std::move(m));
  }
  std::vector<render::DrawItem> items;
  for (const auto& m : meshes) {
    render::DrawItem it;
    it.mesh = &m;
    it.shading = render::Shading::Unlit;
    items.push_back(it);
  }
  const auto cam = render::Camera::orthographic(c + glm::vec3(0, 0, 0.5f), c, {0, 1, 0}, 0.040f, 0.020f, 0.1f, 1.0f);
  const ImageRGBA img = r.render(items, cam);
  int red = 0;
  for (int y = 0; y < img.height_px; ++y)
    for (int x = 0; x < img.width_px; ++x) {
      const float* p = img.at(x, y);
      if (p[3] > 0.5f && p[0] > 0.5f && p[1] < 0.5f) ++red;
    }
  return red;
}

TEST_P(DeformerTest, AFullBlinkShutsTheLidsAcrossTheWholeEye) {
  Deformer d = make();
  render::Renderer r(400, 200);
  const int open = visible_eyeball_pixels(r, d.deform(FacePose{}), "3.5");
  ASSERT_GT(open, 2000) << "the open eye shows its eyeball";
  // Half closed: less eyeball, but still some.
  const int half = visible_eyeball_pixels(r, d.deform(lids(d.fapu(), 512, 0)), "3.5");
  EXPECT_LT(half, 0.75 * open);
  EXPECT_GT(half, 0.2 * open);
  // IRISD is the neutral lid gap at the centre, so 1024 units of the top lid, or the
  // top and the bottom lid together, shut the eye: no eyeball anywhere along it.
  for (const auto& [top, bottom] : {std::pair{1024.0, 0.0}, std::pair{700.0, 324.0}, std::pair{1300.0, 200.0}})
    for (const char* eye : {"3.5", "3.6"})
      EXPECT_EQ(visible_eyeball_pixels(r, d.deform(lids(d.fapu(), top, bottom)), eye), 0)
          << "eye " << eye << " with close_t " << top << ", close_b " << bottom;
}

TEST_P(DeformerTest, NeutralPoseGivesTheNeutralHead) {
  Deformer d = make();
  const model::Head& posed = d.deform(FacePose{});
  for (size_t k = 0; k < posed.parts.size(); ++k)
    for (size_t v = 0; v < posed.parts[k].mesh.positions.size(); ++v)
      ASSERT_LT(glm::distance(posed.parts[k].mesh.positions[v], testing::generic_head().parts[k].mesh.positions[v]), 1e-6f)
          << model::part_name(posed.parts[k].part) << " vertex " << v;
}

TEST_P(DeformerTest, OpenJawMovesTheChinByTheFapuArithmeticAndLeavesTheForeheadStill) {
  Deformer d = make();
  const double value = 300;
  const model::Head& posed = d.deform(open_jaw(d.fapu(), value));
  const auto& neutral = testing::generic_head();
  const glm::vec3 chin0 = neutral.fdps.at("2.1").position, chin = posed.fdps.at("2.1").position;
  EXPECT_NEAR(chin.y - chin0.y, -value * d.fapu().mns, 1e-6);
  const glm::vec3 lip0 = neutral.fdps.at("2.3").position, lip = posed.fdps.at("2.3").position;
  EXPECT_NEAR(lip.y - lip0.y, -0.8 * value * d.fapu().mns, 1e-6);
  // The forehead (above the brows) does not move.
  const auto& skin0 = neutral.part(Part::Skin).mesh.positions;
  const auto& skin = posed.part(Part::Skin).mesh.positions;
  float forehead_max = 0;
  for (size_t v = 0; v < skin.size(); ++v)
    if (skin0[v].y > 0.03f && skin0[v].z > 0.04f) forehead_max = std::max(forehead_max, glm::distance(skin[v], skin0[v]));
  EXPECT_LT(forehead_max, 1e-6f);
  // The lower teeth move rigidly down with the jaw; the upper teeth stay.
  const auto& lower0 = neutral.part(Part::LowerTeeth).mesh.positions;
  const auto& lower = posed.part(Part::LowerTeeth).mesh.positions;
  EXPECT_LT(lower[0].y - lower0[0].y, -0.5 * value * d.fapu().mns);
  EXPECT_NEAR(glm::distance(lower[0], lower[1]), glm::distance(lower0[0], lower0[1]), 1e-6f) << "rigid";
  EXPECT_LT(glm::distance(posed.part(Part::UpperTeeth).mesh.positions[0], neutral.part(Part::UpperTeeth).mesh.positions[0]), 1e-7f);
}

// The bend of the displacement down the front midline from the chin to the neck:
// the largest second difference between neighbouring midline vertices (each row),
// over the chin's displacement. A crease is a large one at a single row.
float chin_to_throat_bend(const model::Head& neutral, const model::Head& posed) {
  const auto& skin0 = neutral.part(Part::Skin).mesh.positions;
  const auto& skin = posed.part(Part::Skin).mesh.positions;
  const float chin_y = neutral.fdps.at("2.1").position.y;
  std::vector<size_t> midline;
  for (size_t v = 0; v < skin0.size(); ++v)
    if (std::abs(skin0[v].x) < 1e-4f && skin0[v].z > 0.0f && skin0[v].y < chin_y + 0.010f && skin0[v].y > chin_y - 0.060f)
      midline.push_back(v);
  std::sort(midline.begin(), midline.end(), [&](size_t a, size_t b) { return skin0[a].y > skin0[b].y; });
  EXPECT_GT(midline.size(), 8u);
  const size_t chin_v = static_cast<size_t>(neutral.fdps.at("2.1").vertex);
  const float chin_d = glm::length(skin[chin_v] - skin0[chin_v]);
  float worst = 0;
  for (size_t i = 1; i + 1 < midline.size(); ++i) {
    auto d = [&](size_t k) { return skin[midline[k]] - skin0[midline[k]]; };
    worst = std::max(worst, glm::length(d(i + 1) - 2.0f * d(i) + d(i - 1)));
  }
  return worst / chin_d;
}

TEST_P(DeformerTest, AnOpeningJawBendsTheSkinUnderTheChinWithoutACrease) {
  Deformer d = make();
  const model::Head& posed = d.deform(open_jaw(d.fapu(), 1000));
  const float bend = chin_to_throat_bend(testing::generic_head(), posed);
  std::printf("chin-to-throat bend: %.3f of the chin's displacement\n", bend);
  EXPECT_LT(bend, 0.15f);
}

TEST_P(DeformerTest, OpeningTheJawOpensTheLipsWithoutAWeb) {
  // Upper-lip vertices on the mouth line stay; their lower-lip twins go down with the jaw.
  Deformer d = make();
  const double value = 300;
  const model::Head& posed = d.deform(open_jaw(d.fapu(), value));
  const auto& neutral = testing::generic_head();
  const auto& skin0 = neutral.part(Part::Skin).mesh.positions;
  const auto& skin = posed.part(Part::Skin).mesh.positions;
  const float mouth_y = neutral.fdps.at("2.2").position.y;
  float upper_max = 0, lower_min = 1;
  for (size_t v = 0; v < skin.size(); ++v) {
    if (std::abs(skin0[v].y - mouth_y) > 1e-6f || std::abs(skin0[v].x) > 0.015f || skin0[v].z < 0.03f) continue;
    const float dy = skin[v].y - skin0[v].y;
    if (neutral.skin_regions[v] == SkinRegion::UpperLip) upper_max = std::max(upper_max, std::abs(dy));
    if (neutral.skin_regions[v] == SkinRegion::LowerLip) lower_min = std::min(lower_min, -dy);
  }
  EXPECT_LT(upper_max, 0.2f * value * d.fapu().mns);
  EXPECT_GT(lower_min, 0.6f * value * d.fapu().mns);
}

TEST_P(DeformerTest, AtNeutralTheLipsDoNotIntersect) {
  // Along the mouth, the lower lip's surface is never above the upper lip's at the
  // same (x, z): compare each lower-lip vertex with the upper lip's at its column.
  Deformer d = make();
  const model::Head& posed = d.deform(FacePose{});
  const auto& skin = posed.part(Part::Skin).mesh.positions;
  const auto& regions = posed.skin_regions;
  const float mouth_y = posed.fdps.at("2.2").position.y;
  int checked = 0;
  for (size_t v = 0; v < skin.size(); ++v) {
    if (regions[v] != SkinRegion::LowerLip || skin[v].z < 0.03f) continue;
    EXPECT_LE(skin[v].y, mouth_y + 1e-6f) << "lower lip vertex " << v << " above the mouth line";
    ++checked;
  }
  for (size_t v = 0; v < skin.size(); ++v) {
    if (regions[v] != SkinRegion::UpperLip || skin[v].z < 0.03f) continue;
    EXPECT_GE(skin[v].y, mouth_y - 1e-6f) << "upper lip vertex " << v << " below the mouth line";
  }
  EXPECT_GT(checked, 100);
}

TEST_P(DeformerTest, AClosingEyelidNeverCrossesTheEyeball) {
  Deformer d = make();
  const auto& neutral = testing::generic_head();
  for (double closure : {400.0, 880.0, 1100.0}) {
    anim::FapFileFrame f;
    for (int n : {19, 20}) {
      f.mask.set(static_cast<size_t>(n - 1));
      f.value[static_cast<size_t>(n - 1)] = closure;  // close_t_l/r_eyelid: 3.1/3.2 down
    }
    const model::Head& posed = d.deform(pose_from_faps(f, d.fapu()));
    for (int eye = 0; eye < 2; ++eye) {
      const auto& ball = neutral.part(eye == 0 ? Part::LeftEye : Part::RightEye).mesh.positions;
      glm::vec3 c(0);
      for (const auto& p : ball) c += p;
      c /= static_cast<float>(ball.size());
      const float r = glm::distance(ball[0], c);
      const auto& skin = posed.part(Part::Skin).mesh.positions;
      for (size_t v = 0; v < skin.size(); ++v) {
        if (neutral.skin_regions[v] != SkinRegion::UpperEyelid) continue;
        if (glm::distance(neutral.part(Part::Skin).mesh.positions[v], c) > r + 0.004f) continue;
        ASSERT_GE(glm::distance(skin[v], c), r) << "closure " << closure << " vertex " << v;
      }
    }
    // The upper lid did come down.
    EXPECT_LT(posed.fdps.at("3.1").position.y, neutral.fdps.at("3.1").position.y - 0.5 * closure * d.fapu().irisd);
  }
}

TEST_P(DeformerTest, Fap48RotatesTheHeadAboutTheSpinePivot) {
  Deformer d = make();
  FacePose pose;
  pose.head_rotation_rad.x = 0.2f;  // pitch down
  const model::Head& posed = d.deform(pose);
  const auto& neutral = testing::generic_head();
  const glm::vec3 pivot = neutral.fdps.at("7.1").position;
  EXPECT_EQ(d.spine_pivot(), pivot);
  const glm::mat3 r = glm::mat3(glm::rotate(glm::mat4(1.0f), 0.2f, glm::vec3(1, 0, 0)));
  // Rigid parts and the head above the chin: exactly the rotation about 7.1.
  const glm::vec3 pupil0 = neutral.fdps.at("3.5").position;
  EXPECT_LT(glm::distance(posed.fdps.at("3.5").position, pivot + r * (pupil0 - pivot)), 1e-6f);
  const glm::vec3 nose0 = neutral.fdps.at("9.3").position, nose = posed.fdps.at("9.3").position;
  EXPECT_LT(glm::distance(nose, pivot + r * (nose0 - pivot)), 1e-6f);
  EXPECT_LT(nose.y, nose0.y) << "positive pitch is down";
  // Distances to the pivot are kept; the neck's cut edge stays.
  EXPECT_NEAR(glm::distance(nose, pivot), glm::distance(nose0, pivot), 1e-6f);
  const auto& skin0 = neutral.part(Part::Skin).mesh.positions;
  const auto& skin = posed.part(Part::Skin).mesh.positions;
  for (size_t v = 0; v < skin.size(); ++v)
    if (skin0[v].y < neutral.y_min + 0.005f) {
      ASSERT_LT(glm::distance(skin[v], skin0[v]), 1e-7f) << v;
    }
  // Blended: mid-neck takes part of the rotation (moves less than the head would).
  size_t mid = 0;
  for (size_t v = 0; v < skin.size(); ++v)
    if (std::abs(skin0[v].y + 0.19f) < 0.003f && skin0[v].z > 0.03f) {
      const float full = glm::distance(pivot + r * (skin0[v] - pivot), skin0[v]);
      EXPECT_LT(glm::distance(skin[v], skin0[v]), full);
      ++mid;
    }
  EXPECT_GT(mid, 0u);
}

TEST_P(DeformerTest, EyeballsTurnRigidlyWithFaps23To26) {
  Deformer d = make();
  FacePose pose;
  pose.left_eye_rad = {0.3f, 0.0f};  // yaw to the face's left
  const model::Head& posed = d.deform(pose);
  const auto& neutral = testing::generic_head();
  const glm::vec3 pupil0 = neutral.fdps.at("3.5").position, pupil = posed.fdps.at("3.5").position;
  EXPECT_GT(pupil.x, pupil0.x + 0.002f);
  EXPECT_LT(glm::distance(posed.fdps.at("3.6").position, neutral.fdps.at("3.6").position), 1e-7f);
  const auto& ball0 = neutral.part(Part::LeftEye).mesh.positions;
  const auto& ball = posed.part(Part::LeftEye).mesh.positions;
  EXPECT_NEAR(glm::distance(ball[0], ball[5]), glm::distance(ball0[0], ball0[5]), 1e-6f);
}

TEST_P(DeformerTest, DeformationIsRepeatable) {
  Deformer d = make();
  const FacePose pose = open_jaw(d.fapu(), 250);
  const auto first = d.deform(pose).part(Part::Skin).mesh.positions;
  d.deform(FacePose{});
  EXPECT_EQ(d.deform(pose).part(Part::Skin).mesh.positions, first);
}

// The skin is posed and its normals summed on several threads: the result must be what
// one thread and model::compute_normals give, bit for bit (lockstep layers depend on it).
TEST_P(DeformerTest, ParallelPosingMatchesOneThreadAndComputeNormalsBitForBit) {
  Deformer d = make();
  FacePose pose = open_jaw(d.fapu(), 300);
  pose.head_rotation_rad = glm::vec3(0.1f, -0.3f, 0.05f);  // the head turn's loop too
  const render::Mesh many = d.deform(pose).part(Part::Skin).mesh;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  Deformer one = make();
  const render::Mesh single = one.deform(pose).part(Part::Skin).mesh;
  cv::setNumThreads(threads);
  EXPECT_EQ(many.positions, single.positions);
  EXPECT_EQ(many.normals, single.normals);
  render::Mesh reference = many;
  model::compute_normals(reference, true);
  ASSERT_EQ(reference.normals.size(), many.normals.size());
  size_t differ = 0;
  for (size_t v = 0; v < many.normals.size(); ++v) differ += reference.normals[v] != many.normals[v];
  EXPECT_EQ(differ, 0u);
  EXPECT_NE(many.normals, testing::generic_head().part(Part::Skin).mesh.normals) << "the pose must move the normals";
}

TEST_P(DeformerTest, SkinNormalsOnlyAtChosenVerticesEqualTheFullOnesBitForBit) {
  // The live layer's restriction: a posed head's normals at every 9th skin vertex are
  // the unrestricted ones exactly, positions are posed everywhere, and the other
  // normals are left at the neutral's (so the restriction really skips work).
  Deformer full = make(), some = make();
  FacePose pose = open_jaw(full.fapu(), 300);
  pose.head_rotation_rad = glm::vec3(0.1f, -0.3f, 0.05f);
  std::vector<uint32_t> chosen;
  const size_t n = testing::generic_head().part(Part::Skin).mesh.positions.size();
  for (uint32_t v = 0; v < n; v += 9) chosen.push_back(v);
  some.only_skin_normals(chosen);
  const render::Mesh want = full.deform(pose).part(Part::Skin).mesh;
  const render::Mesh got = some.deform(pose).part(Part::Skin).mesh;
  EXPECT_EQ(got.positions, want.positions);
  const auto& neutral = testing::generic_head().part(Part::Skin).mesh.normals;
  size_t differ = 0, moved = 0, left = 0;
  std::vector<uint8_t> is_chosen(n, 0);
  for (uint32_t v : chosen) is_chosen[v] = 1;
  for (uint32_t v : chosen) differ += got.normals[v] != want.normals[v], moved += got.normals[v] != neutral[v];
  for (size_t v = 0; v < n; ++v) left += !is_chosen[v] && got.normals[v] == neutral[v];
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(moved, chosen.size() / 2) << "the pose moves the chosen normals";
  EXPECT_GT(left, n / 2) << "most others (not seam partners) are not recomputed";
  some.only_skin_normals({});
  EXPECT_EQ(some.deform(pose).part(Part::Skin).mesh.normals, want.normals) << "an empty list lifts the restriction";
  EXPECT_THROW(some.only_skin_normals({static_cast<uint32_t>(n)}), Error);
}

// Pixels with alpha < 1 that the head encloses, inside the face (the convex hull of the
// posed eye-rim, brow and lip FDPs, grown by 1.5 mm), in an unlit, non-antialiased render
// of the posed head seen from (yaw, pitch) at 0.2 mm a pixel, back faces culled as the
// live layer culls them. Every part is drawn unless `without` names one.
int transparent_face_pixels(render::Renderer& r, const model::Head& posed, float yaw_rad, float pitch_rad,
                            std::optional<Part> without = std::nullopt) {
  std::vector<render::DrawItem> items;
  for (const auto& hp : posed.parts) {
    if (without == hp.part) continue;
    render::DrawItem it;
    it.mesh = &hp.mesh;
    it.shading = render::Shading::Unlit;
    it.cull_back_faces = true;
    items.push_back(it);
  }
  const glm::vec3 target = (posed.fdps.at("3.5").position + posed.fdps.at("3.6").position + posed.fdps.at("8.1").position) / 3.0f;
  const glm::vec3 towards(std::sin(yaw_rad) * std::cos(pitch_rad), std::sin(pitch_rad), std::cos(yaw_rad) * std::cos(pitch_rad));
  constexpr float kWindow_m = 0.12f;
  const auto cam = render::Camera::orthographic(target + 0.5f * towards, target, {0, 1, 0}, kWindow_m, kWindow_m, 0.1f, 1.0f);
  const ImageRGBA img = r.render(items, cam);
  std::vector<cv::Point2f> corners;
  for (const char* id : {"3.7", "3.8", "3.9", "3.10", "3.11", "3.12", "3.13", "3.14", "4.1", "4.2", "4.5", "4.6", "8.1",
                         "8.2", "8.3", "8.4", "2.2", "2.3"}) {
    const glm::vec4 ndc = cam.projection * cam.view * glm::vec4(posed.fdps.at(id).position, 1.0f);
    corners.emplace_back((ndc.x / ndc.w + 1) * 0.5f * static_cast<float>(img.width_px),
                         (1 - ndc.y / ndc.w) * 0.5f * static_cast<float>(img.height_px));
  }
  std::vector<cv::Point2f> hull_f;
  cv::convexHull(corners, hull_f);
  std::vector<cv::Point> hull;
  for (const auto& q : hull_f) hull.emplace_back(cvRound(q.x), cvRound(q.y));
  cv::Mat face(img.height_px, img.width_px, CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(face, hull, cv::Scalar(255));
  const int grow_px = static_cast<int>(std::ceil(0.0015f / kWindow_m * static_cast<float>(img.width_px)));
  cv::dilate(face, face, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * grow_px + 1, 2 * grow_px + 1}));
  // Only what the head encloses: transparent pixels joined to the image's border are
  // the background round the head (at 30 degrees the far eye's outer corner is near the
  // outline).
  cv::Mat clear(img.height_px, img.width_px, CV_8U, cv::Scalar(0));
  for (int y = 0; y < img.height_px; ++y)
    for (int x = 0; x < img.width_px; ++x) clear.at<uint8_t>(y, x) = img.at(x, y)[3] < 1.0f ? 255 : 0;
  cv::Mat label, stats, centroids;
  const int n = cv::connectedComponentsWithStats(clear, label, stats, centroids, 4);
  std::vector<uint8_t> enclosed(static_cast<size_t>(n), 0);
  for (int k = 1; k < n; ++k) {
    const int x0 = stats.at<int>(k, cv::CC_STAT_LEFT), y0 = stats.at<int>(k, cv::CC_STAT_TOP);
    enclosed[static_cast<size_t>(k)] = x0 > 0 && y0 > 0 && x0 + stats.at<int>(k, cv::CC_STAT_WIDTH) < img.width_px &&
                                       y0 + stats.at<int>(k, cv::CC_STAT_HEIGHT) < img.height_px;
  }
  int transparent = 0;
  for (int y = 0; y < img.height_px; ++y)
    for (int x = 0; x < img.width_px; ++x)
      if (face.at<uint8_t>(y, x) && enclosed[static_cast<size_t>(label.at<int>(y, x))]) ++transparent;
  return transparent;
}

// Nothing tears at the lips or eyelids (issue 11): from 30 degrees off the front in any
// direction, with the jaw open or shut, the lip corners pulled, the lids half shut or
// wide, every pixel of the face is drawn. The lids are single sheets with an opening
// wider than the eyeball and the lips have no inner surface: the lid margins, the eye
// sockets and the mouth cavity close them (docs/modelling.md "Behind the openings").
TEST_P(DeformerTest, FromAnyViewAndExpressionTheFaceHasNoHoleAtTheLipsOrEyelids) {
  Deformer d = make();
  render::Renderer r(600, 600);
  const auto& fapu = d.fapu();
  anim::FapFileFrame smile;
  for (auto [n, v] : {std::pair{3, 200.0}, {6, 150.0}, {7, 150.0}, {12, 200.0}, {13, 200.0}}) {
    smile.mask.set(static_cast<size_t>(n - 1));
    smile.value[static_cast<size_t>(n - 1)] = v;
  }
  const std::pair<const char*, FacePose> poses[] = {{"neutral", FacePose{}},
                                                    {"jaw open", open_jaw(fapu, 600)},
                                                    {"smile", pose_from_faps(smile, fapu)},
                                                    {"lids half shut", lids(fapu, 512, 0)},
                                                    {"lids wide", lids(fapu, -150, -75)}};
  const float deg = std::numbers::pi_v<float> / 180.0f;
  for (const auto& [name, pose] : poses) {
    const model::Head& posed = d.deform(pose);
    // Views 0, 15 and 30 degrees off the front, every 45 degrees round it.
    for (float off : {0.0f, 15.0f, 30.0f})
      for (int k = 0; k < (off > 0 ? 8 : 1); ++k) {
        const float round = 45.0f * deg * static_cast<float>(k);
        const glm::vec3 towards(std::sin(off * deg) * std::cos(round), std::sin(off * deg) * std::sin(round), std::cos(off * deg));
        const float yaw = std::atan2(towards.x, towards.z), pitch = std::asin(towards.y);
        EXPECT_EQ(transparent_face_pixels(r, posed, yaw, pitch), 0)
            << name << ", seen from yaw " << yaw / deg << " deg, pitch " << pitch / deg << " deg";
      }
  }
  // The check can fail: without its socket a half-shut eye's corners show what is
  // behind the head, and without the cavity an open mouth seen from below does.
  EXPECT_GT(transparent_face_pixels(r, d.deform(lids(fapu, 512, 0)), 0, 0, Part::LeftEyeSocket), 0);
  EXPECT_GT(transparent_face_pixels(r, d.deform(open_jaw(fapu, 600)), 0, -30 * deg, Part::MouthCavity), 0);
}

INSTANTIATE_TEST_SUITE_P(Methods, DeformerTest, ::testing::Values(WeightMethod::Barycentric, WeightMethod::Smooth),
                         [](const auto& info) { return std::string(weight_method_name(info.param)); });

TEST(Deformer, WeightsForAnotherHeadAreRefused) {
  model::Head other = testing::generic_head();
  other.part(Part::Skin).mesh.positions.pop_back();
  other.part(Part::Skin).mesh.indices.clear();
  other.skin_regions.pop_back();
  EXPECT_THROW(Deformer(other, testing::weights(WeightMethod::Barycentric)), Error);
}

}  // namespace
}  // namespace faceover::puppet
