// faceover/anim/fap_frame.h — one tick's animation: what the chain hands the plugin,
// the .fap writer and the OSC stream.
#pragma once

#include <array>
#include <bitset>
#include <cstdint>

#include "faceover/mpeg4/fap.h"
#include "faceover/mpeg4/fdp.h"
#include "faceover/support/timecode.h"

namespace faceover::anim {

struct FapFrame {
  faceover::Timecode timecode;       ///< the host tick's timecode (the join key)
  uint64_t source_timestamp_ns = 0;  ///< capture time of the camera frame behind this output
                                     ///< (the one latency_frames ticks ago); 0 when none
  uint64_t source_sequence = 0;      ///< that camera frame's sequence number; 0 when none
  uint32_t latency_frames = 0;       ///< the chain's declared delay, in host frames
  bool tracked = false;              ///< a face was tracked (or is held within the hold time)
  float confidence = 0;              ///< 0..1

  /// Standard FAP n at fap[n-1], in FAPU (rotations 48–50 in AU = 1e-5 rad).
  std::array<float, mpeg4::kFapCount> fap{};
  /// Bit n-1 set = FAP n is driven by the chain (sent even when its value is 0).
  std::bitset<mpeg4::kFapCount> mask;
  /// The actor's neutral-face units ES, IRISD, ENS, MNS, MW (already /1024) in source
  /// pixels, from ChainConfig; 0 when not calibrated.
  std::array<float, 5> fapu{};
  /// Extended FAP set (paper §3.2.4): every FDP's displacement along x, y, z in
  /// mpeg4::extended_unit(fdp, axis), +x face's left, +y up, +z forward.
  /// extended[fdp.dense_index()][axis_index].
  std::array<std::array<float, 3>, mpeg4::kFdpCount> extended{};

  /// The filtered channels behind the FAPs (for the OSC stream and diagnostics).
  std::array<float, 8> au{};         ///< AU2, AU4, AU6, AU9, AU12, AU16, AU20, AU26, 0..1
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;  ///< MPEG-4 signs
  float blink = 0;                   ///< 0 open .. 1 shut
};

}  // namespace faceover::anim
