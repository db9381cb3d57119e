#include "pipeline.h"

namespace faceover::plugin {

struct Pipeline::Impl {
  Settings settings;
};

Pipeline::Pipeline(const VspInstanceDesc&, const Settings& settings) : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
}
Pipeline::~Pipeline() = default;
void Pipeline::update_live_settings(const Settings& settings) { impl_->settings = settings; }
uint32_t Pipeline::latency_frames() const { return 0; }
VspResult Pipeline::process(const VspTick&, VspLayer&, VspFaceFrame&) { return VSP_OK; }

}  // namespace faceover::plugin
