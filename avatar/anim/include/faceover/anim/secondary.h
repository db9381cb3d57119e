// faceover/anim/secondary.h — secondary behaviour (paper §3.2.2) and the
// tracking-loss policy.
//
// The tracker sees only head pose and eight bivalent AUs, so the chain adds life:
//  * Blinker: time-based spontaneous blinks. Intervals (onset to onset) are drawn from
//    a seeded generator as min_interval + Exponential(mean − min_interval); each blink
//    closes over close_s, stays shut closed_s and opens over open_s (raised-cosine
//    ramps, so the lid signal is continuous). Defaults: 17 blinks/min at rest
//    (Bentivoglio et al. 1997, Movement Disorders 12:1028), closing 0.08 s, closed
//    0.04 s, opening 0.18 s (lid closure is faster than reopening).
//  * IdleMotion: Perlin gradient noise on head yaw/pitch/roll and on the brows, slow
//    (≈0.1–0.3 Hz) and small (a few degrees), seeded.
//  * LossPolicy: when tracking is lost the last output is held for hold_s, then eased
//    (smoothstep) over ease_to_idle_s into the idle behaviour; when tracking returns the
//    output eases back to the tracked values over recover_s. Every path is a blend
//    of continuous signals with continuous weights, so there is no jump: per tick the
//    output moves at most |Δlive| + |Δfallback| + 1.5·dt/T·|live − fallback|.
//
// Threading: none of these is thread-safe; the chain owns them on the host thread.
#pragma once

#include <cstdint>
#include <random>

#include "faceover/anim/channels.h"
#include "faceover/anim/perlin.h"
#include "faceover/anim/regulator.h"

namespace faceover::anim {

struct BlinkConfig {
  double rate_per_min = 17.0;   ///< mean spontaneous blink rate
  double min_interval_s = 0.8;  ///< refractory gap between blink onsets
  double close_s = 0.08;
  double closed_s = 0.04;
  double open_s = 0.18;
};

class Blinker {
 public:
  Blinker(BlinkConfig config, uint64_t seed);
  /// Advances by dt_s and returns the eyelid closure 0 (open) .. 1 (shut).
  double advance(double dt_s);
  [[nodiscard]] double mean_interval_s() const { return 60.0 / config_.rate_per_min; }

 private:
  double draw_interval();
  BlinkConfig config_;
  std::mt19937_64 rng_;
  double t_ = 0;           // time since the current blink's onset
  double next_onset_ = 0;  // time (since current onset) of the next onset
};

struct IdleConfig {
  double yaw_amplitude_rad = 0.05;    ///< ≈ 2.9°
  double pitch_amplitude_rad = 0.035; ///< ≈ 2.0°
  double roll_amplitude_rad = 0.02;   ///< ≈ 1.1°
  double head_frequency_hz = 0.15;
  double brow_amplitude = 0.15;       ///< in AU activation units
  double brow_frequency_hz = 0.2;
  int octaves = 2;
};

class IdleMotion {
 public:
  IdleMotion(IdleConfig config, uint64_t seed);
  /// Idle values at time t_s: Yaw, Pitch, Roll (rad) and Brow (signed); other channels 0.
  [[nodiscard]] ChannelFrame at(double t_s) const;
  /// Upper bound on |d/dt| of any idle channel (per second), for continuity bounds.
  [[nodiscard]] double max_rate_per_s() const;

 private:
  IdleConfig config_;
  PerlinNoise1D noise_;
};

struct LossConfig {
  double hold_s = 0.5;
  double ease_to_idle_s = 1.0;
  double recover_s = 0.3;
};

class LossPolicy {
 public:
  explicit LossPolicy(LossConfig config);
  /// One tick. `live` is the tracked frame or nullptr when this tick has none; `idle`
  /// the idle frame. Returns the blend for the head and AU channels (Blink and Brow
  /// pass through from `idle`).
  ChannelFrame step(double dt_s, const ChannelFrame* live, const ChannelFrame& idle);
  /// Weight of live data in the last output, 0..1.
  [[nodiscard]] double live_weight() const { return live_weight_; }
  /// Weight of idle within the fallback, 0..1.
  [[nodiscard]] double idle_weight() const { return idle_weight_; }
  /// True while a face is tracked or the loss is still within hold_s.
  [[nodiscard]] bool holding_or_tracking() const { return tracking_ || since_loss_s_ <= config_.hold_s; }
  [[nodiscard]] const LossConfig& config() const { return config_; }

 private:
  LossConfig config_;
  bool tracking_ = false;
  double since_loss_s_ = 1e9;
  double recover_u_ = 0;
  double idle_u_ = 1;  // start in idle: nothing tracked yet
  double live_weight_ = 0;
  double idle_weight_ = 1;
  ChannelFrame held_{};
  ChannelFrame last_{};
};

/// Smoothstep 3u^2 − 2u^3 on [0, 1] (max slope 1.5).
double smoothstep(double u);

struct SecondaryConfig {
  BlinkConfig blink;
  IdleConfig idle;
  LossConfig loss;
  bool blink_enabled = true;
  bool idle_enabled = true;
  double head_idle_gain_when_tracked = 0.0;  ///< idle head motion added to tracked pose
  double brow_idle_gain_when_tracked = 0.3;  ///< idle brow motion added while tracked
};

/// Regulated frames → a full channel frame per tick (paper §3.2.2).
class SecondaryBehaviour {
 public:
  SecondaryBehaviour(SecondaryConfig config, uint64_t seed);
  ChannelFrame step(double dt_s, const RegulatedFrame& frame);
  [[nodiscard]] const LossPolicy& loss() const { return loss_; }
  /// Confidence carried to the output: the last tracked confidence, faded with the
  /// weight of held/live data.
  [[nodiscard]] float confidence() const { return confidence_; }

 private:
  SecondaryConfig config_;
  Blinker blinker_;
  IdleMotion idle_;
  LossPolicy loss_;
  double t_ = 0;
  float last_confidence_ = 0;
  float confidence_ = 0;
};

}  // namespace faceover::anim
