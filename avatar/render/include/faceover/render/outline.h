// faceover/render/outline.h — the outline of a single-sampled render and its coverage,
// for Antialiasing::Silhouette (renderer.h): the steps between the colour's readback
// and the antialiased image.
//
// What it does:
//   - outline_mask: where the colour was drawn (alpha > 0) and its outline: a drawn
//     pixel with an undrawn 4-neighbour (the image's edge counts as undrawn) or an
//     undrawn pixel with a drawn one. Found by OpenCV morphology (dilate minus erode with
//     a 3x3 cross, outside the image undrawn), with the outline's pixels listed and the
//     kOutlineCell_px cells holding one marked.
//   - triangles_near_outline: each triangle projected once (window coordinates snapped
//     to 1/256 pixel, as rasterisers snap vertices) and kept when its screen box touches
//     an outline cell; what the CPU coverage counts and what the GL coverage pass draws.
//   - count_outline_samples: each outline pixel's samples (sample_positions) tested
//     against the kept triangles, culled as GL culls them, no depth test.
//   - blend_outline: the outline's pixels scaled by their coverage; an undrawn one takes
//     the mean colour of its drawn 4-neighbours.
// Pixels are in the image's own rows (the renderer passes GL's, which are the image's
// top first because it draws upside down); window coordinates have y along those rows. Images are CV_16FC4 or CV_32FC4, premultiplied.
//
// Threading: free functions; triangles_near_outline and count_outline_samples split
// their work over cv::parallel_for_ in fixed chunks (triangles) and fixed row stripes
// (samples), each output element written by one worker, so the results do not depend on
// the thread count or the scheduling (lockstep layers stay bit-identical).
// Errors: none beyond OpenCV's own (cv::Exception for an image of another type).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace faceover::render {

/// The side of the cells of OutlineMask::cells, in pixels.
inline constexpr int kOutlineCell_px = 2;

struct OutlineMask {
  int w = 0, h = 0;
  cv::Mat drawn;                 ///< CV_8UC1, 255 where alpha > 0
  cv::Mat outline;               ///< CV_8UC1, 255 on the outline
  std::vector<uint32_t> pixels;  ///< y * w + x of every outline pixel, in row order
  std::vector<uint32_t> row_start;  ///< h + 1 offsets: row y's outline pixels are
                                    ///< pixels[row_start[y] .. row_start[y + 1])
  int cells_w = 0, cells_h = 0;  ///< kOutlineCell_px cells; 1 where one holds an outline pixel
  std::vector<uint8_t> cells;
  cv::Mat cells_sum;             ///< cv::integral of the cells (CV_32S, one larger each way)

  [[nodiscard]] bool is_drawn(int x, int y) const {
    return x >= 0 && y >= 0 && x < w && y < h && drawn.ptr<uint8_t>(y)[x] != 0;
  }
  [[nodiscard]] bool on_outline(uint32_t i) const { return outline.data[i] != 0; }
  /// Whether a cell of [x0, x1] x [y0, y1] (cell units, clamped to the grid) holds an
  /// outline pixel.
  [[nodiscard]] bool any_cell(int x0, int y0, int x1, int y1) const;
};

/// Where `rgba` (CV_16FC4 or CV_32FC4) is drawn: CV_8UC1, 255 where alpha > 0 (a
/// half's alpha read by its bits, as below).
cv::Mat drawn_mask(const cv::Mat& rgba);

/// The outline of `rgba` (CV_16FC4 or CV_32FC4). A half's alpha is read by its bits
/// (drawn: 0x0001..0x7c00, positive and not NaN, as `a > 0` for a float).
OutlineMask outline_mask(const cv::Mat& rgba);

/// The triangles of an index list whose screen box touches an outline cell.
struct NearOutline {
  struct Triangle {
    uint32_t first = 0;    ///< index into the index list of its first vertex
    bool projected = true;  ///< false: a vertex is behind the eye (kept, no window_xy)
    glm::vec2 window_xy[3]{};  ///< window coordinates, snapped to 1/256 pixel
  };
  std::vector<Triangle> triangles;  ///< in index-list order
  /// A triangle of the list (kept or not) has a vertex past the near or far plane or
  /// behind the eye: GL clips it, so the CPU count would not be exact.
  bool clipped = false;
};

/// `indices` (three per triangle) of `positions` through `mvp` onto a w x h viewport;
/// a triangle with a vertex behind the eye is kept (the rasteriser clips it).
NearOutline triangles_near_outline(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                   const glm::mat4& mvp, int w, int h, const OutlineMask& mask);

/// The sample positions of `n` x `n` samples inside a pixel (offsets from its lower-left
/// corner): for 2 x 2 the standard 4x multisample pattern (a rotated grid, llvmpipe's and
/// Direct3D's), otherwise an n-rooks grid (every sample on its own row and column).
std::vector<glm::vec2> sample_positions(int n);

/// Which winding, in window coordinates, faces the camera (glFrontFace's).
enum class FrontFace : uint32_t {
  CounterClockwise = 1,  ///< GL's default
  Clockwise = 2,         ///< the renderer's: it draws upside down (renderer.cpp)
};

/// OR-s into `bits` (one per pixel, bit s for sample s) the samples of every outline
/// pixel that a triangle of `near` covers (back faces, by `front`, skipped when
/// `cull_back_faces`; zero-area triangles cover nothing). `near` must not be `clipped`.
/// Returns how many triangles reach an outline cell.
size_t count_outline_samples(const NearOutline& near, bool cull_back_faces, FrontFace front, const OutlineMask& mask,
                             const std::vector<glm::vec2>& samples, std::vector<uint16_t>& bits);

/// Antialiasing::Silhouette's last step on `rgba` (the image `mask` was made from):
/// `coverage[k]` (0..1) is the coverage of mask.pixels[k]. A drawn outline pixel is
/// scaled by it; an undrawn one takes the mean unpremultiplied colour of its drawn
/// 4-neighbours times it. Coverage 0 or 1 leaves a pixel as drawn.
void blend_outline(cv::Mat& rgba, const OutlineMask& mask, const std::vector<float>& coverage);

/// The bounding box of the pixels with alpha > 0 after blend_outline(rgba, mask,
/// coverage): the drawn ones and the undrawn outline pixels it fills. Empty if none.
cv::Rect blended_bounds(const OutlineMask& mask, const std::vector<float>& coverage);

}  // namespace faceover::render
