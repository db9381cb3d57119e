// The silhouette's outline (OpenCV morphology) and its CPU coverage count.
#include "faceover/render/outline.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace faceover::render {
namespace {

// The outline's definition, pixel by pixel: drawn with an undrawn 4-neighbour (outside
// the image undrawn), or undrawn with a drawn one.
cv::Mat reference_outline(const cv::Mat& drawn) {
  cv::Mat out(drawn.size(), CV_8UC1, cv::Scalar(0));
  auto at = [&](int x, int y) { return x >= 0 && y >= 0 && x < drawn.cols && y < drawn.rows && drawn.at<uint8_t>(y, x) != 0; };
  for (int y = 0; y < drawn.rows; ++y)
    for (int x = 0; x < drawn.cols; ++x) {
      const bool l = at(x - 1, y), r = at(x + 1, y), b = at(x, y - 1), a = at(x, y + 1);
      const bool outline = at(x, y) ? !(l && r && b && a) : (l || r || b || a);
      out.at<uint8_t>(y, x) = outline ? 255 : 0;
    }
  return out;
}

// An RGBA image whose alpha is `value` where `drawn` is set and 0 elsewhere.
cv::Mat rgba_of(const cv::Mat& drawn, int depth, float value = 0.75f) {
  cv::Mat f(drawn.size(), CV_32FC4, cv::Scalar::all(0));
  f.setTo(cv::Scalar(0.2, 0.4, 0.6, value), drawn);
  cv::Mat out;
  f.convertTo(out, depth);
  return out;
}

std::vector<cv::Mat> shapes() {
  std::vector<cv::Mat> out;
  cv::Mat disc(37, 41, CV_8UC1, cv::Scalar(0));
  cv::circle(disc, {20, 18}, 12, cv::Scalar(255), cv::FILLED);
  out.push_back(disc);
  cv::Mat edges(20, 23, CV_8UC1, cv::Scalar(0));  // touching every side of the image
  cv::rectangle(edges, cv::Rect(0, 0, 23, 6), cv::Scalar(255), cv::FILLED);
  cv::rectangle(edges, cv::Rect(15, 0, 8, 20), cv::Scalar(255), cv::FILLED);
  edges.at<uint8_t>(10, 5) = 255;  // a lone pixel
  out.push_back(edges);
  cv::Mat noise(31, 29, CV_8UC1);
  cv::randu(noise, 0, 2);
  out.push_back(noise * 255);
  out.push_back(cv::Mat(9, 9, CV_8UC1, cv::Scalar(255)));  // all drawn: the border is the outline
  out.push_back(cv::Mat(9, 9, CV_8UC1, cv::Scalar(0)));    // nothing drawn
  return out;
}

TEST(Outline, MaskMatchesTheFourNeighbourDefinitionInHalfAndFloat) {
  cv::setRNGSeed(7);
  for (const cv::Mat& drawn : shapes())
    for (int depth : {CV_16F, CV_32F}) {
      const OutlineMask m = outline_mask(rgba_of(drawn, depth));
      const cv::Mat want = reference_outline(drawn);
      EXPECT_EQ(cv::countNonZero(m.drawn != drawn), 0);
      EXPECT_EQ(cv::countNonZero(m.outline != want), 0) << "shape " << drawn.size() << " depth " << depth;
      std::vector<cv::Point> pts;
      cv::findNonZero(want, pts);
      ASSERT_EQ(m.pixels.size(), pts.size());
      for (size_t k = 0; k < pts.size(); ++k) {
        EXPECT_EQ(m.pixels[k], static_cast<uint32_t>(pts[k].y * drawn.cols + pts[k].x));
        EXPECT_EQ(m.cells[static_cast<size_t>(pts[k].y / kOutlineCell_px) * m.cells_w + pts[k].x / kOutlineCell_px], 1);
      }
      EXPECT_EQ(m.cells_w, (drawn.cols + 1) / 2);
    }
}

TEST(Outline, AlphaIsDrawnWhenPositiveNeitherNegativeNorNaN) {
  cv::Mat one(1, 5, CV_32FC4, cv::Scalar::all(0));
  const float values[5] = {1e-7f, -0.5f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0.0f};
  for (int x = 0; x < 5; ++x) one.at<cv::Vec4f>(0, x)[3] = values[x];
  for (int depth : {CV_16F, CV_32F}) {
    cv::Mat img;
    one.convertTo(img, depth);  // 1e-7 is a half subnormal, still positive
    const OutlineMask m = outline_mask(img);
    const uint8_t want[5] = {255, 0, 0, 255, 0};
    for (int x = 0; x < 5; ++x) EXPECT_EQ(m.drawn.at<uint8_t>(0, x), want[x]) << "x " << x << " depth " << depth;
  }
}

// Two triangles of a square over a w x h viewport (identity camera: clip = model).
std::vector<glm::vec3> square(float x0, float y0, float x1, float y1, float z = 0.0f) {
  return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
}

TEST(Outline, TrianglesNearTheOutlineAreKeptAndClippingIsReported) {
  const int w = 32, h = 32;
  cv::Mat drawn(h, w, CV_8UC1, cv::Scalar(0));
  cv::rectangle(drawn, cv::Rect(8, 8, 16, 16), cv::Scalar(255), cv::FILLED);
  const OutlineMask m = outline_mask(rgba_of(drawn, CV_16F));
  // Square A covers the drawn rectangle; B lies far inside it, C off the viewport.
  std::vector<glm::vec3> pos = square(-0.5f, -0.5f, 0.5f, 0.5f);
  for (const glm::vec3& p : square(-0.1f, -0.1f, 0.1f, 0.1f)) pos.push_back(p);
  for (const glm::vec3& p : square(1.5f, 1.5f, 1.9f, 1.9f)) pos.push_back(p);
  std::vector<uint32_t> idx;
  for (uint32_t q = 0; q < 3; ++q)
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(4 * q + i);
  const NearOutline near = triangles_near_outline(pos, idx, glm::mat4(1.0f), w, h, m);
  EXPECT_FALSE(near.clipped);
  ASSERT_EQ(near.triangles.size(), 2u);
  EXPECT_EQ(near.triangles[0].first, 0u);
  EXPECT_EQ(near.triangles[1].first, 3u);
  EXPECT_EQ(near.triangles[0].window_xy[1], glm::vec2(24.0f, 8.0f));

  std::vector<glm::vec3> far = pos;
  far[10].z = 1.5f;  // a vertex of C past the far plane: clipped even though C is dropped
  EXPECT_TRUE(triangles_near_outline(far, idx, glm::mat4(1.0f), w, h, m).clipped);
}

TEST(Outline, CountedSamplesMatchABruteForceCountWithAnyThreadCount) {
  const int w = 48, h = 40;
  // A fan of thin, turned triangles, both windings.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.9f, 0.9f);
  std::vector<glm::vec3> pos;
  std::vector<uint32_t> idx;
  for (uint32_t t = 0; t < 60; ++t) {
    for (int k = 0; k < 3; ++k) pos.emplace_back(u(rng), u(rng), 0.0f);
    idx.insert(idx.end(), {3 * t, 3 * t + 1, 3 * t + 2});
  }
  // The outline of what the triangles' pixel centres cover (any mask would do).
  cv::Mat drawn(h, w, CV_8UC1, cv::Scalar(0));
  cv::rectangle(drawn, cv::Rect(10, 6, 25, 20), cv::Scalar(255), cv::FILLED);
  cv::circle(drawn, {30, 30}, 7, cv::Scalar(255), cv::FILLED);
  const OutlineMask m = outline_mask(rgba_of(drawn, CV_32F));
  const std::vector<glm::vec2> samples = sample_positions(2);
  for (const auto& [cull, front] : {std::pair{false, FrontFace::CounterClockwise}, std::pair{true, FrontFace::CounterClockwise},
                                     std::pair{true, FrontFace::Clockwise}}) {
    const float front_sign = front == FrontFace::Clockwise ? -1.0f : 1.0f;
    std::vector<uint16_t> want(static_cast<size_t>(w) * h, 0);
    const NearOutline near = triangles_near_outline(pos, idx, glm::mat4(1.0f), w, h, m);
    for (uint32_t t = 0; t < 60; ++t) {
      glm::vec2 v[3];
      for (int k = 0; k < 3; ++k)
        v[k] = glm::vec2(std::nearbyint((pos[3 * t + k].x + 1.0f) * 0.5f * w * 256.0f),
                         std::nearbyint((pos[3 * t + k].y + 1.0f) * 0.5f * h * 256.0f)) / 256.0f;  // ties to even
      const float area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
      if (area == 0 || (cull && area * front_sign < 0)) continue;
      const float sign = area > 0 ? 1.0f : -1.0f;
      auto edge = [&](glm::vec2 a, glm::vec2 b, glm::vec2 p) { return sign * ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)); };
      for (uint32_t i : m.pixels)
        for (size_t s = 0; s < samples.size(); ++s) {
          const glm::vec2 p(static_cast<float>(i % w) + samples[s].x, static_cast<float>(i / w) + samples[s].y);
          if (edge(v[0], v[1], p) >= 0 && edge(v[1], v[2], p) >= 0 && edge(v[2], v[0], p) >= 0) want[i] |= uint16_t(1u << s);
        }
    }
    const int threads = cv::getNumThreads();
    std::vector<std::vector<uint16_t>> got;
    for (int n : {1, 2, 3}) {
      cv::setNumThreads(n);
      got.emplace_back(static_cast<size_t>(w) * h, 0);
      (void)count_outline_samples(near, cull, front, m, samples, got.back());
    }
    cv::setNumThreads(threads);
    size_t covered = 0;
    for (uint16_t b : want) covered += b != 0;
    EXPECT_GT(covered, 20u) << "the test must cover outline samples";
    for (const auto& g : got) EXPECT_EQ(g, want) << "cull " << cull << " front " << static_cast<int>(front);
  }
}

