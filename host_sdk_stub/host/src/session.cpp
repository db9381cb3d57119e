#include "faceover/host/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <cstring>
#include <thread>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "faceover/boundary/timecode.h"
#include "faceover/host/clock.h"
#include "faceover/host/composite.h"
#include "faceover/host/display_lut.h"
#include "faceover/host/output_workers.h"
#include "faceover/host/exr_output.h"
#include "faceover/host/image.h"
#include "faceover/host/layer.h"
#include "faceover/host/plate.h"
#include "faceover/host/sidecar.h"
#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::host {
namespace {

int preview_fourcc(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".avi") return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  if (ext == ".mp4" || ext == ".mov" || ext == ".m4v" || ext == ".mkv") return cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  throw Error("--preview '" + path + "': unsupported container (use .mp4, .mov, .mkv or .avi)");
}

}  // namespace

ColourChoice resolve_colour_choice(const HostOptions& options, const colour::ColourConfig& config) {
  ColourChoice c;
  c.working_space = options.working_space.value_or(config.working_space());
  config.require_working_space(c.working_space);  // a data or display space cannot blend
  if (options.plate_colourspace) config.require_colour_space(*options.plate_colourspace);
  c.display = options.display.value_or(config.default_display());
  c.view = options.view.value_or(config.default_view(c.display));
  // Making the processor checks the display and the view and lists the valid names.
  (void)config.display_view(c.working_space, c.display, c.view);
  return c;
}

namespace {

// One layer of the run and its per-tick state.
struct LayerSlot {
  const Plugin* plugin = nullptr;
  std::unique_ptr<Instance> instance;
  Layer layer;
  FrameRecord record;
  LayerSummary summary;
  std::string name;  // "layer 2 (tv.faceover.faceover)" in logs
};

std::string tick_text(const VspTick& tick, const Timecode& tc) {
  return "tick " + std::to_string(tick.tick_index) + " (" + tc.to_string() + ")";
}

}  // namespace

struct Session::Impl {
  const HostOptions& options;
  const ColourChoice& colour;
  Logger& logger;
  std::unique_ptr<Plate> plate;
  RunSummary summary;
  int w = 0, h = 0;
  std::vector<LayerSlot> layers;
  uint64_t plate_delay = 0;
  const ImageRGBA* held_plate = nullptr;

  std::optional<FaceSidecar> sidecar;
  std::vector<std::unique_ptr<FaceSidecar>> extra_sidecars;  // layers 2.. : faces_layerN.jsonl
  std::filesystem::path out_dir;
  ExrSettings exr;
  std::string last_write_error;  // record worker only
  uint64_t write_failures = 0;   // record worker only
  cv::VideoWriter preview;
  std::optional<DisplayLut> to_display;
  std::filesystem::path png_dir;
  std::optional<Clock> clock;
  cv::Mat bgr8;  // the monitor worker's
  std::unique_ptr<OutputWorkers> workers;
  uint64_t work_ns_total = 0, work_ns_max = 0;
  // --tick-log: one row per tick, kept in memory and written at the end (never on the tick).
  struct TickTiming {
    uint64_t lateness_ns, process_ns, own_ns;
    bool dropped;
  };
  std::vector<TickTiming> tick_log;

