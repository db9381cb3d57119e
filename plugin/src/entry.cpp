// Temporary: replaced by the real entry point in the next commit.
#include <vsp/vsp_plugin.h>
extern "C" VSP_EXPORT VspResult vsp_plugin_get_api(uint32_t, const VspHostApi*, const VspPluginApi**) {
  return VSP_ERR_UNSUPPORTED;
}
