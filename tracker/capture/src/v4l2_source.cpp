#include "faceover/support/error.h"
#include "sources.h"
namespace faceover::capture::detail {
std::unique_ptr<Source> open_v4l2_source(const SourceSpec& spec, const OpenOptions&) {
  throw Error("capture spec '" + spec.text + "': v4l2 sources are not built yet");
}
}  // namespace faceover::capture::detail
