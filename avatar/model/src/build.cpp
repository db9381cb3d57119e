// The modelling chain (paper §2) end to end.
#include "faceover/model/build.h"

#include <chrono>
#include <sstream>

#include "faceover/model/package.h"
#include "faceover/support/error.h"

namespace faceover::model {
namespace {
void say(const Progress& p, const std::string& line) {
  if (p) p(line);
}
}  // namespace

BuiltAvatar build_avatar(const Head& generic, const Markup& markup, const ImageRGBA& front_photo,
                         const ImageRGBA& side_photo, const BuildOptions& options, const Progress& progress) {
  if (front_photo.width_px != markup.front.width_px || front_photo.height_px != markup.front.height_px)
    throw Error("front photo is " + std::to_string(front_photo.width_px) + "x" + std::to_string(front_photo.height_px) +
                " but the mark-up says " + std::to_string(markup.front.width_px) + "x" + std::to_string(markup.front.height_px));
  if (side_photo.width_px != markup.side.width_px || side_photo.height_px != markup.side.height_px)
    throw Error("side photo is " + std::to_string(side_photo.width_px) + "x" + std::to_string(side_photo.height_px) +
                " but the mark-up says " + std::to_string(markup.side.width_px) + "x" + std::to_string(markup.side.height_px));
  RbfOptions rbf = options.rbf;
  TextureOptions texture = options.texture;
  if (!rbf.cancel) rbf.cancel = options.cancel;
  if (!texture.cancel) texture.cancel = options.cancel;
  BuiltAvatar out;
  throw_if_cancelled(options.cancel, "the feature points");
  out.features = feature_points(markup, generic);
  {
    std::ostringstream os;
    os << "feature points: " << out.features.head_space.size() << " FDPs in 3-D; side->front scale "
       << out.features.projection.k_side_to_front << ", " << out.features.projection.scale * 1000.0f << " mm per front pixel";
    say(progress, os.str());
  }
  throw_if_cancelled(options.cancel, "the RBF conformance");
  Conformed c = conform(generic, out.features.head_space, rbf);
  say(progress, "conformed: " + std::to_string(c.field.centre_count()) + " RBF centres (39 FDPs + 4 neck ring), " +
                    std::to_string(c.head.part(Part::Skin).mesh.positions.size()) + " skin vertices moved");
  out.head = std::move(c.head);
  out.head.texture = pelted_texture(out.head, generic, front_photo, side_photo, out.features.projection, texture);
  say(progress, "texture: " + std::to_string(out.head.texture.width_px) + "x" + std::to_string(out.head.texture.height_px) +
                    " pelted from front and side");
  return out;
}

BuiltAvatar build_avatar_package(const BuildFiles& files, const BuildOptions& options, const Progress& progress) {
  const colour::ColourConfig cfg = colour::ColourConfig::resolve(files.ocio_config);
  const Markup markup = load_markup(files.markup);
  say(progress, "mark-up: " + files.markup.string() + " (" + std::to_string(front_marked_fdps().size()) + " front, " +
                    std::to_string(side_marked_fdps().size()) + " side points)");
  cfg.require_colour_space(markup.colour_space);
  const ImageRGBA front = load_photo(files.front, markup.colour_space, cfg);
  const ImageRGBA side = load_photo(files.side, markup.colour_space, cfg);
  if (front.width_px != markup.front.width_px || front.height_px != markup.front.height_px)
    throw Error(files.front.string() + ": the photo is " + std::to_string(front.width_px) + "x" + std::to_string(front.height_px) +
                " but " + files.markup.string() + " marks a " + std::to_string(markup.front.width_px) + "x" +
                std::to_string(markup.front.height_px) + " front image");
  if (side.width_px != markup.side.width_px || side.height_px != markup.side.height_px)
    throw Error(files.side.string() + ": the photo is " + std::to_string(side.width_px) + "x" + std::to_string(side.height_px) +
                " but " + files.markup.string() + " marks a " + std::to_string(markup.side.width_px) + "x" +
                std::to_string(markup.side.height_px) + " side image");
  say(progress, "photos: " + files.front.string() + ", " + files.side.string() + " (" + markup.colour_space + " -> " +
                    cfg.working_space() + ")");
  say(progress, "generic head: generating");
  throw_if_cancelled(options.cancel, "the generic head");
  const Head generic = generate_generic_head();
  BuiltAvatar built = build_avatar(generic, markup, front, side, options, progress);
  throw_if_cancelled(options.cancel, "the package");
  PackageInfo info;
  info.name = files.name;
  info.texture_colour_space = cfg.working_space();
  write_package(files.out_dir, built.head, info);
  say(progress, "package: " + files.out_dir.string());
  return built;
}

}  // namespace faceover::model
