// faceover/model/build.h — the whole modelling chain of paper §2 in one call: mark-up
// -> 3-D feature points -> RBF conformance -> pelted texture -> avatar package.
//
// Threading: one build at a time per thread (it creates an EGL context). Errors:
// faceover::Error naming the file at fault.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "faceover/colour/colour.h"
#include "faceover/model/conform.h"
#include "faceover/model/features.h"
#include "faceover/model/head.h"
#include "faceover/model/markup.h"
#include "faceover/model/texture.h"

namespace faceover::model {

/// Receives one human-readable line per stage ("conforming: 43 centres ...").
using Progress = std::function<void(const std::string& line)>;

struct BuildOptions {
  RbfOptions rbf;
  TextureOptions texture;
  /// Polled between stages and, through rbf.cancel and texture.cancel (set from it when
  /// they are empty), inside the long ones; true stops the build with BuildCancelled
  /// (cancel.h) and build_avatar_package writes nothing.
  CancelCheck cancel;
};

struct BuiltAvatar {
  Head head;
  FeaturePoints features;
};

/// Conforms `generic` to the mark-up and textures it from the photos (already in
/// the working space; their sizes must match the mark-up's).
BuiltAvatar build_avatar(const Head& generic, const Markup& markup, const ImageRGBA& front_photo,
                         const ImageRGBA& side_photo, const BuildOptions& options = {},
                         const Progress& progress = {});

struct BuildFiles {
  std::filesystem::path front, side, markup, out_dir;
  std::optional<std::string> ocio_config;  ///< else $OCIO, else the default config
  std::string name = "avatar";
};

/// Reads the files, builds, writes the package. Returns the built head.
BuiltAvatar build_avatar_package(const BuildFiles& files, const BuildOptions& options = {},
                                 const Progress& progress = {});

}  // namespace faceover::model
