#include "faceover/studio/tracking_session.h"

#include <QMetaObject>
#include <QPointer>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "faceover/anim/chain.h"
#include "faceover/capture/source.h"
#include "faceover/support/error.h"
#include "faceover/support/timecode.h"
#include "images.h"

namespace faceover::studio {
namespace {

using Clock = std::chrono::steady_clock;

faceover::FrameRate rate_for(double fps) {
  // The chain needs a timecode rate; take the broadcast rate nearest the source's.
  static const char* kRates[] = {"24000/1001", "24", "25", "30000/1001", "30", "50", "60000/1001", "60"};
  faceover::FrameRate best;  // 25
  double best_d = 1e9;
  if (!(fps > 0)) return best;
  for (const char* r : kRates) {
    const auto fr = faceover::FrameRate::parse(r);
    if (const double d = std::abs(fr.fps() - fps); d < best_d) {
      best_d = d;
      best = fr;
    }
  }
  return best;
}

QString status_name(faceover::tracker::TrackStatus s) {
  switch (s) {
    case faceover::tracker::TrackStatus::Tracked: return "tracked";
    case faceover::tracker::TrackStatus::Searching: return "searching";
    case faceover::tracker::TrackStatus::Lost: return "lost";
    case faceover::tracker::TrackStatus::BadFrame: return "bad frame";
  }
  return "?";
}

QImage grey_to_qimage(const cv::Mat& grey) {
  if (grey.empty() || grey.type() != CV_8UC1) return {};
  return QImage(grey.data, grey.cols, grey.rows, static_cast<qsizetype>(grey.step), QImage::Format_Grayscale8).copy();
}

uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}

}  // namespace

struct TrackingSession::Worker {
  // Shared with the GUI thread (under mutex).
  std::mutex mutex;
  std::deque<std::function<void(Worker&)>> commands;
  std::optional<SessionReport> pending;  // newest report not yet taken by the GUI
  std::optional<faceover::tracker::ActorProfile> published;
  std::atomic<bool> stop{false};
  std::atomic<bool> alive{false};
  std::thread thread;

  // Worker-thread state.
  faceover::tracker::TrackerConfig config;
  std::unique_ptr<faceover::tracker::FaceTracker> tracker;
  std::unique_ptr<faceover::anim::AnimationChain> chain;
  faceover::FrameRate rate;
  faceover::anim::AuOverrides overrides;
  cv::Mat neutral_frame;
  cv::Point2d neutral_left, neutral_right;
  bool want_neutral = false;
  uint64_t last_sequence = 0;
  bool have_sequence = false;
  uint64_t gaps = 0;
  int64_t ticks = 0;
  std::string note;  // a message for the next report's status (edit refused, …)
  // The profile the tracker was last built from: until it has tracked a frame its own
  // profile() does not yet hold the detectors it was given.
  std::optional<faceover::tracker::ActorProfile> built_from;
  bool tracked_since_build = false;

  void rebuild_chain() {
    faceover::anim::ChainConfig c;
    c.frame_rate = rate;
    c.au_overrides = overrides;
    chain = std::make_unique<faceover::anim::AnimationChain>(c);
  }
  void restart_tracker(std::optional<faceover::tracker::ActorProfile> profile) {
    tracker = std::make_unique<faceover::tracker::FaceTracker>(config, profile);
    built_from = std::move(profile);
    tracked_since_build = false;
  }
  // The profile learnt so far. A tracker started from a profile reports that profile's
  // detectors only once it has measured a face; until then they come from the profile.
  faceover::tracker::ActorProfile current_profile() const {
    faceover::tracker::ActorProfile p = tracker->profile();
    if (built_from) {
      if (!p.has_detectors && built_from->has_detectors) {
        p.detectors = built_from->detectors;
        p.has_detectors = true;
      }
      if (!p.skin.ready()) p.skin = built_from->skin;
      if (!p.neutral.valid()) p.neutral = built_from->neutral;
    }
    return p;
  }
  // Applies `edit` to the profile learnt so far and restarts the tracker from it.
  void edit_profile(const std::function<bool(faceover::tracker::ActorProfile&, std::string&)>& edit) {
    if (!tracker || !tracker->has_templates()) {
      note = "calibrate first: no neutral frame yet";
      return;
    }
    faceover::tracker::ActorProfile p = !tracked_since_build && built_from ? *built_from : current_profile();
    std::string why;
    if (!edit(p, why)) {
      note = why;
      return;
    }
    try {
      restart_tracker(p);
    } catch (const std::exception& e) {
      note = e.what();
    }
  }
};

