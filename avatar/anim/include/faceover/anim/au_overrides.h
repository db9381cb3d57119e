// faceover/anim/au_overrides.h — the operator's per-AU adjustments to the animation
// chain: mute, gain and a response curve per tracked AU, and the FIR (latency) setting.
//
// Why: the tracker's detectors are generic; one actor's resting mouth reads as slightly
// open, another's smile never reaches full activation. The operator corrects that per
// actor in faceover-studio; the correction lives in the actor profile, so the plugin
// (live) and faceover-animate (offline) animate the same performance identically.
//
// The response curve, applied to each AU's activation x (0..1) before the FIR dynamics:
//   y = 1 − (1 − clamp(max(x + offset, 0) · gain, 0, 1))^gamma        (y = 0 when muted)
// offset shifts the detector's zero (negative = a dead zone), gain scales, gamma bends
// the response (gamma > 1 lifts small activations, < 1 holds them back). The defaults
// (offset 0, gain 1, gamma 1) give y = x exactly. Missing samples (NaN) stay missing.
//
// FIR: each AU may set its own 10–90 % rise time (DynamicsConfig::rise_s) and the chain's
// latency cap (DynamicsConfig::max_latency_frames) may be set; the delay in frames that a
// setting costs is natural_half_length() capped by the latency (what faceover-studio
// shows beside it). Rise times and the cap change the chain's declared latency, so they
// take effect when a chain is built; the curve also takes effect live through
// AnimationChain::set_au_overrides().
//
// On disk: the actor profile JSON (tracker/face profile.h) under its own top-level key,
// which the tracker's profile code leaves alone:
//   "au_overrides": {"version": 1, "max_latency_frames": 6,            // optional
//                    "aus": {"26": {"mute": true, "gain": 1.0, "offset": 0.0,
//                                   "gamma": 1.0, "rise_s": 0.15}, ...}}  // all optional
// AUs not listed, and a profile without the key, get the identity.
//
// Threading: plain values and free functions. Errors: faceover::Error naming the file
// and the field ("actor profile a.json: au_overrides.aus.26.gain must be >= 0").
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "faceover/anim/dynamics.h"
#include "faceover/anim/track_sample.h"

namespace faceover::anim {

/// Top-level key of the actor profile that holds the overrides.
inline constexpr const char* kAuOverridesKey = "au_overrides";
inline constexpr int kAuOverridesVersion = 1;

struct AuResponse {
  bool mute = false;
  double gain = 1.0;               ///< >= 0
  double offset = 0.0;             ///< added to the activation first, -1..1
  double gamma = 1.0;              ///< > 0
  std::optional<double> rise_s;    ///< FIR 10–90 % rise time in seconds (>= 0); nullopt = the chain's default

  /// The curve above; NaN passes through.
  [[nodiscard]] double apply(double x) const;
  [[nodiscard]] bool is_identity() const;
  bool operator==(const AuResponse&) const = default;
};

struct AuOverrides {
  std::array<AuResponse, kTrackedAuCount> au{};  ///< in kTrackedAus order
  std::optional<int> max_latency_frames;         ///< the chain's FIR cap (>= 0); nullopt = default

  /// The response of FACS AU `facs` (2, 4, 6, 9, 12, 16, 20, 26); throws faceover::Error otherwise.
  AuResponse& for_au(int facs);
  [[nodiscard]] const AuResponse& for_au(int facs) const;
  [[nodiscard]] bool is_identity() const;
  /// Writes the rise times and the cap into `dynamics` (leaves the rest alone).
  void configure(DynamicsConfig& dynamics) const;
  /// Delay in frames that AU `index`'s FIR setting asks for at `fps`, before and after
  /// the chain's cap (the chain's latency is the largest capped delay of all channels).
  [[nodiscard]] int natural_delay_frames(int index, double fps, const DynamicsConfig& base = {}) const;
  [[nodiscard]] int chain_latency_frames(double fps, const DynamicsConfig& base = {}) const;
  bool operator==(const AuOverrides&) const = default;
};

/// Reads the overrides from the text of a whole actor profile JSON (`source` names it in
/// errors). No key: the identity.
[[nodiscard]] AuOverrides au_overrides_from_profile_json(const std::string& profile_json, const std::string& source);
/// Reads `profile`'s overrides (errors name the path).
[[nodiscard]] AuOverrides load_au_overrides(const std::filesystem::path& profile);
/// The JSON text of the "au_overrides" value alone.
[[nodiscard]] std::string au_overrides_to_json(const AuOverrides& overrides);
/// `profile_json` (a JSON object's text, such as tracker::ActorProfile::unknown_keys_json;
/// empty = {}) with its "au_overrides" key replaced by `overrides`, every other key kept.
/// The result is read back before it is returned, so overrides that would not load
/// (gain < 0, offset outside -1..1, ...) throw faceover::Error naming `source` and the
/// field instead of being written. This is how faceover-studio saves a profile and its
/// overrides in one atomic write (ActorProfile::save writes the kept keys).
[[nodiscard]] std::string profile_json_with_au_overrides(const std::string& profile_json, const AuOverrides& overrides,
                                                         const std::string& source);
/// Replaces the "au_overrides" key of the existing profile `profile`, keeping every other
/// key as it is, written atomically. The profile must exist and be a JSON object (a
/// damaged one is refused, not overwritten).
void save_au_overrides(const std::filesystem::path& profile, const AuOverrides& overrides);

}  // namespace faceover::anim
