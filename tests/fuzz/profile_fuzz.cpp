// Actor profiles (faceover-track --save-profile JSON) through ActorProfile::parse, the
// whole of load() but the disk: the input is the JSON, and every PNG it names reads as
// one small valid 8x6 grey image, so the fields after the templates are reached too
// (from disk, with no PNGs beside the input, every run stopped at "templates.left").
// The file front end, load(), is the same code with a disk reader (profile_test.cpp).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "faceover/tracker/profile.h"
#include "fuzz_target.h"

namespace {
const std::string& template_png() {
  static const std::string png = [] {
    std::vector<uchar> bytes;
    cv::Mat img(6, 8, CV_8UC1);
    for (int i = 0; i < img.rows * img.cols; ++i) img.data[i] = static_cast<uchar>(i * 5);
    cv::imencode(".png", img, bytes);
    return std::string(bytes.begin(), bytes.end());
  }();
  return png;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return faceover::fuzz::expect_only_faceover_errors([&] {
    (void)faceover::tracker::ActorProfile::parse(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz/profile.json",
        [](const std::filesystem::path&) -> std::optional<std::string> { return template_png(); });
  });
}