TrackingSession::TrackingSession(QObject* parent) : QObject(parent) {
  qRegisterMetaType<faceover::studio::SessionReport>();
}

TrackingSession::~TrackingSession() { close(); }

bool TrackingSession::running() const { return worker_ && worker_->alive; }

void TrackingSession::post(const std::function<void(Worker&)>& command) {
  if (!worker_ || !worker_->alive) return;
  std::lock_guard<std::mutex> lock(worker_->mutex);
  worker_->commands.push_back(command);
}

void TrackingSession::close() {
  if (!worker_) return;
  worker_->stop = true;
  if (worker_->thread.joinable()) worker_->thread.join();
  {
    std::lock_guard<std::mutex> lock(worker_->mutex);
    if (worker_->published) pending_profile_ = worker_->published;  // keep what was learnt
  }
  worker_.reset();
}

void TrackingSession::open(const QString& spec, bool pace) {
  close();
  spec_ = spec;
  frames_->store(0);
  worker_ = std::make_unique<Worker>();
  Worker* w = worker_.get();
  w->overrides = overrides_;
  w->alive = true;
  const std::optional<faceover::tracker::ActorProfile> start_profile = pending_profile_;
  QPointer<TrackingSession> self(this);
  auto frames = frames_;
  const std::string s = spec.toStdString();
  w->thread = std::thread([w, self, s, pace, start_profile, frames] {
    auto fail = [&](const QString& message, bool error) {
      w->alive = false;
      QMetaObject::invokeMethod(self, [self, message, error] {
        if (!self) return;
        if (error) emit self->failed(message);
        else emit self->ended(message);
      }, Qt::QueuedConnection);
    };
    std::unique_ptr<faceover::capture::Source> source;
    try {
      source = faceover::capture::Source::open(s);
      w->restart_tracker(start_profile);
    } catch (const std::exception& e) {
      fail(QString("camera '%1': %2").arg(QString::fromStdString(s), e.what()), true);
      return;
    }
    const auto info = source->info();
    w->rate = rate_for(info.fps);
    try {
      w->rebuild_chain();
    } catch (const std::exception& e) {
      fail(QString("animation chain: %1").arg(e.what()), true);
      return;
    }
    const faceover::Timecode tc0 = faceover::Timecode::parse("10:00:00:00", w->rate);
    const auto period = std::chrono::nanoseconds(w->rate.frame_duration_ns());
    auto next_due = Clock::now();
    bool in_trouble = false;
    while (!w->stop) {
      std::deque<std::function<void(Worker&)>> cmds;
      {
        std::lock_guard<std::mutex> lock(w->mutex);
        cmds.swap(w->commands);
      }
      for (auto& c : cmds) c(*w);
      std::optional<faceover::capture::Frame> frame;
      try {
        frame = source->read(std::chrono::milliseconds(100));
      } catch (const std::exception& e) {
        {
          std::lock_guard<std::mutex> lock(w->mutex);
          if (w->tracker && w->tracker->has_templates()) w->published = w->current_profile();
        }
        fail(QString("camera '%1' failed: %2 (the calibration so far is kept)").arg(QString::fromStdString(s), e.what()), true);
        return;
      }
      if (!frame) {
        if (source->end_of_stream()) {
          fail(QString("camera '%1': end of file after %2 frames").arg(QString::fromStdString(s)).arg(frames->load()), false);
          return;
        }
        // A live camera's loss: the source reconnects by itself; the operator is told
        // once when it goes and once when it is back.
        const auto st = source->state();
        if ((st == faceover::capture::SourceState::Lost || st == faceover::capture::SourceState::Reconnecting) && !in_trouble) {
          in_trouble = true;
          const QString m = QString("camera '%1' lost (%2): reconnecting; the calibration so far is kept")
                                .arg(QString::fromStdString(s), QString::fromUtf8(faceover::capture::source_state_name(st).data(), static_cast<qsizetype>(faceover::capture::source_state_name(st).size())));
          QMetaObject::invokeMethod(self, [self, m] { if (self) emit self->failed(m); }, Qt::QueuedConnection);
        }
        continue;
      }
      if (in_trouble) {
        in_trouble = false;
        const QString m = QString("camera '%1' is back").arg(QString::fromStdString(s));
        QMetaObject::invokeMethod(self, [self, m] { if (self) emit self->ended(m); }, Qt::QueuedConnection);
      }
      const auto t0 = Clock::now();
      if (w->want_neutral) {
        w->restart_tracker(std::nullopt);
        w->want_neutral = false;
        w->neutral_frame.release();
      }
      const faceover::tracker::Observation obs = w->tracker->track(frame->bgr, frame->timestamp_ns);
      w->tracked_since_build = true;
      // Where the operator moves the templates: the frame the cold start cut them from, at
      // the irises it cut them at (so a move of 0 recuts the same templates), or, with a
      // loaded profile, the first tracked frame's irises — never the reported centres, which
      // sit eye_opening_offset_per_es below the irises. The frame is kept through the
      // tracker restarts the edits cause, so both eyes are always cut from one frame.
      if (obs.templates_cut && w->tracker->template_centres()) {
        w->neutral_frame = frame->bgr.clone();
        w->neutral_left = w->tracker->template_centres()->left_px;
        w->neutral_right = w->tracker->template_centres()->right_px;
      } else if (obs.found && w->neutral_frame.empty()) {
        w->neutral_frame = frame->bgr.clone();
        w->neutral_left = obs.left_iris_px;
        w->neutral_right = obs.right_iris_px;
      }
      cv::Mat fb = frame->bgr.clone();
      w->tracker->draw_feedback(fb, obs);
      // The plugin's mapping (plugin/src/chain_adapter.cpp): AUs by FACS number.
      faceover::anim::TrackSample ts;
      ts.found = obs.found;
      ts.yaw_rad = obs.yaw_rad;
      ts.pitch_rad = obs.pitch_rad;
      ts.roll_rad = obs.roll_rad;
      for (std::size_t i = 0; i < faceover::tracker::kActionUnitCount; ++i)
        if (auto idx = faceover::anim::tracked_au_index(faceover::tracker::facs_number(i)))
          ts.au[static_cast<std::size_t>(*idx)] = obs.aus[i].activation;
      ts.confidence = obs.confidence;
      ts.source_timestamp_ns = frame->timestamp_ns;
      ts.source_sequence = frame->sequence;
      w->chain->push(ts);
      const faceover::Timecode tc = tc0.plus(w->ticks++);
      const faceover::anim::FapFrame f = w->chain->tick(tc, 0);

      if (w->have_sequence && frame->sequence > w->last_sequence + 1) w->gaps += frame->sequence - w->last_sequence - 1;
      w->have_sequence = true;
      w->last_sequence = frame->sequence;
      const auto counters = source->counters();

      SessionReport r;
      r.frames = frames->fetch_add(1) + 1;
      r.sequence = frame->sequence;
      r.feedback = bgr_to_qimage(fb);
      r.found = obs.found;
      r.status = status_name(obs.status);
      if (!w->note.empty()) {
        r.status += " — " + QString::fromStdString(w->note);
        w->note.clear();
      }
      r.confidence = obs.confidence;
      r.yaw_rad = f.yaw_rad;
      r.pitch_rad = f.pitch_rad;
      r.roll_rad = f.roll_rad;
      for (std::size_t i = 0; i < faceover::tracker::kActionUnitCount; ++i) {
        const int facs = faceover::tracker::facs_number(i);
        const auto idx = faceover::anim::tracked_au_index(facs);
        r.aus[i] = {facs, obs.aus[i].score, obs.aus[i].threshold, obs.aus[i].state, obs.aus[i].activation,
                    idx ? f.au[static_cast<std::size_t>(*idx)] : 0.0f};
      }
      r.frame = f;
      r.timecode = QString::fromStdString(tc.to_string());
      r.latency_frames = f.latency_frames;
      r.processing_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      // Lock-step files stamp media time; only a live camera's stamp is on our clock.
      const bool live = s.rfind("file:", 0) != 0 || s.find("mode=realtime") != std::string::npos;
      r.capture_age_ms = live ? (static_cast<double>(monotonic_ns()) - static_cast<double>(frame->timestamp_ns)) / 1e6 : -1;
      r.dropped = w->gaps + counters.frames_missing + counters.frames_incomplete + counters.frames_skipped;
      r.fps = info.fps;
      r.calibrated = w->tracker->has_templates();
      if (r.calibrated) {
        const auto p = w->current_profile();
        r.left_template = grey_to_qimage(p.templates.left);
        r.right_template = grey_to_qimage(p.templates.right);
        r.skin_tolerance = p.skin.ready() ? p.skin.max_distance() : 0;
        r.detectors = p.detectors;
        if (w->config.au12_source == faceover::tracker::Au12Source::LipCorners)
          r.detectors[faceover::tracker::kAu12CrowsFeetDetector] =
              p.lip_corners ? faceover::tracker::DetectorState{p.lip_corners->threshold, p.lip_corners->c}
                            : faceover::tracker::DetectorState{};
        if (p.mouth_aus) r.mouth_aus = *p.mouth_aus;
        r.mouth = p.mouth;
      }
      bool post_now = false;
      {
        std::lock_guard<std::mutex> lock(w->mutex);
        if (r.calibrated) w->published = w->current_profile();
        post_now = !w->pending;
        w->pending = std::move(r);
      }
      if (post_now)
        QMetaObject::invokeMethod(self, [self, w] {
          if (!self || self->worker_.get() != w) return;
          std::optional<SessionReport> got;
          {
            std::lock_guard<std::mutex> lock(w->mutex);
            got.swap(w->pending);
          }
          if (got) emit self->report(*got);
        }, Qt::QueuedConnection);
      if (pace) {
        next_due += period;
        std::this_thread::sleep_until(next_due);
        if (Clock::now() > next_due + 10 * period) next_due = Clock::now();
      }
    }
    w->alive = false;
  });
}

