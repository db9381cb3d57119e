/* notaplugin — a valid shared object without the VSP entry symbol: the host must
 * refuse it with "no entry symbol". */
#include <vsp/vsp_plugin.h>

VSP_EXPORT int faceover_not_a_plugin(void);
VSP_EXPORT int faceover_not_a_plugin(void) { return 42; }
