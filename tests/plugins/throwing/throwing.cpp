// throwing — a C++ VSP test plugin whose process() throws inside on odd ticks and
// catches at the boundary, returning VSP_ERR_INTERNAL with the message logged: the
// pattern every C++ plugin's entry points follow (no exception crosses the ABI).
// Before throwing it has already scribbled an opaque green layer, so a host that
// composited it anyway would show it. Even ticks write a uniform layer
// (0.05, 0.1, 0.15, 0.25). No parameters.
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <vsp/vsp_plugin.h>

struct VspInstance_ {
  uint32_t width = 0, height = 0;
};

namespace {

VspHostApi g_host{};

void log_msg(uint32_t level, const std::string& msg) {
  if (g_host.log != nullptr) g_host.log(g_host.ctx, level, msg.c_str());
}

// Every entry point goes through this: C++ inside, a result code outside.
template <typename F>
VspResult guarded(const char* call, F&& f) noexcept {
  try {
    return f();
  } catch (const std::exception& e) {
    try {
      log_msg(VSP_LOG_ERROR, std::string("throwing: ") + call + ": " + e.what());
    } catch (...) {
    }
    return VSP_ERR_INTERNAL;
  } catch (...) {
    return VSP_ERR_INTERNAL;
  }
}

void fill(VspLayer* layer, float r, float g, float b, float a) {
  for (uint32_t y = 0; y < layer->height; ++y) {
    auto* row = reinterpret_cast<float*>(static_cast<char*>(layer->pixels) + static_cast<int64_t>(y) * layer->row_bytes);
    for (uint32_t x = 0; x < layer->width; ++x) {
      row[4 * x] = r;
      row[4 * x + 1] = g;
      row[4 * x + 2] = b;
      row[4 * x + 3] = a;
    }
  }
}

VspResult create(const VspInstanceDesc* desc, VspInstance* out) {
  return guarded("create", [&] {
    if (desc == nullptr || out == nullptr) return VSP_ERR_INVALID_ARG;
    auto inst = std::make_unique<VspInstance_>();
    inst->width = desc->width;
    inst->height = desc->height;
    *out = inst.release();
    return VSP_OK;
  });
}

void destroy(VspInstance inst) { delete inst; }

VspResult set_param(VspInstance, uint32_t, const VspParamValue*) { return VSP_ERR_INVALID_ARG; }

VspResult get_info(VspInstance inst, VspInstanceInfo* info) {
  return guarded("get_info", [&] {
    if (inst == nullptr || info == nullptr) return VSP_ERR_INVALID_ARG;
    info->latency_frames = 1;
    return VSP_OK;
  });
}

VspResult process(VspInstance inst, const VspTick* tick, const VspImage*, VspLayer* layer, VspFaceFrame* face) {
  return guarded("process", [&] {
    if (inst == nullptr || tick == nullptr || layer == nullptr || face == nullptr) return VSP_ERR_INVALID_ARG;
    if (tick->tick_index % 2 == 1) {
      fill(layer, 0, 1, 0, 1);
      face->tracked = 1;
      throw std::runtime_error("simulated failure on tick " + std::to_string(tick->tick_index));
    }
    fill(layer, 0.05f, 0.1f, 0.15f, 0.25f);
    face->timecode = tick->timecode;
    face->tracked = 1;
    face->confidence = 0.25f;
    return VSP_OK;
  });
}

void unload() {}

const VspPluginApi kApi = {sizeof(VspPluginApi), VSP_ABI_VERSION, "tv.faceover.test.throwing", "Throwing test plugin",
                           1, 0, 0, 0, nullptr, create, destroy, set_param, get_info, process, unload};

}  // namespace

extern "C" VSP_EXPORT VspResult vsp_plugin_get_api(uint32_t host_abi_version, const VspHostApi* host,
                                                   const VspPluginApi** out_api) {
  return guarded("vsp_plugin_get_api", [&] {
    if (out_api == nullptr || host == nullptr) return VSP_ERR_INVALID_ARG;
    if (VSP_ABI_VERSION_MAJOR(host_abi_version) != VSP_ABI_MAJOR) return VSP_ERR_VERSION;
    g_host = *host;
    *out_api = &kApi;
    return VSP_OK;
  });
}