  Impl(const HostOptions& o, const colour::ColourConfig& config, const ColourChoice& c, const std::vector<PluginLayer>& pl,
       Logger& lg)
      : options(o), colour(c), logger(lg) {
    if (pl.empty()) throw Error("vshost: no plugin layer");
    plate = open_plate(PlateSpec{options.plate, options.plate_colourspace}, config, colour.working_space);
    summary.width_px = w = options.width_px.value_or(plate->native_width_px());
    summary.height_px = h = options.height_px.value_or(plate->native_height_px());
    logger.info("plate: " + (options.plate ? *options.plate : std::string("generated studio gradient")) + " (" +
                plate->colourspace() + " -> " + colour.working_space + "), output " + std::to_string(w) + "x" +
                std::to_string(h) + " at " + options.rate.to_string() + " fps from " + options.start.to_string());
    create_instances(pl);
    open_outputs(config);
    clock.emplace(options.start, options.realtime);
    if (options.tick_log_path) {
      try {
        require_writable_file(*options.tick_log_path);  // fail before the run, not after it
      } catch (const std::exception& e) {
        throw Error("--tick-log: " + std::string(e.what()));
      }
    }
    if (options.tick_log_path) tick_log.reserve(static_cast<size_t>(std::min<uint64_t>(options.frames, 1u << 20)));
    start_workers();
    // The plate's first frame (a generated or still plate is made and converted here,
    // once) before the clock's first tick, so tick 0 does not pay for it and make tick 1
    // late (--tick-log showed tick 0's own work at 15 ms on a quiet machine).
    held_plate = &plate->next(w, h);
  }

  void create_instances(const std::vector<PluginLayer>& pl) {
    uint32_t max_latency = 0;
    for (size_t i = 0; i < pl.size(); ++i) {
      const Plugin& plugin = *pl[i].plugin;
      LayerSlot slot;
      slot.plugin = &plugin;
      slot.name = pl.size() == 1 ? "plugin " + plugin.id() : "layer " + std::to_string(i + 1) + " (" + plugin.id() + ")";
      VspInstanceDesc desc{};
      desc.struct_size = sizeof(desc);
      desc.width = static_cast<uint32_t>(w);
      desc.height = static_cast<uint32_t>(h);
      desc.rate_num = options.rate.num;
      desc.rate_den = options.rate.den;
      desc.drop_frame = options.rate.drop_frame ? 1u : 0u;
      // RGBA16F is offered only to a plugin built for ABI 1.1 or later; a 1.0 plugin
      // can only write float, so it gets float whatever was asked.
      LayerFormat format = options.layer_format;
      if (format == LayerFormat::rgba16f && VSP_ABI_VERSION_MINOR(plugin.abi_version()) < 1) {
        logger.info(slot.name + " implements VSP ABI 1.0: its layer is float, not the requested half");
        format = LayerFormat::rgba32f;
      }
      desc.layer_format = static_cast<uint32_t>(format);
      desc.pixel_aspect_num = options.pixel_aspect_num;
      desc.pixel_aspect_den = options.pixel_aspect_den;
      slot.instance = std::make_unique<Instance>(plugin, desc);
      for (const auto& a : pl[i].assignments) {
        const VspParamValue v = a.to_vsp();
        slot.instance->set_param(*a.spec, v);
        logger.info((pl.size() == 1 ? std::string() : slot.name + ": ") + "param " + a.spec->name + " = " + a.value_text());
      }
      const VspInstanceInfo info = slot.instance->info();
      logger.info((pl.size() == 1 ? std::string("plugin") : slot.name) + " declares a latency of " +
                  std::to_string(info.latency_frames) + " frame(s)");
      max_latency = std::max(max_latency, info.latency_frames);
      slot.layer = Layer(w, h, format);
      layers.push_back(std::move(slot));
      summary.layers.emplace_back();
    }
    // One plate under every layer: auto lines it up with the most latent one.
    plate_delay = options.plate_delay_auto ? max_latency : options.plate_delay_frames;
    if (plate_delay > 0) logger.info("plate delayed by " + std::to_string(plate_delay) + " frame(s)");
  }