void TrackingSession::recapture_neutral() {
  post([](Worker& w) { w.want_neutral = true; });
}

void TrackingSession::move_template(bool left_eye, QPointF delta) {
  post([left_eye, delta](Worker& w) {
    if (w.neutral_frame.empty()) {
      w.note = "no neutral frame to move the template on";
      return;
    }
    cv::Point2d& eye = left_eye ? w.neutral_left : w.neutral_right;
    const cv::Point2d moved = eye + cv::Point2d(delta.x(), delta.y());
    const auto t = faceover::tracker::cut_actor_templates(w.neutral_frame, left_eye ? moved : w.neutral_left,
                                                          left_eye ? w.neutral_right : moved, w.config);
    if (!t.valid()) {
      w.note = "the template would leave the frame";
      return;
    }
    eye = moved;
    w.edit_profile([&](faceover::tracker::ActorProfile& p, std::string&) {
      p.templates = t;
      return true;
    });
  });
}

void TrackingSession::set_detector(int index, double threshold, double c) {
  post([index, threshold, c](Worker& w) {
    w.edit_profile([&](faceover::tracker::ActorProfile& p, std::string& why) {
      if (index < 0 || index >= static_cast<int>(faceover::tracker::kWrinkleDetectorCount)) {
        why = "no such detector";
        return false;
      }
      if (!p.has_detectors) {
        why = "the wrinkle detectors are not initialised yet";
        return false;
      }
      if (!(threshold > 0) || !(c >= 0)) {
        why = "a threshold must be > 0 and c >= 0";
        return false;
      }
      if (static_cast<std::size_t>(index) == faceover::tracker::kAu12CrowsFeetDetector &&
          w.config.au12_source == faceover::tracker::Au12Source::LipCorners) {
        // AU12 is read from the mouth corners: its row edits their detector (ES).
        if (!p.lip_corners) {
          why = "AU12's mouth corners have not been read yet";
          return false;
        }
        if (!(c > 0)) {
          why = "AU12's c (the corners' widening, ES) must be > 0";
          return false;
        }
        p.lip_corners->threshold = threshold;
        p.lip_corners->c = c;
        return true;
      }
      p.detectors[static_cast<std::size_t>(index)] = {threshold, c};
      return true;
    });
  });
}

