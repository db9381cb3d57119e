#include <cstdio>
#include <string>

#include "faceover/colour/colour.h"
#include "instance.h"

namespace faceover::plugin {
namespace {
// Written only by set_host (see its comment); read-only while instances exist.
VspLogFn g_log = nullptr;
VspHostContext g_ctx = nullptr;
std::string g_ocio_config = faceover::colour::kDefaultConfigUri;
std::string g_working_space;
}  // namespace

void set_host(const VspHostApi* host) {
  g_log = nullptr;
  g_ctx = nullptr;
  g_ocio_config = faceover::colour::kDefaultConfigUri;
  g_working_space.clear();
  if (!host) return;
  if (VSP_HAS_FIELD(host, VspHostApi, log)) {
    g_log = host->log;
    g_ctx = host->ctx;
  }
  if (VSP_HAS_FIELD(host, VspHostApi, ocio_config) && host->ocio_config && *host->ocio_config)
    g_ocio_config = host->ocio_config;
  if (VSP_HAS_FIELD(host, VspHostApi, working_colourspace) && host->working_colourspace)
    g_working_space = host->working_colourspace;
}

void host_log(uint32_t level, const std::string& message) {
  if (g_log) g_log(g_ctx, level, message.c_str());
  else std::fprintf(stderr, "faceover: %s\n", message.c_str());
}

std::string host_ocio_config() { return g_ocio_config; }
std::string host_working_space() { return g_working_space; }

}  // namespace faceover::plugin
