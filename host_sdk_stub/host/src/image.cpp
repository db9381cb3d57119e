#include "faceover/host/image.h"

#include <algorithm>

namespace faceover::host {

ImageRGBA::ImageRGBA(int width, int height, float r, float g, float b, float a)
    : width_px(width), height_px(height), pixels(static_cast<size_t>(width) * height * 4) {
  fill(r, g, b, a);
}

void ImageRGBA::fill(float r, float g, float b, float a) {
  for (size_t i = 0; i < pixels.size(); i += 4) {
    pixels[i] = r;
    pixels[i + 1] = g;
    pixels[i + 2] = b;
    pixels[i + 3] = a;
  }
}

VspLayer ImageRGBA::as_layer(const std::string& colourspace) {
  VspLayer l{};
  l.struct_size = sizeof(l);
  l.format = VSP_PIX_RGBA32F;
  l.width = static_cast<uint32_t>(width_px);
  l.height = static_cast<uint32_t>(height_px);
  l.pixels = pixels.data();
  l.row_bytes = row_bytes();
  l.colourspace = colourspace.c_str();
  return l;
}

VspImage ImageRGBA::as_image(const std::string& colourspace) const {
  VspImage im{};
  im.struct_size = sizeof(im);
  im.format = VSP_PIX_RGBA32F;
  im.width = static_cast<uint32_t>(width_px);
  im.height = static_cast<uint32_t>(height_px);
  im.pixels = pixels.data();
  im.row_bytes = row_bytes();
  im.colourspace = colourspace.c_str();
  return im;
}

}  // namespace faceover::host
