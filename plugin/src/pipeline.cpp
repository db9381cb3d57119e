#include "pipeline.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "camera_health.h"
#include "avatar_layer.h"
#include "chain_adapter.h"
#include "faceover/capture/backoff.h"
#include "faceover/capture/source.h"
#include "faceover/colour/colour.h"
#include "faceover/support/timecode.h"
#include "faceover/tracker/tracker.h"
#include "follow.h"
#include "instance.h"
#include "layer_canvas.h"

namespace faceover::plugin {
namespace {

using Clock = std::chrono::steady_clock;

// The tracker's result as the host thread needs it: the chain input plus the
// feedback picture (already drawn), if the layer shows it.
struct Tracked {
  faceover::tracker::Observation obs;
  uint64_t sequence = 0;
  cv::Mat feedback_bgr;
  SteadyClock::time_point at;  // when the camera frame arrived
};

bool shows_avatar(const std::string& mode) { return mode == "avatar" || mode == "avatar+feedback"; }
bool shows_feedback(const std::string& mode) { return mode == "feedback" || mode == "avatar+feedback"; }

}  // namespace

std::string live_camera_spec(const std::string& spec) {
  auto parsed = faceover::capture::SourceSpec::parse(spec);
  if (parsed.kind != faceover::capture::SourceKind::File) return spec;
  const auto q = spec.find('?');
  if (q != std::string::npos && spec.find("mode=", q) != std::string::npos) return spec;
  parsed.mode = faceover::capture::PlaybackMode::Realtime;
  return parsed.to_string();
}

struct Pipeline::Impl {
  VspInstanceDesc desc{};
  Settings settings;
  std::mutex settings_mutex;  // the live settings may change while the worker runs
  double pixel_aspect = 1;

  std::unique_ptr<AvatarLayer> avatar;
  HeadFollow follow;

  std::optional<faceover::colour::Processor> to_working;  // camera video -> working space
  std::unique_ptr<ChainAdapter> chain;
  std::shared_ptr<CameraHealth> health;

  // lockstep
  std::unique_ptr<faceover::capture::Source> source;
  std::unique_ptr<faceover::tracker::FaceTracker> tracker;
  bool source_failed = false;

  // live
  std::thread worker;
  std::atomic<bool> stop{false};
  std::mutex latest_mutex;
  std::optional<Tracked> latest;  // newest tracked frame, for the layer

  cv::Mat feedback;  // the picture the layer shows (BGR8), kept between ticks
  SteadyClock::time_point feedback_at;  // when its camera frame arrived (OnAir's age)
  cv::Mat scratch_rgb;

  bool wants_feedback() {
    std::lock_guard<std::mutex> lock(settings_mutex);
    return shows_feedback(settings.layer_mode);
  }

  Settings live_settings() {
    std::lock_guard<std::mutex> lock(settings_mutex);
    return settings;
  }

  std::unique_ptr<faceover::tracker::FaceTracker> make_tracker() {
    std::optional<faceover::tracker::ActorProfile> profile;
    if (!settings.profile.empty()) profile = faceover::tracker::ActorProfile::load(settings.profile);
    return std::make_unique<faceover::tracker::FaceTracker>(faceover::tracker::TrackerConfig{}, std::move(profile));
  }

  Tracked track(const faceover::capture::Frame& frame) {
    Tracked t;
    t.obs = tracker->track(frame.bgr, frame.timestamp_ns);
    t.sequence = frame.sequence;
    t.at = SteadyClock::now();
    const auto& neutral = tracker->neutral();
    follow.observe(frame.sequence, t.obs.found, t.obs.bridge_of_nose_px, neutral.bridge_of_nose_px,
                   neutral.eye_separation_px);
    if (wants_feedback()) {
      t.feedback_bgr = frame.bgr.clone();
      tracker->draw_feedback(t.feedback_bgr, t.obs);
    }
    chain->push(t.obs, t.sequence, tracker->neutral_eye_separation_px());
    return t;
  }

