// One faceover instance: the C++ object behind a VspInstance handle.
//
// The host's thread calls process() once per tick; the pipeline's own threads
// (capture, tracking) never touch the layer or the face record. Nothing here
// throws across the boundary: entry.cpp catches everything.
#pragma once

#include <memory>
#include <string>

#include <vsp/vsp_plugin.h>

#include "params.h"

namespace faceover::plugin {

/// Logs through the host's callback (set once by vsp_plugin_get_api); thread-safe.
void host_log(uint32_t level, const std::string& message);

class Pipeline;

class Instance {
 public:
  explicit Instance(const VspInstanceDesc& desc);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VspResult set_param(uint32_t index, const VspParamValue& value);
  VspResult get_info(VspInstanceInfo& info);
  VspResult process(const VspTick& tick, const VspImage* programme, VspLayer& layer, VspFaceFrame& face);

 private:
  VspInstanceDesc desc_;
  Settings settings_;
  bool restart_pending_ = true;  // a RESTART parameter changed: rebuild before the next tick
  std::unique_ptr<Pipeline> pipeline_;
};

}  // namespace faceover::plugin
