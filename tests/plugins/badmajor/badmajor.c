/* badmajor — a VSP test "plugin" that claims ABI major 2. It does not check the
 * host's version and returns VSP_OK with a table whose abi_version is 2.0, so the
 * host's own major check is what must refuse it. Nothing in the table is callable:
 * a host that called it would crash the test. */
#include <stddef.h>

#include <vsp/vsp_plugin.h>

static const VspPluginApi kApi = {sizeof(VspPluginApi), (2u << 16) | 0u, "tv.faceover.test.badmajor",
                                  "ABI 2 plugin", 2, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL};

VSP_EXPORT VspResult vsp_plugin_get_api(uint32_t host_abi_version, const VspHostApi *host, const VspPluginApi **out_api) {
  (void)host_abi_version;
  (void)host;
  if (out_api == NULL) return VSP_ERR_INVALID_ARG;
  *out_api = &kApi;
  return VSP_OK;
}
