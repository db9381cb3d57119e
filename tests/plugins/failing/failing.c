/* failing — a VSP test plugin (C99) whose process() fails on chosen ticks.
 *
 * On a tick where tick_index % fail_every == fail_phase it first scribbles an
 * opaque red layer and a bogus face record (so a host that used them would show
 * it), then returns VSP_ERR_NOT_READY (or VSP_ERR_IO with fail_io = true). On every
 * other tick it writes a uniform premultiplied layer (0.1, 0.2, 0.3, 0.5) and a
 * tracked face record with FAP 3 = tick_index.
 * Parameters: fail_every int 1..1000 (default 2), fail_phase int 0..999 (default 1),
 * fail_io bool (default false).
 */
#include <stdlib.h>
#include <string.h>

#include <vsp/vsp_plugin.h>

typedef struct VspInstance_ {
  uint32_t width, height;
  int64_t every, phase;
  int io;
} FailingInstance;

static VspHostApi g_host;

static const VspParamInfo kParams[] = {
    {sizeof(VspParamInfo), VSP_PARAM_INT, "fail_every", "Fail every", "Period of failing ticks, in ticks.", 1, 1000, 2, "", 0, 0},
    {sizeof(VspParamInfo), VSP_PARAM_INT, "fail_phase", "Fail phase", "tick_index % fail_every that fails.", 0, 999, 1, "", 0, 0},
    {sizeof(VspParamInfo), VSP_PARAM_BOOL, "fail_io", "Fail with IO", "Return VSP_ERR_IO instead of VSP_ERR_NOT_READY.", 0, 1, 0, "", 0, 0},
};

static VspResult create(const VspInstanceDesc *desc, VspInstance *out) {
  FailingInstance *p;
  if (desc == NULL || out == NULL || desc->struct_size < sizeof(VspInstanceDesc)) return VSP_ERR_INVALID_ARG;
  p = (FailingInstance *)calloc(1, sizeof *p);
  if (p == NULL) return VSP_ERR_OUT_OF_MEMORY;
  p->width = desc->width;
  p->height = desc->height;
  p->every = 2;
  p->phase = 1;
  *out = p;
  return VSP_OK;
}

static void destroy(VspInstance inst) { free(inst); }

static VspResult set_param(VspInstance p, uint32_t index, const VspParamValue *v) {
  if (p == NULL || v == NULL || index >= 3 || v->type != kParams[index].type) return VSP_ERR_INVALID_ARG;
  if (v->i < (int64_t)kParams[index].min_value || v->i > (int64_t)kParams[index].max_value) return VSP_ERR_OUT_OF_RANGE;
  if (index == 0) p->every = v->i;
  if (index == 1) p->phase = v->i;
  if (index == 2) p->io = v->i != 0;
  return VSP_OK;
}

static VspResult get_info(VspInstance p, VspInstanceInfo *info) {
  if (p == NULL || info == NULL) return VSP_ERR_INVALID_ARG;
  info->latency_frames = 0;
  return VSP_OK;
}

static void fill(VspLayer *layer, float r, float g, float b, float a) {
  uint32_t x, y;
  for (y = 0; y < layer->height; ++y) {
    float *row = (float *)((char *)layer->pixels + (int64_t)y * layer->row_bytes);
    for (x = 0; x < layer->width; ++x) {
      row[4 * x] = r;
      row[4 * x + 1] = g;
      row[4 * x + 2] = b;
      row[4 * x + 3] = a;
    }
  }
}

static VspResult process(VspInstance p, const VspTick *tick, const VspImage *programme, VspLayer *layer,
                         VspFaceFrame *face) {
  (void)programme;
  if (p == NULL || tick == NULL || layer == NULL || face == NULL) return VSP_ERR_INVALID_ARG;
  if ((int64_t)(tick->tick_index % (uint64_t)p->every) == p->phase) {
    fill(layer, 1, 0, 0, 1);
    face->tracked = 1;
    face->confidence = 1;
    face->fap_mask[0] = ~(uint64_t)0;
    if (g_host.log) g_host.log(g_host.ctx, VSP_LOG_WARNING, "failing: failing this tick on purpose");
    return p->io ? VSP_ERR_IO : VSP_ERR_NOT_READY;
  }
  fill(layer, 0.1f, 0.2f, 0.3f, 0.5f);
  face->timecode = tick->timecode;
  face->tracked = 1;
  face->confidence = 0.5f;
  face->fap_mask[0] = (uint64_t)1 << 2;
  face->values[2] = (float)tick->tick_index;
  return VSP_OK;
}

static void unload(void) {}

static const VspPluginApi kApi = {sizeof(VspPluginApi), VSP_ABI_VERSION, "tv.faceover.test.failing", "Failing test plugin",
                                  1, 0, 0, 3, kParams, create, destroy, set_param, get_info, process, unload};

VSP_EXPORT VspResult vsp_plugin_get_api(uint32_t host_abi_version, const VspHostApi *host, const VspPluginApi **out_api) {
  if (out_api == NULL || host == NULL) return VSP_ERR_INVALID_ARG;
  if (VSP_ABI_VERSION_MAJOR(host_abi_version) != VSP_ABI_MAJOR) return VSP_ERR_VERSION;
  g_host = *host;
  *out_api = &kApi;
  return VSP_OK;
}
