#include "faceover/colour/colour.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "faceover/support/error.h"

namespace OCIO = OCIO_NAMESPACE;

namespace faceover::colour {
namespace detail {
extern const char* const kDefaultConfigText;
}

struct ColourConfig::Impl {
  OCIO::ConstConfigRcPtr config;
  std::string source;
};

struct Processor::Impl {
  OCIO::ConstCPUProcessorRcPtr cpu;
  bool no_op = false;
};

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + ("'" + n + "'");
  return out;
}

}  // namespace

ColourConfig::ColourConfig(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

const std::string& ColourConfig::default_config_text() {
  static const std::string text(detail::kDefaultConfigText);
  return text;
}

ColourConfig ColourConfig::load(const std::string& path_or_uri) {
  auto impl = std::make_shared<Impl>();
  impl->source = path_or_uri;
  try {
    if (path_or_uri == kDefaultConfigUri) {
      std::istringstream in(default_config_text());
      impl->config = OCIO::Config::CreateFromStream(in);
    } else {
      impl->config = OCIO::Config::CreateFromFile(path_or_uri.c_str());
    }
    impl->config->validate();
  } catch (const OCIO::Exception& e) {
    throw Error("OCIO config '" + path_or_uri + "': " + e.what());
  }
  return ColourConfig(std::move(impl));
}

ColourConfig ColourConfig::resolve(const std::optional<std::string>& explicit_path) {
  if (explicit_path && !explicit_path->empty()) return load(*explicit_path);
  if (const char* env = std::getenv("OCIO"); env && *env) return load(env);
  return load(kDefaultConfigUri);
}

const std::string& ColourConfig::source() const { return impl_->source; }

std::string ColourConfig::working_space() const {
  auto cs = impl_->config->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
  if (!cs) throw Error("OCIO config '" + impl_->source + "' has no scene_linear role");
  return cs->getName();
}

std::vector<std::string> ColourConfig::colour_spaces() const {
  std::vector<std::string> out;
  const auto& c = impl_->config;
  for (int i = 0; i < c->getNumColorSpaces(); ++i) out.emplace_back(c->getColorSpaceNameByIndex(i));
  return out;
}

std::vector<std::string> ColourConfig::displays() const {
  std::vector<std::string> out;
  const auto& c = impl_->config;
  for (int i = 0; i < c->getNumDisplays(); ++i) out.emplace_back(c->getDisplay(i));
  return out;
}

std::vector<std::string> ColourConfig::views(const std::string& display) const {
  const auto all = displays();
  if (std::find(all.begin(), all.end(), display) == all.end())
    throw Error("OCIO config '" + impl_->source + "': unknown display '" + display + "'; valid displays: " +
                join(all));
  std::vector<std::string> out;
  const auto& c = impl_->config;
  for (int i = 0; i < c->getNumViews(display.c_str()); ++i) out.emplace_back(c->getView(display.c_str(), i));
  return out;
}

std::string ColourConfig::default_display() const { return impl_->config->getDefaultDisplay(); }

std::string ColourConfig::default_view(const std::string& display) const {
  (void)views(display);  // validates the display name
  return impl_->config->getDefaultView(display.c_str());
}

void ColourConfig::require_colour_space(const std::string& name) const {
  // Roles (scene_linear, data, ...) resolve to a colour space too; accept them.
  if (!impl_->config->getColorSpace(name.c_str()))
    throw Error("OCIO config '" + impl_->source + "': unknown colour space '" + name +
                "'; valid colour spaces: " + join(colour_spaces()));
}

Processor::Processor(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}


Processor ColourConfig::processor(const std::string& src, const std::string& dst) const {
  require_colour_space(src);
  require_colour_space(dst);
  auto p = std::make_shared<Processor::Impl>();
  try {
    auto proc = impl_->config->getProcessor(src.c_str(), dst.c_str());
    p->no_op = proc->isNoOp();
    p->cpu = proc->getDefaultCPUProcessor();
  } catch (const OCIO::Exception& e) {
    throw Error("OCIO config '" + impl_->source + "': cannot convert '" + src + "' to '" + dst + "': " + e.what());
  }
  return Processor(std::move(p));
}

Processor ColourConfig::display_view(const std::string& src, const std::string& display,
                                     const std::string& view) const {
  require_colour_space(src);
  const auto valid_views = views(display);
  if (std::find(valid_views.begin(), valid_views.end(), view) == valid_views.end())
    throw Error("OCIO config '" + impl_->source + "': display '" + display + "' has no view '" + view +
                "'; valid views: " + join(valid_views));
  auto p = std::make_shared<Processor::Impl>();
  try {
    auto dvt = OCIO::DisplayViewTransform::Create();
    dvt->setSrc(src.c_str());
    dvt->setDisplay(display.c_str());
    dvt->setView(view.c_str());
    auto proc = impl_->config->getProcessor(dvt);
    p->no_op = proc->isNoOp();
    p->cpu = proc->getDefaultCPUProcessor();
  } catch (const OCIO::Exception& e) {
    throw Error("OCIO config '" + impl_->source + "': cannot build display '" + display + "' view '" + view +
                "': " + e.what());
  }
  return Processor(std::move(p));
}

void Processor::apply(float* pixels, int width, int height, int channels, std::ptrdiff_t row_bytes) const {
  if (channels != 3 && channels != 4) throw Error("colour: images must have 3 or 4 channels, got " + std::to_string(channels));
  if (width <= 0 || height <= 0 || impl_->no_op) return;
  const std::ptrdiff_t px_bytes = static_cast<std::ptrdiff_t>(sizeof(float)) * channels;
  OCIO::PackedImageDesc desc(pixels, width, height, channels, OCIO::BIT_DEPTH_F32, sizeof(float), px_bytes,
                             row_bytes ? row_bytes : px_bytes * width);
  impl_->cpu->apply(desc);
}

void Processor::apply_rgb(float rgb[3]) const {
  if (!impl_->no_op) impl_->cpu->applyRGB(rgb);
}

bool Processor::is_no_op() const { return impl_->no_op; }

}  // namespace faceover::colour
