/* truncated — a VSP test "plugin" whose API table claims a struct_size that ends
 * before `unload` (as a table from a hypothetical pre-1.0 draft would). The host must
 * refuse it from struct_size alone, before reading the missing field. */
#include <stddef.h>

#include <vsp/vsp_plugin.h>

static const VspPluginApi kApi = {offsetof(VspPluginApi, unload), VSP_ABI_VERSION, "tv.faceover.test.truncated",
                                  "Truncated table", 1, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL};

VSP_EXPORT VspResult vsp_plugin_get_api(uint32_t host_abi_version, const VspHostApi *host, const VspPluginApi **out_api) {
  (void)host;
  if (out_api == NULL) return VSP_ERR_INVALID_ARG;
  if (VSP_ABI_VERSION_MAJOR(host_abi_version) != VSP_ABI_MAJOR) return VSP_ERR_VERSION;
  *out_api = &kApi;
  return VSP_OK;
}