  // Live mode: capture runs on CaptureThread's own thread; this worker opens it (so a
  // slow GigE discovery never blocks the host), then tracks the newest frame forever.
  void run_live() {
    using namespace std::chrono_literals;
    std::unique_ptr<faceover::capture::CaptureThread> capture;
    // A camera that cannot be opened yet (absent at create, or failed) is retried at most
    // 250 ms after each failed attempt; a GigE attempt itself takes ~1 s while the camera
    // is absent, so one that appears is picked up within ~1.5 s (issue 15: 2 s). The
    // capture source's own reconnect after a loss uses the same cap (OpenOptions).
    faceover::capture::Backoff backoff(100ms, 250ms);
    const std::string spec = live_camera_spec(settings.camera);
    while (!stop) {
      if (!capture) {
        try {
          auto c = std::make_unique<faceover::capture::CaptureThread>(spec);
          c->start();
          health->observe_opened(c->info().fps);
          capture = std::move(c);
          host_log(VSP_LOG_INFO, "faceover: camera '" + spec + "' open");
          backoff.reset();
        } catch (const std::exception& e) {
          health->observe_failed(e.what());
          const auto delay = backoff.next();
          for (auto waited = 0ms; waited < delay && !stop; waited += 20ms) std::this_thread::sleep_for(20ms);
          continue;
        }
      }
      auto frame = capture->wait_latest(50ms);
      const auto st = capture->stats();
      health->observe_capture(st, SteadyClock::now());
      if (!frame) {
        if (st.state == faceover::capture::CaptureState::Failed ||
            st.state == faceover::capture::CaptureState::Ended) {
          capture.reset();
          // A file that ended stays ended; a failed device is retried with back-off.
          if (st.state == faceover::capture::CaptureState::Ended) {
            health->observe_ended();
            host_log(VSP_LOG_INFO, "faceover: camera '" + spec + "' ended");
            break;
          }
          health->observe_failed("'" + spec + "' failed: " + st.last_error);
        }
        continue;
      }
      health->observe_frame(SteadyClock::now());
      Tracked t = track(*frame);
      std::lock_guard<std::mutex> lock(latest_mutex);
      latest = std::move(t);
    }
  }

  // Lockstep mode: one file frame per tick on the host's thread.
  // Returns false when the camera cannot be read (opened or decoded).
  bool step_lockstep() {
    feedback.release();  // a picture shows only on the tick whose frame it is (OnAir)
    if (source_failed) return false;
    if (!source) {
      try {
        source = faceover::capture::Source::open(settings.camera);
        health->observe_opened(source->info().fps);
      } catch (const std::exception& e) {
        health->observe_failed(e.what());
        source_failed = true;
        return false;
      }
    }
    if (source->end_of_stream()) {
      health->observe_ended();
      return true;
    }
    std::optional<faceover::capture::Frame> frame;
    try {
      frame = source->read(std::chrono::milliseconds(0));
    } catch (const std::exception& e) {
      health->observe_failed(e.what());
      source.reset();
      source_failed = true;
      return false;
    }
    if (!frame) return true;
    health->observe_frame(SteadyClock::now());
    Tracked t = track(*frame);
    if (!t.feedback_bgr.empty()) {
      feedback = std::move(t.feedback_bgr);
      feedback_at = t.at;
    }
    return true;
  }

