#include "faceover/host/plate.h"

#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "faceover/host/plate_lut.h"
#include "faceover/support/error.h"

namespace faceover::host {
namespace {

std::string lower_ext(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A printf-style frame pattern, restricted to exactly one %d / %0Nd so user text
// never reaches printf as a format string.
struct Pattern {
  std::string prefix, suffix;
  int width = 0;
  bool zero_pad = false;

  static std::optional<Pattern> parse(const std::string& text) {
    const auto pos = text.find('%');
    if (pos == std::string::npos) return std::nullopt;
    Pattern p;
    p.prefix = text.substr(0, pos);
    size_t i = pos + 1;
    if (i < text.size() && text[i] == '0') {
      p.zero_pad = true;
      ++i;
    }
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) != 0) {
      p.width = p.width * 10 + (text[i] - '0');
      ++i;
    }
    if (i >= text.size() || text[i] != 'd' || p.width > 12) {
      throw Error("plate '" + text + "': a sequence pattern needs exactly one %d or %0Nd (e.g. plate_%04d.png)");
    }
    p.suffix = text.substr(i + 1);
    if (p.suffix.find('%') != std::string::npos) {
      throw Error("plate '" + text + "': a sequence pattern needs exactly one %d or %0Nd");
    }
    return p;
  }

  [[nodiscard]] std::string expand(int index) const {
    std::string digits = std::to_string(index);
    if (static_cast<int>(digits.size()) < width) digits.insert(0, width - digits.size(), zero_pad ? '0' : ' ');
    return prefix + digits + suffix;
  }
};

constexpr int kMaxFirstIndex = 9999;

std::vector<std::string> sequence_files(const std::string& text, const Pattern& pattern) {
  std::error_code ec;
  int first = -1;
  for (int i = 0; i <= kMaxFirstIndex; ++i) {
    if (std::filesystem::exists(pattern.expand(i), ec)) {
      first = i;
      break;
    }
  }
  if (first < 0) {
    throw Error("plate '" + text + "': no file of the sequence exists (looked for " + pattern.expand(0) + " .. " +
                pattern.expand(kMaxFirstIndex) + ")");
  }
  std::vector<std::string> files;
  for (int i = first; std::filesystem::exists(pattern.expand(i), ec); ++i) files.push_back(pattern.expand(i));
  return files;
}

ImageRGBA read_exr(const std::string& path) {
  try {
    // Decoded on the calling (tick) thread: OpenEXR's global pool belongs to the writers,
    // which run at a lower priority in --realtime.
    Imf::RgbaInputFile file(path.c_str(), 0);
    const Imath::Box2i dw = file.dataWindow();
    const int w = dw.max.x - dw.min.x + 1;
    const int h = dw.max.y - dw.min.y + 1;
    Imf::Array2D<Imf::Rgba> px(h, w);
    file.setFrameBuffer(&px[0][0] - dw.min.x - static_cast<ptrdiff_t>(dw.min.y) * w, 1, static_cast<size_t>(w));
    file.readPixels(dw.min.y, dw.max.y);
    ImageRGBA out(w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        float* o = out.at(x, y);
        o[0] = px[y][x].r;
        o[1] = px[y][x].g;
        o[2] = px[y][x].b;
        o[3] = 1.0f;
      }
    }
    return out;
  } catch (const std::exception& e) {
    throw Error("plate '" + path + "': cannot read as OpenEXR: " + e.what());
  }
}

