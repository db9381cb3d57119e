// Pelted texture (paper §2.3) and EXR I/O.
#include "faceover/model/texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfTimeCodeAttribute.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::model {
namespace {
float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}
}  // namespace

float front_weight(float angle_rad, const TextureOptions& o) {
  const float a = std::abs(angle_rad);
  return 1.0f - smoothstep(o.boundary_rad - 0.5f * o.band_rad, o.boundary_rad + 0.5f * o.band_rad, a);
}

ImageRGBA load_photo(const std::filesystem::path& path, const std::string& colour_space,
                         const colour::ColourConfig& config) {
  cv::Mat m = cv::imread(path.string(), cv::IMREAD_COLOR | cv::IMREAD_ANYDEPTH);
  if (m.empty()) throw Error(path.string() + ": cannot read the photo (missing or not an image)");
  cv::Mat f;
  const double scale = m.depth() == CV_16U ? 1.0 / 65535.0 : (m.depth() == CV_8U ? 1.0 / 255.0 : 1.0);
  m.convertTo(f, CV_32F, scale);
  cv::cvtColor(f, f, cv::COLOR_BGR2RGBA);
  ImageRGBA img(f.cols, f.rows);
  for (int y = 0; y < f.rows; ++y) std::memcpy(&img.pixels[static_cast<size_t>(y) * f.cols * 4], f.ptr<float>(y), static_cast<size_t>(f.cols) * 16);
  const colour::Processor p = config.processor(colour_space, config.working_space());
  if (!p.is_no_op()) p.apply(img.pixels.data(), img.width_px, img.height_px, 4);
  return img;
}

