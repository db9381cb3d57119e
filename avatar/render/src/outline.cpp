// The silhouette's outline and coverage; see the header.
#include "faceover/render/outline.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "faceover/support/parallel.h"

namespace faceover::render {

namespace {

// Fixed work splits, so no result depends on how many threads OpenCV runs.
constexpr int kTriangleChunks = 16;
constexpr int kRowStripes = 16;

// To the nearest 1/256 pixel (ties to even: cvRound is one SSE conversion, where
// std::round is a libm call per coordinate).
glm::vec2 snap(float x, float y) {
  return glm::vec2(static_cast<float>(cvRound(x * 256.0f)), static_cast<float>(cvRound(y * 256.0f))) / 256.0f;
}

}  // namespace

bool OutlineMask::any_cell(int x0, int y0, int x1, int y1) const {
  x0 = std::max(0, x0), y0 = std::max(0, y0), x1 = std::min(cells_w - 1, x1), y1 = std::min(cells_h - 1, y1);
  if (x0 > x1 || y0 > y1) return false;
  // Four look-ups in the summed-area table, whatever the box's size.
  const auto at = [&](int x, int y) { return cells_sum.ptr<int32_t>(y)[x]; };
  return at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0) > 0;
}

cv::Mat drawn_mask(const cv::Mat& rgba) {
  CV_Assert(rgba.type() == CV_16FC4 || rgba.type() == CV_32FC4);
  cv::Mat alpha, drawn;
  if (rgba.depth() == CV_16F) {
    // The half's bits as integers: positive, non-zero and not NaN is 0x0001..0x7c00.
    const cv::Mat bits(rgba.rows, rgba.cols, CV_16UC4, rgba.data, rgba.step);
    cv::extractChannel(bits, alpha, 3);
    cv::inRange(alpha, cv::Scalar(1), cv::Scalar(0x7c00), drawn);
  } else {
    cv::extractChannel(rgba, alpha, 3);
    cv::compare(alpha, 0.0, drawn, cv::CMP_GT);  // NaN compares false: undrawn
  }
  return drawn;
}

OutlineMask outline_mask(const cv::Mat& rgba) {
  OutlineMask m;
  m.w = rgba.cols, m.h = rgba.rows;
  m.drawn = drawn_mask(rgba);
  // Outline = dilate - erode with a 4-neighbour cross; outside the image is undrawn.
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  cv::Mat grown, shrunk;
  cv::dilate(m.drawn, grown, cross, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::erode(m.drawn, shrunk, cross, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::subtract(grown, shrunk, m.outline);
  std::vector<cv::Point> points;
  cv::findNonZero(m.outline, points);  // row by row, left to right
  m.cells_w = (m.w + kOutlineCell_px - 1) / kOutlineCell_px;
  m.cells_h = (m.h + kOutlineCell_px - 1) / kOutlineCell_px;
  m.cells.assign(static_cast<size_t>(m.cells_w) * m.cells_h, 0);
  m.pixels.resize(points.size());
  m.row_start.assign(static_cast<size_t>(m.h) + 1, 0);
  for (const cv::Point& p : points) ++m.row_start[static_cast<size_t>(p.y) + 1];
  for (int y = 0; y < m.h; ++y) m.row_start[static_cast<size_t>(y) + 1] += m.row_start[static_cast<size_t>(y)];
  for (size_t k = 0; k < points.size(); ++k) {
    const cv::Point p = points[k];
    m.pixels[k] = static_cast<uint32_t>(p.y) * static_cast<uint32_t>(m.w) + static_cast<uint32_t>(p.x);
    m.cells[static_cast<size_t>(p.y / kOutlineCell_px) * m.cells_w + p.x / kOutlineCell_px] = 1;
  }
  cv::integral(cv::Mat(m.cells_h, m.cells_w, CV_8UC1, m.cells.data()), m.cells_sum, CV_32S);
  return m;
}

NearOutline triangles_near_outline(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                   const glm::mat4& mvp, int w, int h, const OutlineMask& mask) {
  const size_t n = indices.size() / 3;
  const float sx = 0.5f * static_cast<float>(w), sy = 0.5f * static_cast<float>(h);
  // Each vertex the triangles use is projected once (a few thousand of the dense mesh's
  // tens of thousands), the list in first-use order.
  std::vector<uint8_t> used(positions.size(), 0);
  std::vector<uint32_t> vertices;
  vertices.reserve(indices.size() / 4);
  for (size_t i = 0; i < 3 * n; ++i)
    if (!used[indices[i]]) {
      used[indices[i]] = 1;
      vertices.push_back(indices[i]);
    }
  constexpr uint8_t kInside = 1, kClipped = 2, kBehind = 3;  // `used` reused as the state
  std::vector<glm::vec2> window(positions.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(vertices.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const uint32_t v = vertices[static_cast<size_t>(k)];
      const glm::vec4 p = mvp * glm::vec4(positions[v], 1.0f);
      used[v] = p.w <= 0 ? kBehind : (p.z >= -p.w && p.z <= p.w ? kInside : kClipped);
      if (p.w > 0) window[v] = snap((p.x / p.w + 1.0f) * sx, (p.y / p.w + 1.0f) * sy);
    }
  }, parallel_stripes(vertices.size()));
  bool clipped = false;
  for (uint32_t v : vertices) clipped = clipped || used[v] != kInside;
  std::vector<std::vector<NearOutline::Triangle>> kept(kTriangleChunks);
  cv::parallel_for_(cv::Range(0, kTriangleChunks), [&](const cv::Range& chunks) {
    for (int c = chunks.start; c < chunks.end; ++c) {
      const size_t t0 = n * static_cast<size_t>(c) / kTriangleChunks, t1 = n * static_cast<size_t>(c + 1) / kTriangleChunks;
      for (size_t t = t0; t < t1; ++t) {
        NearOutline::Triangle tri;
        tri.first = static_cast<uint32_t>(3 * t);
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = indices[3 * t + static_cast<size_t>(k)];
          if (used[v] == kBehind) tri.projected = false;
          else tri.window_xy[k] = window[v];
        }
        if (tri.projected) {
          const glm::vec2* v = tri.window_xy;
          const float x0 = std::min({v[0].x, v[1].x, v[2].x}), x1 = std::max({v[0].x, v[1].x, v[2].x});
          const float y0 = std::min({v[0].y, v[1].y, v[2].y}), y1 = std::max({v[0].y, v[1].y, v[2].y});
          // A box off the viewport covers nothing; clamp before converting to int.
          if (x1 < 0 || y1 < 0 || x0 >= static_cast<float>(w) || y0 >= static_cast<float>(h)) continue;
          const int px0 = std::max(0, static_cast<int>(std::floor(x0))), px1 = std::min(w - 1, static_cast<int>(std::floor(x1)));
          const int py0 = std::max(0, static_cast<int>(std::floor(y0))), py1 = std::min(h - 1, static_cast<int>(std::floor(y1)));
          if (!mask.any_cell(px0 / kOutlineCell_px, py0 / kOutlineCell_px, px1 / kOutlineCell_px, py1 / kOutlineCell_px))
            continue;
        }
        kept[c].push_back(tri);
      }
    }
  }, parallel_stripes(n));
  NearOutline out;
  out.clipped = clipped;
  for (int c = 0; c < kTriangleChunks; ++c) out.triangles.insert(out.triangles.end(), kept[c].begin(), kept[c].end());
  return out;
}