TEST(Outline, BlendScalesDrawnOutlinePixelsAndFillsUndrawnOnes) {
  cv::Mat drawn(5, 5, CV_8UC1, cv::Scalar(0));
  drawn.at<uint8_t>(2, 2) = 255;
  cv::Mat img = rgba_of(drawn, CV_32F, 0.5f);  // premultiplied (0.2, 0.4, 0.6) at alpha 0.5
  const OutlineMask m = outline_mask(img);
  ASSERT_EQ(m.pixels.size(), 5u);  // the pixel and its four neighbours
  std::vector<float> coverage(m.pixels.size(), 0.5f);
  coverage[0] = 0.0f;  // the neighbour above stays undrawn
  blend_outline(img, m, coverage);
  EXPECT_FLOAT_EQ(img.at<cv::Vec4f>(2, 2)[3], 0.25f);
  EXPECT_FLOAT_EQ(img.at<cv::Vec4f>(2, 2)[0], 0.1f);
  EXPECT_FLOAT_EQ(img.at<cv::Vec4f>(1, 2)[3], 0.0f);
  // An undrawn neighbour: the drawn pixel's unpremultiplied colour (0.4, 0.8, 1.2) x 0.5.
  EXPECT_FLOAT_EQ(img.at<cv::Vec4f>(2, 1)[3], 0.5f);
  EXPECT_NEAR(img.at<cv::Vec4f>(2, 1)[1], 0.4f, 1e-6f);
}

}  // namespace
}  // namespace faceover::render
