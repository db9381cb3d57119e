// The vertex-shader deformation against the CPU deformer: the same vertices (read back
// by transform feedback) and the same image within a stated tolerance.
#include "faceover/puppet/gpu_deformation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "faceover/support/error.h"
#include "puppet_fixtures.h"

namespace faceover::puppet {
namespace {

using model::Part;

anim::FapFileFrame faps(std::initializer_list<std::pair<int, double>> values) {
  anim::FapFileFrame f;
  for (auto [n, v] : values) {
    f.mask.set(static_cast<size_t>(n - 1));
    f.value[static_cast<size_t>(n - 1)] = v;
  }
  return f;
}

struct NamedPose {
  const char* name;
  anim::FapFileFrame frame;
};

// Frames that open the jaw, blink, turn the head and the eyes, and all of it at once.
std::vector<NamedPose> poses() {
  return {
      {"neutral", faps({})},
      {"open jaw", faps({{3, 1000}, {5, -800}, {10, -800}, {11, -800}})},
      {"smile", faps({{6, 250}, {7, 250}, {12, 200}, {13, 200}, {4, -100}})},
      {"blink", faps({{19, 1024}, {20, 1024}, {21, 0}, {22, 0}})},
      {"half blink", faps({{19, 500}, {20, 600}, {21, 100}, {22, 150}})},
      {"head turn", faps({{48, 12000}, {49, -25000}, {50, 8000}})},
      {"eyes", faps({{23, 20000}, {24, 20000}, {25, -10000}, {26, -10000}})},
      {"all", faps({{3, 700}, {5, -500}, {19, 900}, {20, 900}, {31, 150}, {32, 150}, {48, 6000}, {49, 20000}, {50, -5000},
                    {23, -15000}, {24, -15000}})},
  };
}

class GpuDeformationTest : public ::testing::TestWithParam<WeightMethod> {};

TEST_P(GpuDeformationTest, TheShaderPosesEveryVertexAsTheCpuDeformer) {
  Deformer cpu(testing::generic_head(), testing::weights(GetParam()));
  Deformer source(testing::generic_head(), testing::weights(GetParam()));
  render::Renderer r(16, 16);
  GpuDeformation gpu(source, r);
  for (const NamedPose& np : poses()) {
    const FacePose pose = pose_from_faps(np.frame, cpu.fapu());
    const model::Head& posed = cpu.deform(pose);
    gpu.update(pose);
    for (size_t k = 0; k < posed.parts.size(); ++k) {
      const auto& want = posed.parts[k].mesh.positions;
      const std::vector<glm::vec3> got = gpu.posed_positions(k);
      ASSERT_EQ(got.size(), want.size());
      float worst = 0, moved = 0;
      for (size_t v = 0; v < want.size(); ++v) {
        worst = std::max(worst, glm::distance(got[v], want[v]));
        moved = std::max(moved, glm::distance(want[v], testing::generic_head().parts[k].mesh.positions[v]));
      }
      // float rounding only: a micrometre on a head 0.25 m high
      EXPECT_LT(worst, 1e-6f) << np.name << ", part " << model::part_name(posed.parts[k].part) << " (moved up to "
                              << moved * 1000 << " mm)";
    }
  }
}

// Mean and worst per-pixel differences of two premultiplied renders.
struct ImageDiff {
  double mean_rgb = 0, worst_alpha = 0, over_005 = 0;  // over_005: fraction of covered pixels with an rgb diff > 0.05
};
ImageDiff compare(const ImageRGBA& a, const ImageRGBA& b) {
  ImageDiff d;
  size_t covered = 0, over = 0;
  for (int y = 0; y < a.height_px; ++y)
    for (int x = 0; x < a.width_px; ++x) {
      const float* p = a.at(x, y);
      const float* q = b.at(x, y);
      d.worst_alpha = std::max(d.worst_alpha, static_cast<double>(std::abs(p[3] - q[3])));
      if (p[3] <= 0 && q[3] <= 0) continue;
      ++covered;
      float m = 0;
      for (int c = 0; c < 3; ++c) {
        d.mean_rgb += std::abs(p[c] - q[c]);
        m = std::max(m, std::abs(p[c] - q[c]));
      }
      if (m > 0.05f) ++over;
    }
  d.mean_rgb /= static_cast<double>(std::max<size_t>(1, covered) * 3);
  d.over_005 = static_cast<double>(over) / static_cast<double>(std::max<size_t>(1, covered));
  return d;
}

TEST_P(GpuDeformationTest, BothPathsRenderTheSameImage) {
  Deformer cpu(testing::generic_head(), testing::weights(GetParam()));
  Deformer source(testing::generic_head(), testing::weights(GetParam()));
  render::Renderer r(400, 400, render::TargetOptions{2, render::Antialiasing::Multisample, render::Precision::Float32});
  model::AvatarView cpu_view(r, cpu.posed());
  model::AvatarView gpu_view(r, source.posed());
  GpuDeformation gpu(source, r);
  const model::Head& h = testing::generic_head();
  const float height = (h.y_max - h.y_min) * 1.15f;
  const glm::vec3 target(0.0f, 0.5f * (h.y_min + h.y_max), 0.0f);
  const auto whole = render::Camera::perspective(target + glm::vec3(0, 0, 1), target, {0, 1, 0}, 2 * std::atan(height / 2), 1.0f,
                                                 0.1f, 5.0f);
  const glm::vec3 mouth = h.fdps.at("2.2").position;
  const auto close = render::Camera::perspective(mouth + glm::vec3(0, 0, 1), mouth, {0, 1, 0}, 2 * std::atan(0.08f / 2), 1.0f,
                                                 0.1f, 5.0f);
  for (const NamedPose& np : poses()) {
    const FacePose pose = pose_from_faps(np.frame, cpu.fapu());
    cpu.deform(pose);
    gpu.update(pose);
    for (const auto* cam : {&whole, &close}) {
      const ImageRGBA a = r.render(cpu_view.draw_items(), *cam);
      const ImageRGBA b = r.render(gpu.draw_items(gpu_view), *cam);
      const ImageDiff d = compare(a, b);
      std::printf("%-10s %-5s mean %.5f  >0.05 %.4f  alpha %.4f\n", np.name, cam == &whole ? "whole" : "mouth", d.mean_rgb,
                  d.over_005, d.worst_alpha);
      // The silhouettes agree (the positions are the same), and so does the shading
      // where the skin only moves rigidly; where it stretches (jaw, smile, lids) the
      // shader's normals are the rest normals turned by the vertex's rigid frame, not
      // recomputed from the neighbours (gpu_deformation.h): measured on the mouth
      // close-up at most a mean of 0.015 and 22 % of pixels off by more than 0.05.
      EXPECT_LT(d.worst_alpha, 0.01) << np.name;
      EXPECT_LT(d.mean_rgb, 0.02) << np.name;
      EXPECT_LT(d.over_005, 0.25) << np.name;
      if (np.name == std::string("neutral") || np.name == std::string("eyes")) {
        EXPECT_LT(d.mean_rgb, 1e-4) << np.name;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, GpuDeformationTest, ::testing::Values(WeightMethod::Barycentric, WeightMethod::Smooth),
                         [](const auto& info) { return std::string(weight_method_name(info.param)); });

TEST(DeformPath, NamesRoundTrip) {
  for (DeformPath p : {DeformPath::Cpu, DeformPath::Gpu}) EXPECT_EQ(parse_deform_path(deform_path_name(p)), p);
  EXPECT_FALSE(parse_deform_path("vulkan"));
}

}  // namespace
}  // namespace faceover::puppet