  void open_outputs(const colour::ColourConfig& config) {
    if (options.out_dir) {
      out_dir = *options.out_dir;
      std::error_code ec;
      std::filesystem::create_directories(out_dir, ec);
      if (ec || !std::filesystem::is_directory(out_dir)) {
        throw Error("--out '" + out_dir.string() + "': cannot create the directory" + (ec ? ": " + ec.message() : ""));
      }
      size_t stale = 0;
      for (const auto& e : std::filesystem::directory_iterator(out_dir, ec)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("frame_", 0) == 0 && e.path().extension() == ".exr") ++stale;
      }
      if (stale > 0) {
        // Never delete what the operator may want; say that it is there.
        logger.warning("--out '" + out_dir.string() + "' already holds " + std::to_string(stale) +
                       " frame_*.exr file(s); this run overwrites frames 0.." + std::to_string(options.frames - 1) +
                       " and leaves any others as they are");
      }
    }
    if (options.sidecar_path || options.out_dir) {
      // --sidecar FILE, else DIR/faces.jsonl; layer k >= 2 beside it as <stem>_layer<k><ext>.
      const std::filesystem::path first = options.sidecar_path ? std::filesystem::path(*options.sidecar_path) : out_dir / "faces.jsonl";
      try {
        sidecar.emplace(first);
        for (size_t i = 1; i < layers.size(); ++i) {
          std::filesystem::path p = first;
          p.replace_filename(first.stem().string() + "_layer" + std::to_string(i + 1) + first.extension().string());
          extra_sidecars.push_back(std::make_unique<FaceSidecar>(p));
        }
      } catch (const Error& e) {
        throw Error(std::string(options.sidecar_path ? "--sidecar: " : "--out: ") + e.what());
      }
    }
    exr.compression = parse_exr_compression(options.exr_compression);
    if (options.out_dir && exr_compression_is_lossy(exr.compression)) {
      logger.warning(std::string("--exr-compression ") + exr_compression_name(exr.compression) +
                     " is LOSSY (DCT-based): the EXRs are not the exact composite and layer");
    }
    exr.chromaticities = chromaticities_for(colour.working_space);
    if (!exr.chromaticities) {
      // Any other scene-linear space: derived through the config's interchange roles.
      if (const auto c = config.chromaticities(colour.working_space))
        exr.chromaticities =
            Chromaticities{c->red_x, c->red_y, c->green_x, c->green_y, c->blue_x, c->blue_y, c->white_x, c->white_y};
    }
    exr.pixel_aspect = static_cast<float>(options.pixel_aspect_num) / static_cast<float>(options.pixel_aspect_den);
    if (options.out_dir && !exr.chromaticities) {
      logger.warning("no known chromaticities for working space '" + colour.working_space +
                     "'; EXR files carry no chromaticities attribute");
    }
    if (options.preview_path || options.png_dir) {
      to_display.emplace(config.display_view(colour.working_space, colour.display, colour.view));
      if (to_display->baked()) {
        logger.info("display transform baked into a per-channel table (exact for every half input)");
      } else {
        logger.info(to_display->why_not_baked() + "; the preview runs OCIO's CPU processor on the monitor thread");
      }
    }
    if (options.png_dir) {
      png_dir = *options.png_dir;
      std::error_code ec;
      std::filesystem::create_directories(png_dir, ec);
      if (ec || !std::filesystem::is_directory(png_dir)) {
        throw Error("--png '" + png_dir.string() + "': cannot create the directory" + (ec ? ": " + ec.message() : ""));
      }
    }
    if (options.preview_path) {
      if (!preview.open(*options.preview_path, preview_fourcc(*options.preview_path), options.rate.fps(), cv::Size(w, h))) {
        throw Error("--preview '" + *options.preview_path + "': OpenCV cannot open a video writer for it");
      }
      logger.info("preview: " + *options.preview_path + " through " + colour.display + " / " + colour.view);
    }
  }

  // process() of one layer and the checks on what came back; false = leave it out.
  bool run_layer(LayerSlot& slot, const VspTick& tick, const VspImage& programme, uint64_t& process_ns, uint64_t p0) {
    const std::string& ws = colour.working_space;
    FrameRecord& record = slot.record;
    record.tick_index = tick.tick_index;
    record.timecode = timecode_from_vsp(tick.timecode);
    std::memset(&record.face, 0, sizeof(record.face));
    record.face.struct_size = sizeof(VspFaceFrame);
    VspLayer vsp_layer = slot.layer.begin_tick(ws);
    record.plugin_result = slot.instance->process(tick, &programme, vsp_layer, record.face);
    process_ns += monotonic_now_ns() - p0;
    const std::string who = layers.size() == 1 ? std::string() : " " + slot.name;
    bool use = record.plugin_result == VSP_OK;
    if (!use) {
      logger.warning(tick_text(tick, record.timecode) + ":" + who + " process returned " +
                     vsp_result_name(record.plugin_result) + "; compositing the plate without " +
                     (layers.size() == 1 ? "a layer" : "this layer"));
    } else if (const std::string bad = slot.layer.end_tick(vsp_layer); !bad.empty()) {
      logger.warning(tick_text(tick, record.timecode) + ":" + who + " " + bad +
                     "; a failed process(), compositing the plate without " + (layers.size() == 1 ? "a layer" : "this layer"));
      use = false;
    } else if (const std::string broken = layer_rule_violation(slot.layer); !broken.empty()) {
      logger.warning("tick " + std::to_string(tick.tick_index) + ":" + who + " the layer breaks the ABI pixel rules (" +
                     broken + "); compositing the plate without it");
      use = false;
    }
    if (!use) {
      slot.layer.make_transparent();
      // Nothing the plugin wrote this tick is trusted: only the join key survives.
      std::memset(&record.face, 0, sizeof(record.face));
      record.face.struct_size = sizeof(VspFaceFrame);
      record.face.timecode = tick.timecode;
      ++slot.summary.failures;
    } else {
      const VspTimecode& ftc = record.face.timecode;
      const VspTimecode& ttc = tick.timecode;
      if (ftc.hours != ttc.hours || ftc.minutes != ttc.minutes || ftc.seconds != ttc.seconds || ftc.frames != ttc.frames) {
        logger.warning("tick " + std::to_string(tick.tick_index) + ":" + who +
                       " the face record is not stamped with the tick's timecode");
      }
      ++slot.summary.composited;
    }
    record.layer_composited = use;
    return use;
  }

  // The record worker: the EXR, then each layer's sidecar line of the same tick.
  void record_sink(const OutputFrame& f) {
    // A full or failing disk must not stop the programme: the tick goes on, the failure
    // is logged (the first, then each new reason) and counted, and the run exits
    // non-zero. The EXR is atomic and the sidecar cuts a torn line, so what was written
    // stays whole; a record is appended only after its frame exists. (Only this worker
    // touches the counters; finish() reads them after the workers drained.)
    try {
      if (options.out_dir && !f.records_only) {
        std::vector<ExrLayerPart> parts;
        for (size_t i = 0; i < f.layers.size(); ++i) parts.push_back({&f.layers[i], &f.records[i]});
        write_frame_exr(out_dir / exr_frame_name(f.tick_index), options.no_composite ? nullptr : &f.composite, parts, exr);
      }
      if (sidecar) {
        sidecar->append(f.records[0], f.host_time_ns);
        for (size_t i = 1; i < f.records.size(); ++i) extra_sidecars[i - 1]->append(f.records[i], f.host_time_ns);
      }
    } catch (const std::exception& e) {
      if (write_failures == 0 || last_write_error != e.what())
        logger.error("tick " + std::to_string(f.tick_index) + ": output not written: " + e.what() +
                     " (the run goes on; later failures of this kind are counted, not logged)");
      last_write_error = e.what();
      ++write_failures;
    }
  }

  // The monitor worker: the display-referred preview frame and PNG.
  void monitor_sink(const OutputFrame& f) {
    bgr8.create(h, w, CV_8UC3);
    if (options.no_composite) {
      // The first layer's fill over black: what a downstream keyer receives as fill.
      bgr8.setTo(cv::Scalar::all(0));
      const Layer& l = f.layers[0];
      const PixelRect& r = l.window();
      if (!r.empty()) {
        to_display->apply(l.row_f16(r.y) + 4 * r.x, r.width, r.height, static_cast<size_t>(w) * 4,
                          bgr8.ptr<uint8_t>(r.y) + 3 * r.x, bgr8.step[0]);
      }
    } else {
      to_display->apply(f.composite.row_f16(0), w, h, static_cast<size_t>(w) * 4, bgr8.ptr<uint8_t>(0), bgr8.step[0]);
    }
    if (options.preview_path) preview.write(bgr8);
    if (options.png_dir) {
      std::vector<uchar> png;
      if (!cv::imencode(".png", bgr8, png)) throw Error("--png: OpenCV cannot encode frame " + std::to_string(f.tick_index));
      std::string name = exr_frame_name(f.tick_index);
      name.replace(name.size() - 4, 4, ".png");
      write_file_atomic(png_dir / name, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    }
  }

  void start_workers() {
    OutputWorkers::Sink record, monitor;
    if (options.out_dir || sidecar) record = [this](const OutputFrame& f) { record_sink(f); };
    if (to_display) monitor = [this](const OutputFrame& f) { monitor_sink(f); };
    // Realtime: 4 frames (160 ms at 25 fps) of slack for a slow EXR before a drop, and the
    // writers at nice +10 so that, when the cores are short, they (not the tick) fall behind.
    // OpenEXR's compression pool is created on the record thread, so it inherits that.
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    workers = std::make_unique<OutputWorkers>(
        w, h, layers.size(), 4, options.realtime, std::move(record), std::move(monitor), options.realtime ? 10 : 0,
        [this, cores] {
          if (options.out_dir) set_exr_thread_count(cores);
        });
  }

  void step() {
    const VspTick tick = clock->next();
    const uint64_t t0 = monotonic_now_ns();
    uint64_t process_ns = 0;
    const uint64_t t = tick.tick_index;
    // The plate's first frame is held for plate_delay ticks, so from then on tick t shows
    // plate frame t - plate_delay under the layer the plugin made from the same moment.
    // (Frame 0 was read before the first tick.)
    if (t > plate_delay) held_plate = &plate->next(w, h);
    const ImageRGBA& plate_frame = *held_plate;
    const VspImage programme = vsp_image_view(plate_frame, colour.working_space);
    for (auto& slot : layers) {
      const uint64_t p0 = monotonic_now_ns();
      run_layer(slot, tick, programme, process_ns, p0);
    }
    OutputFrame* frame = workers->acquire();
    const bool dropped = frame == nullptr;
    if (frame == nullptr) {
      logger.warning(tick_text(tick, timecode_from_vsp(tick.timecode)) +
                     ": output frame dropped: the EXR/preview writers are behind (all frames queued); its sidecar "
                     "line is kept, flagged output_dropped");
      std::vector<FrameRecord> records;
      for (auto& slot : layers) {
        records.push_back(slot.record);
        records.back().output_dropped = true;
      }
      workers->submit_records_only(t, tick.host_time_ns, records);
    } else {
      frame->tick_index = t;
      frame->host_time_ns = tick.host_time_ns;
      std::vector<const Layer*> stack;
      for (size_t i = 0; i < layers.size(); ++i) {
        stack.push_back(&layers[i].layer);
        copy_window_as_half(layers[i].layer, frame->layers[i]);
        frame->records[i] = layers[i].record;
      }
      if (!options.no_composite) composite_to_half(plate_frame, stack, frame->composite);
      workers->submit(frame);
    }
    ++summary.ticks;
    const uint64_t own = monotonic_now_ns() - t0 - process_ns;
    work_ns_total += own;
    work_ns_max = std::max(work_ns_max, own);
    if (options.tick_log_path && tick_log.size() < tick_log.capacity())
      tick_log.push_back({clock->last_lateness_ns(), process_ns, own, dropped});
  }

  void write_tick_log() const {
    std::string csv = "tick,lateness_ms,process_ms,own_ms,output_dropped\n";
    char row[96];
    for (size_t i = 0; i < tick_log.size(); ++i) {
      const TickTiming& t = tick_log[i];
      std::snprintf(row, sizeof row, "%zu,%.3f,%.3f,%.3f,%d\n", i, static_cast<double>(t.lateness_ns) / 1e6,
                    static_cast<double>(t.process_ns) / 1e6, static_cast<double>(t.own_ns) / 1e6, t.dropped ? 1 : 0);
      csv += row;
    }
    try {
      write_file_atomic(*options.tick_log_path, csv);
    } catch (const std::exception& e) {
      throw Error("--tick-log: " + std::string(e.what()));
    }
    logger.info("tick log: " + *options.tick_log_path + " (" + std::to_string(tick_log.size()) + " tick(s))");
  }

  RunSummary finish() {
    workers->drain();
    summary.late_ticks = clock->late_ticks();
    summary.write_failures = write_failures;
    if (summary.write_failures > 0)
      logger.error(std::to_string(summary.write_failures) + " tick(s) could not be written");
    summary.dropped_outputs = workers->dropped();
    summary.tick_work_max_ns = work_ns_max;
    summary.tick_work_mean_ns = summary.ticks > 0 ? work_ns_total / summary.ticks : 0;
    summary.layers_composited = 0;
    summary.plugin_failures = 0;
    for (size_t i = 0; i < layers.size(); ++i) {
      summary.layers[i] = layers[i].summary;
      summary.layers_composited += layers[i].summary.composited;
      summary.plugin_failures += layers[i].summary.failures;
    }
    const std::string late =
        options.realtime ? ", " + std::to_string(summary.late_ticks) + " late, " + std::to_string(summary.dropped_outputs) +
                               " output frame(s) dropped"
                         : std::string();
    if (layers.size() == 1) {
      logger.info(std::to_string(summary.ticks) + " tick(s): " + std::to_string(summary.layers_composited) +
                  " with a layer, " + std::to_string(summary.plugin_failures) + " without" + late);
    } else {
      logger.info(std::to_string(summary.ticks) + " tick(s)" + late);
      for (const auto& l : layers) {
        logger.info(l.name + ": " + std::to_string(l.summary.composited) + " tick(s) composited, " +
                    std::to_string(l.summary.failures) + " without it");
      }
    }
    char work[160];
    std::snprintf(work, sizeof work, "tick thread's own work per tick (all but process()): mean %.2f ms, max %.2f ms",
                  static_cast<double>(summary.tick_work_mean_ns) / 1e6, static_cast<double>(summary.tick_work_max_ns) / 1e6);
    logger.info(work);
    for (const auto& [name, t] : {std::pair{"record (EXR + sidecar)", workers->record_timing()},
                                  std::pair{"monitor (preview/PNG)", workers->monitor_timing()}}) {
      if (t.frames == 0) continue;
      std::snprintf(work, sizeof work, "%s worker per frame: mean %.2f ms, max %.2f ms over %llu frame(s)", name,
                    static_cast<double>(t.total_ns) / static_cast<double>(t.frames) / 1e6,
                    static_cast<double>(t.max_ns) / 1e6, static_cast<unsigned long long>(t.frames));
      logger.info(work);
    }
    if (options.tick_log_path) write_tick_log();
    return summary;
  }
};

Session::Session(const HostOptions& options, const colour::ColourConfig& config, const ColourChoice& colour,
                 const std::vector<PluginLayer>& layers, Logger& logger)
    : impl_(std::make_unique<Impl>(options, config, colour, layers, logger)) {}

Session::~Session() = default;

bool Session::done() const { return impl_->summary.ticks >= impl_->options.frames; }

void Session::step() { impl_->step(); }

RunSummary Session::finish() { return impl_->finish(); }

RunSummary run_session(const HostOptions& options, const colour::ColourConfig& config, const ColourChoice& colour,
                       const std::vector<PluginLayer>& layers, Logger& logger) {
  Session session(options, config, colour, layers, logger);
  while (!session.done()) session.step();
  return session.finish();
}

}  // namespace faceover::host
