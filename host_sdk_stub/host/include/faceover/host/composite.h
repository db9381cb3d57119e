// faceover/host/composite.h — the premultiplied "over" in linear light.
//
// out = layer + plate * (1 - layer.a), for R, G, B and A alike (Porter-Duff over
// with premultiplied alpha). Both inputs must be in the same scene-linear working
// space; that is why the plate is converted by OCIO before it gets here and why
// nothing display-referred is ever blended. Values are not clamped: scene-linear
// light above 1.0 is legal.
//
// Errors: faceover::Error if the sizes differ. Pure; thread-safe on distinct outputs.
#pragma once

#include <string>

#include "faceover/host/image.h"

namespace faceover::host {

/// Writes layer over plate into `out` (resized to match; may alias neither input).
void composite_over(const ImageRGBA& layer, const ImageRGBA& plate, ImageRGBA& out);

/// Checks the ABI's pixel rules for a layer: every value finite, alpha in [0, 1], RGB
/// exactly 0 where alpha is 0. Returns "" if they hold, else what is wrong at the first
/// bad pixel ("alpha outside [0, 1] at pixel (x, y)"). The host drops a layer that
/// breaks them rather than compositing garbage.
std::string layer_rule_violation(const ImageRGBA& layer);

}  // namespace faceover::host