void TrackingSession::set_skin_tolerance(double max_distance) {
  post([max_distance](Worker& w) {
    w.edit_profile([&](faceover::tracker::ActorProfile& p, std::string& why) {
      if (!p.skin.ready()) {
        why = "no skin sample yet";
        return false;
      }
      if (!(max_distance > 0)) {
        why = "the skin tolerance must be > 0";
        return false;
      }
      p.skin = faceover::tracker::SkinModel(p.skin.mean_ycbcr(), max_distance, p.skin.luma_weight());
      return true;
    });
  });
}

void TrackingSession::set_mouth_threshold(int facs, double threshold) {
  post([facs, threshold](Worker& w) {
    w.edit_profile([&](faceover::tracker::ActorProfile& p, std::string& why) {
      if (!(threshold > 0)) {
        why = "a mouth threshold must be > 0";
        return false;
      }
      if (facs == 26) {
        if (!p.mouth.valid()) {
          why = "the mouth is not calibrated yet";
          return false;
        }
        const double gap = p.mouth.open_height - p.mouth.close_height;
        p.mouth.open_height = threshold;
        p.mouth.close_height = std::max(threshold - gap, threshold * 0.5);
        return true;
      }
      if (!p.mouth_aus) {
        why = "the mouth thresholds are not known yet";
        return false;
      }
      if (facs == 16) p.mouth_aus->pucker_min_aspect = threshold;
      else if (facs == 20) p.mouth_aus->stretch_width = threshold;
      else {
        why = "AU" + std::to_string(facs) + " has no mouth threshold (16, 20, 26)";
        return false;
      }
      return true;
    });
  });
}