ImageRGBA pelted_texture(const Head& conformed, const Head& generic, const ImageRGBA& front_photo,
                             const ImageRGBA& side_photo, const PhotoProjection& pr, const TextureOptions& o) {
  if (front_photo.empty() || side_photo.empty()) throw Error("pelted texture: a photo is empty");
  if (conformed.parts.size() != generic.parts.size()) throw Error("pelted texture: conformed and generic heads differ");
  throw_if_cancelled(o.cancel, "the pelted texture");
  render::Renderer r(o.size_px, o.size_px);
  const uint32_t t_front = r.add_texture(front_photo), t_side = r.add_texture(side_photo);
  const uint32_t t_body = r.add_texture(generic.texture);
  const auto fw = static_cast<float>(front_photo.width_px), fh = static_cast<float>(front_photo.height_px);
  const auto sw = static_cast<float>(side_photo.width_px), sh = static_cast<float>(side_photo.height_px);

  // Per part: uv-space meshes carrying the front/side photo coordinates and weights.
  struct Pass {
    render::Mesh front, side, body, weight;
  };
  std::vector<Pass> passes(conformed.parts.size());
  for (size_t k = 0; k < conformed.parts.size(); ++k) {
    const render::Mesh& cm = conformed.parts[k].mesh;
    const render::Mesh& gm = generic.parts[k].mesh;
    if (cm.positions.size() != gm.positions.size()) throw Error("pelted texture: vertex counts differ");
    const bool skin = conformed.parts[k].part == Part::Skin;
    Pass& p = passes[k];
    for (render::Mesh* m : {&p.front, &p.side, &p.body, &p.weight}) {
      m->indices = cm.indices;
      m->positions.reserve(cm.uvs.size());
      for (const auto& uv : cm.uvs) m->positions.push_back({uv.x, uv.y, 0.0f});
    }
    p.body.uvs = gm.uvs;
    for (size_t v = 0; v < cm.positions.size(); ++v) {
      const glm::vec3 q = cm.positions[v];
      const glm::vec2 f = pr.front_px(q), s = pr.side_px(q);
      p.front.uvs.push_back({f.x / fw, 1.0f - f.y / fh});
      p.side.uvs.push_back({s.x / sw, 1.0f - s.y / sh});
      const float wf = front_weight(cylinder_angle_rad(q), o);
      // How squarely the photo that textures this vertex sees it: at a silhouette
      // (the back of the head on the side photo, say) a photo shows background, so
      // the body texture takes over there.
      const glm::vec3 n = cm.normals.empty() ? glm::vec3(0, 0, 1) : cm.normals[v];
      const float seen = wf * smoothstep(0.15f, 0.45f, n.z) + (1 - wf) * smoothstep(0.15f, 0.45f, std::abs(n.x));
      const float wp = skin ? seen * smoothstep(o.neck_blend_bottom_y, o.neck_blend_top_y, gm.positions[v].y) : 0.0f;
      p.front.colours.push_back(glm::vec4(wf));
      p.side.colours.push_back(glm::vec4(1.0f - wf));
      p.weight.colours.push_back(glm::vec4(wp, skin ? 1.0f : 0.0f, 0.0f, 1.0f));  // g: skin flag
    }
    p.body.colours.assign(cm.positions.size(), glm::vec4(1.0f));
  }
  const render::Camera cam = render::Camera::plane(0, 1, 0, 1);
  auto draw = [&](auto member, uint32_t tex, render::Blend blend) {
    std::vector<render::DrawItem> items;
    for (auto& p : passes) {
      render::DrawItem it;
      it.mesh = &(p.*member);
      it.texture_id = tex;
      it.shading = render::Shading::Unlit;
      it.blend = blend;
      it.depth_test = false;
      items.push_back(it);
    }
    return items;
  };
  // The photos, blended by angle: front and side passes add to one image.
  // Front and side passes ADD (their weights sum to one); the body and weight passes
  // draw over, since the two eyeballs share one island of the texture.
  std::vector<render::DrawItem> photo_items = draw(&Pass::front, t_front, render::Blend::Additive);
  for (auto& it : draw(&Pass::side, t_side, render::Blend::Additive)) photo_items.push_back(it);
  throw_if_cancelled(o.cancel, "the pelted texture");
  const ImageRGBA photo = r.render(photo_items, cam);
  throw_if_cancelled(o.cancel, "the pelted texture");
  const ImageRGBA body = r.render(draw(&Pass::body, t_body, render::Blend::Over), cam);
  throw_if_cancelled(o.cancel, "the pelted texture");
  const ImageRGBA weight = r.render(draw(&Pass::weight, 0, render::Blend::Over), cam);
  throw_if_cancelled(o.cancel, "the pelted texture");
  constexpr size_t kTexelsPerCheck = size_t{1} << 18;

  // Gain-match the body texture to the photo where they meet.
  glm::dvec3 sum_photo(0), sum_body(0);
  for (size_t i = 0; i < weight.pixels.size(); i += 4) {
    if (i % (4 * kTexelsPerCheck) == 0) throw_if_cancelled(o.cancel, "the pelted texture");
    const float w = weight.pixels[i], a = weight.pixels[i + 3];
    if (a < 0.5f || w <= 0.05f || w >= 0.95f) continue;
    for (int c = 0; c < 3; ++c) {
      sum_photo[c] += photo.pixels[i + c];
      sum_body[c] += body.pixels[i + c];
    }
  }
  glm::vec3 gain(1.0f);
  for (int c = 0; c < 3; ++c)
    if (sum_body[c] > 1e-6 && sum_photo[c] > 1e-6) gain[c] = std::clamp(static_cast<float>(sum_photo[c] / sum_body[c]), 0.25f, 4.0f);

  ImageRGBA out = generic.texture.width_px == o.size_px ? generic.texture : ImageRGBA(o.size_px, o.size_px);
  if (generic.texture.width_px != o.size_px) {
    cv::Mat src(generic.texture.height_px, generic.texture.width_px, CV_32FC4, const_cast<float*>(generic.texture.pixels.data()));
    cv::Mat dst(o.size_px, o.size_px, CV_32FC4, out.pixels.data());
    cv::resize(src, dst, dst.size(), 0, 0, cv::INTER_AREA);
  }
  for (size_t i = 0; i < out.pixels.size(); i += 4) {
    if (i % (4 * kTexelsPerCheck) == 0) throw_if_cancelled(o.cancel, "the pelted texture");
    if (weight.pixels[i + 3] < 0.5f) continue;  // gutter: keep the body texture there
    if (weight.pixels[i + 1] < 0.5f) {             // eyes, teeth, tongue: the body texture as it is
      for (int c = 0; c < 3; ++c) out.pixels[i + c] = body.pixels[i + c];
      continue;
    }
    const float w = weight.pixels[i];
    for (int c = 0; c < 3; ++c) out.pixels[i + c] = w * photo.pixels[i + c] + (1 - w) * gain[c] * body.pixels[i + c];
    out.pixels[i + 3] = 1.0f;
  }
  return out;
}

