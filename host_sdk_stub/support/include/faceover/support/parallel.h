// faceover/support/parallel.h — when a per-tick loop is worth handing to OpenCV's
// thread pool.
//
// cv::parallel_for_ costs a wake-up of the pool's workers and a join (tens of
// microseconds on these 2-core machines, and the workers then spin), whatever the
// work. The avatar layer's tick runs ~30 such loops, most over a part of a few hundred
// triangles (eyes, teeth, tongue, mouth cavity), where that overhead is the whole cost.
// Pass parallel_stripes(n) as cv::parallel_for_'s `nstripes`: -1 (OpenCV's own split)
// for n >= kParallelFromItems, else 1, which OpenCV runs on the calling thread with no
// dispatch. Every loop that uses it writes each output element from one iteration only
// (fixed chunks), so its result does not depend on which way it ran.
//
// Threading: a pure function. Errors: none.
#pragma once

#include <cstddef>

namespace faceover {

/// Below this many items (vertices, triangles, boxes) a loop runs on the calling thread.
inline constexpr size_t kParallelFromItems = 2048;

/// cv::parallel_for_'s `nstripes` for a loop over `items` items.
constexpr double parallel_stripes(size_t items) { return items >= kParallelFromItems ? -1.0 : 1.0; }

}  // namespace faceover