std::vector<glm::vec2> sample_positions(int n) {
  if (n == 2) return {{0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};
  std::vector<glm::vec2> out;
  const auto fn = static_cast<float>(n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      out.emplace_back((static_cast<float>(i) + (static_cast<float>(j) + 0.5f) / fn) / fn,
                       (static_cast<float>(j) + (static_cast<float>(i) + 0.5f) / fn) / fn);
  return out;
}

size_t count_outline_samples(const NearOutline& near, bool cull_back_faces, FrontFace front, const OutlineMask& mask,
                             const std::vector<glm::vec2>& samples, std::vector<uint16_t>& bits) {
  CV_Assert(!near.clipped && bits.size() == static_cast<size_t>(mask.w) * mask.h);
  const int w = mask.w, h = mask.h;
  const auto all = static_cast<uint16_t>((1u << samples.size()) - 1);
  // The triangles that can cover a sample: front-facing where culled, with an area, and
  // a pixel box (inside the viewport) that touches an outline cell.
  struct Box {
    const glm::vec2* v;
    float sign;
    int x0, y0, x1, y1;
  };
  std::vector<Box> boxes;
  boxes.reserve(near.triangles.size());
  const float front_sign = front == FrontFace::Clockwise ? -1.0f : 1.0f;
  for (const NearOutline::Triangle& tri : near.triangles) {
    const glm::vec2* v = tri.window_xy;
    const float area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    if (area == 0.0f || (cull_back_faces && area * front_sign < 0.0f)) continue;  // > 0: counter-clockwise
    const float x0 = std::min({v[0].x, v[1].x, v[2].x}), x1 = std::max({v[0].x, v[1].x, v[2].x});
    const float y0 = std::min({v[0].y, v[1].y, v[2].y}), y1 = std::max({v[0].y, v[1].y, v[2].y});
    boxes.push_back({v, area > 0 ? 1.0f : -1.0f, std::max(0, static_cast<int>(std::floor(x0))),
                     std::max(0, static_cast<int>(std::floor(y0))), std::min(w - 1, static_cast<int>(std::floor(x1))),
                     std::min(h - 1, static_cast<int>(std::floor(y1)))});
  }
  if (boxes.empty()) return 0;  // a part inside the silhouette: no work to hand out
  // Each stripe of rows is one worker's: a pixel's bits are OR-ed by one thread only.
  cv::parallel_for_(cv::Range(0, kRowStripes), [&](const cv::Range& stripes) {
    for (int s = stripes.start; s < stripes.end; ++s) {
      const int ys = h * s / kRowStripes, ye = h * (s + 1) / kRowStripes;  // [ys, ye)
      for (const Box& b : boxes) {
        const int y0 = std::max(b.y0, ys), y1 = std::min(b.y1, ye - 1);
        if (y0 > y1) continue;
        // Edge functions, each >= 0 inside a counter-clockwise triangle (all <= 0 inside
        // a clockwise one, drawn when nothing is culled).
        auto edge = [&](const glm::vec2& a, const glm::vec2& c, const glm::vec2& p) {
          return b.sign * ((c.x - a.x) * (p.y - a.y) - (c.y - a.y) * (p.x - a.x));
        };
        for (int y = y0; y <= y1; ++y) {
          // Only the row's outline pixels inside the box: a few, where the box may be wide.
          const uint32_t* row_end = mask.pixels.data() + mask.row_start[static_cast<size_t>(y) + 1];
          const auto row_w = static_cast<uint32_t>(y) * static_cast<uint32_t>(w);
          const uint32_t* it = std::lower_bound(mask.pixels.data() + mask.row_start[static_cast<size_t>(y)], row_end,
                                                row_w + static_cast<uint32_t>(b.x0));
          for (; it != row_end && *it <= row_w + static_cast<uint32_t>(b.x1); ++it) {
            const uint32_t i = *it;
            if (bits[i] == all) continue;
            const auto x = static_cast<float>(i - row_w);
            for (size_t k = 0; k < samples.size(); ++k) {
              const glm::vec2 p(x + samples[k].x, static_cast<float>(y) + samples[k].y);
              if (edge(b.v[0], b.v[1], p) >= 0 && edge(b.v[1], b.v[2], p) >= 0 && edge(b.v[2], b.v[0], p) >= 0)
                bits[i] = static_cast<uint16_t>(bits[i] | (1u << k));
            }
          }
        }
      }
    }
  }, parallel_stripes(boxes.size() * 8));  // a box visits several outline pixels
  return boxes.size();
}

namespace {

template <typename T>
void blend(cv::Mat& rgba, const OutlineMask& mask, const std::vector<float>& coverage) {
  auto px = [&](int x, int y) { return rgba.ptr<T>(y) + 4 * x; };
  struct Fill {
    T* p;
    float rgb[3];
    float c;
  };
  std::vector<Fill> fills;  // undrawn outline pixels, written after every one is read
  for (size_t k = 0; k < mask.pixels.size(); ++k) {
    const uint32_t i = mask.pixels[k];
    const float c = coverage[k];
    if (c <= 0.0f || c >= 1.0f) continue;
    const int x = static_cast<int>(i % static_cast<uint32_t>(mask.w)), y = static_cast<int>(i / static_cast<uint32_t>(mask.w));
    T* p = px(x, y);
    if (mask.drawn.data[i]) {
      // scaling keeps the unpremultiplied colour an undrawn neighbour reads below
      for (int e = 0; e < 4; ++e) p[e] = T(static_cast<float>(p[e]) * c);
      continue;
    }
    const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
    Fill f{p, {0, 0, 0}, c};
    int n = 0;
    for (int j = 0; j < 4; ++j) {
      if (!mask.is_drawn(nx[j], ny[j])) continue;
      const T* q = px(nx[j], ny[j]);
      const float qa = static_cast<float>(q[3]);
      for (int e = 0; e < 3; ++e) f.rgb[e] += static_cast<float>(q[e]) / qa;
      ++n;
    }
    for (float& v : f.rgb) v /= static_cast<float>(n);  // n >= 1: an undrawn outline pixel
    fills.push_back(f);
  }
  for (const Fill& f : fills) {
    for (int i = 0; i < 3; ++i) f.p[i] = T(f.rgb[i] * f.c);
    f.p[3] = T(f.c);
  }
}

}  // namespace

cv::Rect blended_bounds(const OutlineMask& mask, const std::vector<float>& coverage) {
  // The outline alone: a drawn pixel at the drawn region's edge has an undrawn (or
  // off-image) neighbour, so it is an outline pixel; no pass over the whole mask.
  cv::Rect r;
  for (size_t k = 0; k < mask.pixels.size(); ++k) {
    const uint32_t i = mask.pixels[k];
    if (!mask.drawn.data[i] && (coverage[k] <= 0.0f || coverage[k] >= 1.0f)) continue;  // as blend() leaves it
    const cv::Rect p(static_cast<int>(i % static_cast<uint32_t>(mask.w)), static_cast<int>(i / static_cast<uint32_t>(mask.w)), 1, 1);
    r = r.empty() ? p : (r | p);
  }
  return r;
}

void blend_outline(cv::Mat& rgba, const OutlineMask& mask, const std::vector<float>& coverage) {
  CV_Assert(rgba.type() == CV_16FC4 || rgba.type() == CV_32FC4);
  if (rgba.depth() == CV_16F) blend<cv::float16_t>(rgba, mask, coverage);
  else blend<float>(rgba, mask, coverage);
}

}  // namespace faceover::render