void write_exr(const std::filesystem::path& path, const ImageRGBA& image, const std::string& colour_space,
               const std::optional<Timecode>& timecode) {
  if (image.empty()) throw Error(path.string() + ": cannot write an empty image");
  write_file_atomic_with(path, [&](const std::filesystem::path& tmp) {
    try {
      Imf::Header header(image.width_px, image.height_px);
      header.compression() = Imf::ZIP_COMPRESSION;
      header.insert("faceover/colourSpace", Imf::StringAttribute(colour_space));
      if (timecode) {
        Imf::addTimeCode(header, Imf::TimeCode(timecode->to_smpte_bcd(), 0, Imf::TimeCode::TV60_PACKING));
        Imf::addFramesPerSecond(header, Imf::Rational(static_cast<int>(timecode->rate.num), timecode->rate.den));
      }
      Imf::RgbaOutputFile file(tmp.string().c_str(), header, Imf::WRITE_RGBA);
      std::vector<Imf::Rgba> px(static_cast<size_t>(image.width_px) * image.height_px);
      for (size_t i = 0; i < px.size(); ++i)
        px[i] = Imf::Rgba(image.pixels[i * 4], image.pixels[i * 4 + 1], image.pixels[i * 4 + 2], image.pixels[i * 4 + 3]);
      file.setFrameBuffer(px.data(), 1, static_cast<size_t>(image.width_px));
      file.writePixels(image.height_px);
    } catch (const std::exception& e) {
      throw Error(path.string() + ": writing the EXR failed: " + e.what());
    }
  });
}

namespace {

// An EXR held in memory, for Imf::RgbaInputFile (OpenEXR's documented way to read from
// anything but a file: an Imf::IStream).
class MemoryIStream final : public Imf::IStream {
 public:
  MemoryIStream(const std::string& bytes, const std::string& name) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool isMemoryMapped() const override { return false; }
  bool read(char c[], int n) override {
    if (n < 0 || static_cast<uint64_t>(n) > bytes_.size() - pos_) throw std::runtime_error("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, static_cast<size_t>(n));
    pos_ += static_cast<uint64_t>(n);
    return pos_ < bytes_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override {
    if (pos > bytes_.size()) throw std::runtime_error("seek past the end of file");
    pos_ = pos;
  }
  void clear() override {}

 private:
  const std::string& bytes_;
  uint64_t pos_ = 0;
};

ImageRGBA read_rgba(Imf::RgbaInputFile& file, std::string* colour_space, std::optional<uint32_t>* timecode_bcd) {
  const Imath::Box2i dw = file.dataWindow();
  const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
  std::vector<Imf::Rgba> px(static_cast<size_t>(w) * h);
  file.setFrameBuffer(px.data() - dw.min.x - static_cast<ptrdiff_t>(dw.min.y) * w, 1, static_cast<size_t>(w));
  file.readPixels(dw.min.y, dw.max.y);
  if (colour_space) {
    const auto* a = file.header().findTypedAttribute<Imf::StringAttribute>("faceover/colourSpace");
    *colour_space = a ? a->value() : std::string();
  }
  if (timecode_bcd) {
    const auto* tc = file.header().findTypedAttribute<Imf::TimeCodeAttribute>("timeCode");
    *timecode_bcd = tc ? std::optional<uint32_t>(tc->value().timeAndFlags(Imf::TimeCode::TV60_PACKING)) : std::nullopt;
  }
  ImageRGBA img(w, h);
  for (size_t i = 0; i < px.size(); ++i) {
    img.pixels[i * 4] = px[i].r;
    img.pixels[i * 4 + 1] = px[i].g;
    img.pixels[i * 4 + 2] = px[i].b;
    img.pixels[i * 4 + 3] = px[i].a;
  }
  return img;
}

}  // namespace

ImageRGBA read_exr(const std::filesystem::path& path, std::string* colour_space, std::optional<uint32_t>* timecode_bcd) {
  try {
    Imf::RgbaInputFile file(path.string().c_str());
    return read_rgba(file, colour_space, timecode_bcd);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path.string() + ": cannot read the EXR texture: " + e.what());
  }
}

ImageRGBA read_exr_bytes(const std::string& bytes, const std::string& name, std::string* colour_space,
                         std::optional<uint32_t>* timecode_bcd) {
  try {
    MemoryIStream in(bytes, name);
    Imf::RgbaInputFile file(in);
    return read_rgba(file, colour_space, timecode_bcd);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(name + ": cannot read the EXR texture: " + e.what());
  }
}

}  // namespace faceover::model