  // The feedback picture, fitted into the lower-right of the layer at 40 % of its height
  // (honouring the pixel aspect), converted from display-referred video into the working
  // space by OCIO, premultiplied by the opacity.
  void draw_feedback(LayerCanvas& canvas, const Settings& s) {
    if (feedback.empty() || !to_working || s.overlay_opacity <= 0) return;
    // In lockstep the picture is this tick's own frame (step_lockstep drops it at the next
    // tick), so its age is zero by construction. Its wall-clock age there is only how long
    // this tick has taken so far (the avatar's warm-up wait on the first tick, the host's
    // load), and letting that decide whether the inset shows made lockstep runs differ.
    const SteadyClock::duration age =
        settings.camera_sync == "lockstep" ? SteadyClock::duration::zero() : SteadyClock::now() - feedback_at;
    if (!OnAir::camera_picture_may_show(health->state(), age)) {
      feedback.release();  // never a frozen picture on air
      return;
    }
    const int lw = static_cast<int>(desc.width), lh = static_cast<int>(desc.height);
    const double scale = std::min(0.4 * lh / feedback.rows, 0.5 * lw * pixel_aspect / feedback.cols);
    const int w = std::max(1, static_cast<int>(feedback.cols * scale / pixel_aspect));
    const int h = std::max(1, static_cast<int>(feedback.rows * scale));
    const int margin = std::max(0, std::min(lw, lh) / 40);
    const int x0 = std::max(0, lw - w - margin), y0 = std::max(0, lh - h - margin);
    cv::Mat resized;
    cv::resize(feedback, resized, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    cv::cvtColor(resized, scratch_rgb, cv::COLOR_BGR2RGBA);
    scratch_rgb.convertTo(feedback_rgba, CV_32FC4, 1.0 / 255.0);
    to_working->apply(reinterpret_cast<float*>(feedback_rgba.data), feedback_rgba.cols, feedback_rgba.rows, 4,
                      static_cast<std::ptrdiff_t>(feedback_rgba.step));
    // Opaque video: alpha 1 before the opacity, which the canvas applies to every channel.
    feedback_rgba.forEach<cv::Vec4f>([](cv::Vec4f& p, const int*) { p[3] = 1.0f; });
    canvas.put(feedback_rgba, cv::Point(x0, y0), static_cast<float>(s.overlay_opacity));
  }

  void draw_avatar(LayerCanvas& canvas, const Settings& s, const faceover::anim::FapFrame& f, uint64_t tick_index) {
    if (!avatar) return;
    // A live host never waits for an avatar to warm up (it draws the one on air, or
    // none at first); lockstep does, so runs repeat (AvatarLayer's WarmUpWait).
    const double tick_s = static_cast<double>(desc.rate_den) / desc.rate_num;
    const glm::vec2 offset = s.follow ? follow.offset_es(f.source_sequence, f.tracked, tick_s) * static_cast<float>(s.follow_gain)
                                      : glm::vec2(0.0f);
    avatar_tile = avatar->render(f, s, offset);
    if (const std::string e = avatar->take_warm_up_error(); !e.empty())
      host_log(VSP_LOG_ERROR, "faceover: avatar: " + e + (avatar_tile.asset ? "; keeping the avatar on air" : ""));
    if (avatar_tile.tight.empty()) return;
    canvas.put(avatar_tile.image(avatar_tile.tight), avatar_tile.origin + avatar_tile.tight.tl(), static_cast<float>(s.key_gain));
    if (avatar_tile.asset != avatar_on_air) {
      // A live host goes on without the avatar while it warms up, so the operator (and
      // scripts/soak, whose warm-up starts here) learns when it shows, and when a new
      // one replaces it.
      host_log(VSP_LOG_INFO, "faceover: tick " + std::to_string(tick_index) +
                                 (avatar_on_air ? ": avatar '" + avatar_tile.asset->name + "' replaces the one on air"
                                                : std::string(": the avatar is on air")));
      avatar_on_air = avatar_tile.asset;
    }
  }
  const AvatarAsset* avatar_on_air = nullptr;  // identity only (never dereferenced)

  cv::Mat feedback_rgba;
  std::string avatar_error;
  AvatarTile avatar_tile;  // kept until the canvas has written it
};

Pipeline::Pipeline(const VspInstanceDesc& desc, const Settings& settings, std::shared_ptr<const AvatarAsset> avatar,
                   std::shared_ptr<CameraHealth> health)
    : impl_(std::make_unique<Impl>()) {
  Impl& p = *impl_;
  p.desc = desc;
  p.settings = settings;
  p.health = std::move(health);
  p.health->rebind(settings.camera);
  if (VSP_HAS_FIELD(&desc, VspInstanceDesc, pixel_aspect_den) && desc.pixel_aspect_num > 0 && desc.pixel_aspect_den > 0)
    p.pixel_aspect = static_cast<double>(desc.pixel_aspect_num) / desc.pixel_aspect_den;
  try {
    p.avatar = std::make_unique<AvatarLayer>(
        std::move(avatar), host_ocio_config(), host_working_space(), FrameFormat{desc.width, desc.height, p.pixel_aspect},
        settings, settings.camera_sync == "lockstep" ? WarmUpWait::Always : WarmUpWait::Never);
  } catch (const std::exception& e) {
    host_log(VSP_LOG_ERROR, std::string("faceover: the avatar layer is off: ") + e.what());
  }
  const faceover::FrameRate rate{desc.rate_num, desc.rate_den, desc.drop_frame != 0};
  p.chain = std::make_unique<ChainAdapter>(rate, settings);
  try {
    const auto config = faceover::colour::ColourConfig::load(host_ocio_config());
    const std::string working = host_working_space().empty() ? config.working_space() : host_working_space();
    p.to_working = config.processor(settings.camera_colourspace, working);
  } catch (const std::exception& e) {
    host_log(VSP_LOG_ERROR, std::string("faceover: the feedback layer is off: ") + e.what());
  }
  if (settings.camera.empty()) return;
  try {
    p.tracker = p.make_tracker();
  } catch (const std::exception& e) {
    p.health->observe_failed(std::string("tracker: ") + e.what());
    return;
  }
  if (settings.camera_sync == "live")
    p.worker = std::thread([&p] {
      // Named so an operator's `top -H` (and the two-actor test) can tell the plugin's
      // threads apart: "fo-track-N", N counting the live pipelines of the process (threads
      // this one starts, e.g. the decoder's, inherit the name: they work for this actor).
      static std::atomic<unsigned> serial{0};
      const std::string name = "fo-track-" + std::to_string(++serial % 10000);
      pthread_setname_np(pthread_self(), name.c_str());
      // Nothing may escape a thread of the plugin's: an exception here would terminate
      // the host. The tick carries on without a face (tracked = 0).
      try {
        p.run_live();
      } catch (const std::exception& e) {
        host_log(VSP_LOG_ERROR, std::string("faceover: tracking stopped: ") + e.what());
      } catch (...) {
        host_log(VSP_LOG_ERROR, "faceover: tracking stopped: unknown exception");
      }
    });
}

Pipeline::~Pipeline() {
  impl_->stop = true;
  if (impl_->worker.joinable()) impl_->worker.join();
  try {
    impl_->chain->finish();
  } catch (const std::exception& e) {
    host_log(VSP_LOG_ERROR, std::string("faceover: ") + e.what());
  }
}

void Pipeline::update_live_settings(const Settings& settings) {
  std::lock_guard<std::mutex> lock(impl_->settings_mutex);
  // Everything a restart would not change is live; the rest stays as the pipeline began.
  Settings next = settings;
  const Settings& was = impl_->settings;
  next.camera = was.camera;
  next.camera_sync = was.camera_sync;
  next.camera_colourspace = was.camera_colourspace;
  next.profile = was.profile;
  next.osc_target = was.osc_target;
  next.fap_file = was.fap_file;
  next.blink = was.blink;
  next.idle_noise = was.idle_noise;
  next.loss_hold_s = was.loss_hold_s;
  impl_->settings = next;
}

void Pipeline::set_avatar(std::shared_ptr<const AvatarAsset> avatar) {
  if (impl_->avatar) impl_->avatar->set_asset(std::move(avatar));
}

uint32_t Pipeline::latency_frames() const { return impl_->chain->latency_frames(); }

VspResult Pipeline::process(const VspTick& tick, LayerCanvas& canvas, VspFaceFrame& face) {
  Impl& p = *impl_;
  bool camera_ok = true;
  if (p.tracker) {
    if (p.settings.camera_sync == "lockstep") {
      camera_ok = p.step_lockstep();
    } else {
      std::optional<Tracked> t;
      {
        std::lock_guard<std::mutex> lock(p.latest_mutex);
        t.swap(p.latest);
      }
      if (t && !t->feedback_bgr.empty()) {
        p.feedback = std::move(t->feedback_bgr);
        p.feedback_at = t->at;
      }
    }
  }
  const faceover::anim::FapFrame& f = p.chain->tick(tick, face);
  p.health->fill(face, SteadyClock::now());
  const Settings s = p.live_settings();
  try {
    if (shows_avatar(s.layer_mode)) p.draw_avatar(canvas, s, f, tick.tick_index);
  } catch (const std::exception& e) {
    // One message per distinct failure, and the tick goes on without the avatar.
    if (e.what() != p.avatar_error) host_log(VSP_LOG_ERROR, std::string("faceover: avatar: ") + e.what());
    p.avatar_error = e.what();
  }
  if (shows_feedback(s.layer_mode)) p.draw_feedback(canvas, s);
  canvas.finish();
  // Lockstep is offline work: a camera file that cannot be read makes every tick a
  // failure the host sees (and a run that never had a layer exits non-zero), where a
  // live camera's trouble is only loss (transparent layer, VSP_OK).
  return camera_ok ? VSP_OK : VSP_ERR_IO;
}

}  // namespace faceover::plugin