void TrackingSession::set_overrides(const faceover::anim::AuOverrides& overrides) {
  const bool fir_changed = [&] {
    if (overrides.max_latency_frames != overrides_.max_latency_frames) return true;
    for (int i = 0; i < faceover::anim::kTrackedAuCount; ++i)
      if (overrides.au[static_cast<size_t>(i)].rise_s != overrides_.au[static_cast<size_t>(i)].rise_s) return true;
    return false;
  }();
  overrides_ = overrides;
  post([overrides, fir_changed](Worker& w) {
    w.overrides = overrides;
    if (fir_changed) w.rebuild_chain();
    else w.chain->set_au_overrides(overrides);
  });
}

bool TrackingSession::load_profile(const QString& path, QString* error) {
  faceover::tracker::ActorProfile p;
  faceover::anim::AuOverrides o;
  try {
    p = faceover::tracker::ActorProfile::load(path.toStdString());
    o = faceover::anim::load_au_overrides(path.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = QString("profile refused: %1").arg(e.what());
    return false;
  }
  pending_profile_ = p;
  set_overrides(o);
  post([p](Worker& w) {
    try {
      w.restart_tracker(p);
      w.neutral_frame.release();
    } catch (const std::exception& e) {
      w.note = e.what();
    }
  });
  return true;
}

std::optional<faceover::tracker::ActorProfile> TrackingSession::profile() const {
  if (worker_) {
    std::lock_guard<std::mutex> lock(worker_->mutex);
    if (worker_->published) return worker_->published;
  }
  return pending_profile_;
}

bool TrackingSession::save_profile(const QString& path, QString* error) {
  const auto p = profile();
  if (!p) {
    if (error) *error = "nothing to save: no actor has been calibrated yet";
    return false;
  }
  try {
    // One write: the overrides go in as a key the tracker keeps, so the profile and its
    // overrides are saved together or not at all (overrides that would not load are
    // refused before anything is written).
    faceover::tracker::ActorProfile whole = *p;
    whole.unknown_keys_json = faceover::anim::profile_json_with_au_overrides(p->unknown_keys_json, overrides_,
                                                                             "actor profile " + path.toStdString());
    whole.save(path.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = QString("profile not saved: %1").arg(e.what());
    return false;
  }
  return true;
}

}  // namespace faceover::studio