// An OpenCV image (8/16-bit or float, 1/3/4 channels, BGR order) as opaque RGBA float.
ImageRGBA from_mat(const cv::Mat& mat, const std::string& what) {
  cv::Mat rgb;
  switch (mat.channels()) {
    case 1: cv::cvtColor(mat, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(mat, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(mat, rgb, cv::COLOR_BGRA2RGB); break;
    default: throw Error(what + ": unsupported channel count " + std::to_string(mat.channels()));
  }
  double scale = 1.0;
  switch (mat.depth()) {
    case CV_8U: scale = 1.0 / 255.0; break;
    case CV_16U: scale = 1.0 / 65535.0; break;
    case CV_32F: scale = 1.0; break;
    default: throw Error(what + ": unsupported pixel depth (OpenCV depth " + std::to_string(mat.depth()) + ")");
  }
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3, scale);
  cv::Mat rgba;
  cv::cvtColor(f, rgba, cv::COLOR_RGB2RGBA);  // alpha 1 for float input
  ImageRGBA out(rgba.cols, rgba.rows);
  for (int y = 0; y < rgba.rows; ++y) {
    std::copy_n(rgba.ptr<float>(y), static_cast<size_t>(rgba.cols) * 4, out.at(0, y));
  }
  return out;
}

cv::Mat read_mat(const std::string& path) {
  cv::Mat mat;
  try {
    mat = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const std::exception& e) {
    throw Error("plate '" + path + "': OpenCV cannot read it: " + e.what());
  }
  if (mat.empty()) throw Error("plate '" + path + "': OpenCV cannot decode it as an image");
  return mat;
}

ImageRGBA read_image(const std::string& path) { return from_mat(read_mat(path), "plate '" + path + "'"); }

// Converts into the working space, resizes in linear light, forces alpha to 1.
class Conformer {
 public:
  Conformer(const colour::ColourConfig& config, const std::string& src, const std::string& working)
      : processor_(config.processor(src, working)) {}

  ImageRGBA conform(ImageRGBA frame, int width_px, int height_px) const {
    if (!processor_.is_no_op()) processor_.apply(frame.pixels.data(), frame.width_px, frame.height_px, 4);
    return fit(std::move(frame), width_px, height_px);
  }

  // An OpenCV frame of a video or sequence, every tick: 8/16-bit codes go through a table
  // baked from the processor (PlateLut, near a memcpy), float ones through the processor.
  ImageRGBA conform(const cv::Mat& mat, int width_px, int height_px, const std::string& what) {
    const int bits = mat.depth() == CV_8U ? 8 : mat.depth() == CV_16U ? 16 : 0;
    const int ch = mat.channels();
    if (bits == 0 || (ch != 1 && ch != 3 && ch != 4)) return conform(from_mat(mat, what), width_px, height_px);
    std::optional<PlateLut>& lut = bits == 8 ? lut8_ : lut16_;
    if (!lut) lut.emplace(processor_, bits);
    ImageRGBA frame;
    lut->apply(mat.data, mat.cols, mat.rows, ch, mat.step[0], frame);
    return fit(std::move(frame), width_px, height_px);
  }

 private:
  static ImageRGBA fit(ImageRGBA frame, int width_px, int height_px) {
    if (frame.width_px != width_px || frame.height_px != height_px) {
      const cv::Mat src(frame.height_px, frame.width_px, CV_32FC4, frame.pixels.data());
      ImageRGBA out(width_px, height_px);
      cv::Mat dst(height_px, width_px, CV_32FC4, out.pixels.data());
      const bool shrinking = width_px < frame.width_px && height_px < frame.height_px;
      cv::resize(src, dst, dst.size(), 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
      frame = std::move(out);
    }
    for (size_t i = 3; i < frame.pixels.size(); i += 4) frame.pixels[i] = 1.0f;
    return frame;
  }

  colour::Processor processor_;
  std::optional<PlateLut> lut8_, lut16_;  // baked on the first frame of that depth
};

class GeneratedPlate final : public Plate {
 public:
  GeneratedPlate(const colour::ColourConfig& config, const std::string& working)
      : colourspace_("lin_rec709"), conformer_(config, resolve_src(config), working) {}

  [[nodiscard]] PlateKind kind() const override { return PlateKind::generated; }
  [[nodiscard]] int native_width_px() const override { return 1280; }
  [[nodiscard]] int native_height_px() const override { return 720; }
  [[nodiscard]] const std::string& colourspace() const override { return colourspace_; }

  const ImageRGBA& next(int width_px, int height_px) override {
    if (frame_.width_px == width_px && frame_.height_px == height_px) return frame_;
    ImageRGBA f(width_px, height_px);
    // A cyclorama: a dim wall brightening towards the floor line at 70 % height,
    // then a floor falling off towards the camera. Neutral, scene-linear.
    const float horizon = 0.7f * static_cast<float>(height_px);
    for (int y = 0; y < height_px; ++y) {
      const float fy = static_cast<float>(y) + 0.5f;
      float v = 0;
      if (fy < horizon) {
        const float t = fy / horizon;
        v = 0.05f + (0.18f - 0.05f) * t * t * (3.0f - 2.0f * t);
      } else {
        const float t = (fy - horizon) / (static_cast<float>(height_px) - horizon);
        v = 0.18f - 0.06f * t;
      }
      for (int x = 0; x < width_px; ++x) {
        float* p = f.at(x, y);
        p[0] = p[1] = p[2] = v;
        p[3] = 1.0f;
      }
    }
    frame_ = conformer_.conform(std::move(f), width_px, height_px);
    return frame_;
  }

 private:
  // The gradient is defined in linear Rec.709; a studio config without that name
  // gets it in its own scene_linear role instead.
  static std::string resolve_src(const colour::ColourConfig& config) {
    const auto spaces = config.colour_spaces();
    if (std::find(spaces.begin(), spaces.end(), "lin_rec709") != spaces.end()) return "lin_rec709";
    return config.working_space();
  }
  std::string colourspace_;
  Conformer conformer_;
  ImageRGBA frame_;
};

class StillPlate final : public Plate {
 public:
  StillPlate(PlateKind kind, ImageRGBA native, std::string cs, const colour::ColourConfig& config,
             const std::string& working)
      : kind_(kind), native_(std::move(native)), colourspace_(std::move(cs)), conformer_(config, colourspace_, working) {}

  [[nodiscard]] PlateKind kind() const override { return kind_; }
  [[nodiscard]] int native_width_px() const override { return native_.width_px; }
  [[nodiscard]] int native_height_px() const override { return native_.height_px; }
  [[nodiscard]] const std::string& colourspace() const override { return colourspace_; }

  const ImageRGBA& next(int width_px, int height_px) override {
    if (frame_.width_px != width_px || frame_.height_px != height_px) {
      frame_ = conformer_.conform(native_, width_px, height_px);
    }
    return frame_;
  }

 private:
  PlateKind kind_;
  ImageRGBA native_;
  std::string colourspace_;
  Conformer conformer_;
  ImageRGBA frame_;
};

class SequencePlate final : public Plate {
 public:
  SequencePlate(PlateKind kind, std::vector<std::string> files, std::string cs, const colour::ColourConfig& config,
                const std::string& working)
      : kind_(kind), files_(std::move(files)), colourspace_(std::move(cs)), conformer_(config, colourspace_, working) {
    const ImageRGBA first = read(files_.front());
    width_ = first.width_px;
    height_ = first.height_px;
  }

  [[nodiscard]] PlateKind kind() const override { return kind_; }
  [[nodiscard]] int native_width_px() const override { return width_; }
  [[nodiscard]] int native_height_px() const override { return height_; }
  [[nodiscard]] const std::string& colourspace() const override { return colourspace_; }

  const ImageRGBA& next(int width_px, int height_px) override {
    const std::string& file = files_[index_];
    frame_ = kind_ == PlateKind::exr_sequence ? conformer_.conform(read_exr(file), width_px, height_px)
                                              : conformer_.conform(read_mat(file), width_px, height_px, "plate '" + file + "'");
    index_ = (index_ + 1) % files_.size();
    return frame_;
  }

 private:
  [[nodiscard]] ImageRGBA read(const std::string& file) const {
    return kind_ == PlateKind::exr_sequence ? read_exr(file) : read_image(file);
  }
  PlateKind kind_;
  std::vector<std::string> files_;
  std::string colourspace_;
  Conformer conformer_;
  size_t index_ = 0;
  int width_ = 0, height_ = 0;
  ImageRGBA frame_;
};

class VideoPlate final : public Plate {
 public:
  VideoPlate(std::string path, std::string cs, const colour::ColourConfig& config, const std::string& working)
      : path_(std::move(path)), colourspace_(std::move(cs)), conformer_(config, colourspace_, working) {
    open();
    if (!capture_.read(pending_) || pending_.empty()) {
      throw Error("plate '" + path_ + "': neither an image nor a video OpenCV can decode (it opened as a video but no frame decoded)");
    }
    width_ = pending_.cols;
    height_ = pending_.rows;
  }

  [[nodiscard]] PlateKind kind() const override { return PlateKind::video; }
  [[nodiscard]] int native_width_px() const override { return width_; }
  [[nodiscard]] int native_height_px() const override { return height_; }
  [[nodiscard]] const std::string& colourspace() const override { return colourspace_; }

  const ImageRGBA& next(int width_px, int height_px) override {
    cv::Mat mat;
    if (!pending_.empty()) {
      mat = pending_;
      pending_.release();
    } else if (!capture_.read(mat) || mat.empty()) {
      // End of the clip: loop from the start (reopening is the portable rewind).
      open();
      if (!capture_.read(mat) || mat.empty()) throw Error("plate '" + path_ + "': no frame after rewinding");
    }
    frame_ = conformer_.conform(mat, width_px, height_px, "plate '" + path_ + "'");
    return frame_;
  }

 private:
  void open() {
    capture_.release();
    if (!capture_.open(path_, cv::CAP_ANY)) {
      throw Error("plate '" + path_ + "': neither an image nor a video OpenCV can decode");
    }
  }
  std::string path_;
  std::string colourspace_;
  Conformer conformer_;
  cv::VideoCapture capture_;
  cv::Mat pending_;
  int width_ = 0, height_ = 0;
  ImageRGBA frame_;
};

}  // namespace

PlateKind classify_plate(const std::string& path) {
  if (const auto pattern = Pattern::parse(path)) {
    const auto files = sequence_files(path, *pattern);
    return lower_ext(files.front()) == ".exr" ? PlateKind::exr_sequence : PlateKind::image_sequence;
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error("plate '" + path + "': no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw Error("plate '" + path + "': not a regular file");
  if (lower_ext(path) == ".exr") return PlateKind::exr_still;
  bool image = false;
  try {
    image = cv::haveImageReader(path);
  } catch (const std::exception&) {
    image = false;
  }
  return image ? PlateKind::image_still : PlateKind::video;
}

std::unique_ptr<Plate> open_plate(const PlateSpec& spec, const colour::ColourConfig& config,
                                  const std::string& working_space) {
  if (!spec.path) {
    if (spec.colourspace) config.require_colour_space(*spec.colourspace);
    return std::make_unique<GeneratedPlate>(config, working_space);
  }
  const std::string& path = *spec.path;
  const PlateKind kind = classify_plate(path);
  const bool exr = kind == PlateKind::exr_still || kind == PlateKind::exr_sequence;
  const std::string cs = spec.colourspace.value_or(exr ? "lin_rec709" : "srgb_texture");
  config.require_colour_space(cs);
  switch (kind) {
    case PlateKind::exr_still: return std::make_unique<StillPlate>(kind, read_exr(path), cs, config, working_space);
    case PlateKind::image_still: return std::make_unique<StillPlate>(kind, read_image(path), cs, config, working_space);
    case PlateKind::exr_sequence:
    case PlateKind::image_sequence:
      return std::make_unique<SequencePlate>(kind, sequence_files(path, *Pattern::parse(path)), cs, config,
                                             working_space);
    case PlateKind::video: return std::make_unique<VideoPlate>(path, cs, config, working_space);
    case PlateKind::generated: break;
  }
  throw Error("plate '" + path + "': unknown kind");
}

}  // namespace faceover::host
