// faceover/anim/fap_file.h — MPEG-4 FAP text files (.fap) and their timecode sidecar.
//
// Format (the one Xface and Greta read; shared/reference/standards.md §2):
//   header      "version name fps frames"        e.g. "2.1 faceover 25 250"
//   per frame   a mask line of 68 0/1 tokens (FAP 1..68), then a value line:
//               the frame index 0..N-1, then one value per masked FAP in ascending order
//               (FAP 1 viseme: 4 tokens, FAP 2 expression: 6 tokens, others: 1).
//   lines starting with '#' are comments.
// The writer emits exactly that, 68 mask entries, integer values (FAPU values are
// conventionally integers; Greta parses them with Integer.parseInt), a name without
// whitespace, and an fps token Xface reads as float. Every driven FAP is masked even
// when its value is 0, because an unmasked FAP means "no value" to a player.
// The writer never writes FAP 1/2 (the chain does not produce visemes/expressions).
//
// The reader is strict: it accepts the 68-entry masks of the standard/Xface dialect
// and Greta's 69-entry masks (whose FAP 1/2 take one integer each and whose 69th entry
// is a phantom FAP that is read and dropped), and refuses anything else with
// faceover::Error "<file>:<line>: <what is wrong>": a bad header, a mask token other
// than 0/1, a wrong count of values, a value that is not a number, a frame index that
// is not the next one (Xface stores frames at m_FAPs[index] without a bounds check, so
// indices must run 0..N-1), missing or extra frames.
//
// Timecode sidecar (<fap>.timecode.csv): one row per .fap frame
//   frame,timecode,rate,source_timestamp_ns,source_sequence,latency_frames,tracked,confidence
// joining each FAP frame to the host tick's SMPTE timecode and the camera frame behind it.
//
// Files are written atomically (faceover/support/atomic_file.h).
// Threading: free functions and a recorder that one thread owns.
#pragma once

#include <array>
#include <bitset>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "faceover/anim/fap_frame.h"

namespace faceover::anim {

struct FapFileFrame {
  std::bitset<mpeg4::kFapCount> mask;
  std::array<double, mpeg4::kFapCount> value{};  ///< FAP n at value[n-1] (3..68); 0 where unmasked
  std::vector<double> viseme;      ///< FAP 1 tokens when masked (4 in Xface dialect, 1 in Greta's)
  std::vector<double> expression;  ///< FAP 2 tokens when masked (6, or 1)
};

struct FapFile {
  std::string version = "2.1";
  std::string name = "faceover";
  double fps = 25;
  std::vector<FapFileFrame> frames;
  int mask_entries = 68;  ///< as read: 68 or 69
};

/// The file's text. Throws faceover::Error if a frame masks FAP 1/2 (not writable here)
/// or the name is empty.
[[nodiscard]] std::string format_fap(const FapFile& file);
/// Parses .fap text; `source` names it in errors.
[[nodiscard]] FapFile parse_fap(std::string_view text, const std::string& source);
[[nodiscard]] FapFile read_fap_file(const std::filesystem::path& path);
void write_fap_file(const std::filesystem::path& path, const FapFile& file);

/// The sidecar path for a .fap path ("out.fap" → "out.fap.timecode.csv").
[[nodiscard]] std::filesystem::path timecode_sidecar_path(const std::filesystem::path& fap_path);

/// Collects FapFrames and writes the .fap and its sidecar.
class FapRecorder {
 public:
  explicit FapRecorder(std::string name = "faceover");
  void add(const FapFrame& frame);
  [[nodiscard]] size_t size() const { return frames_.size(); }
  /// Writes `fap_path` and timecode_sidecar_path(fap_path), each atomically. The fps
  /// comes from the first frame's timecode rate. Throws faceover::Error if empty.
  void save(const std::filesystem::path& fap_path) const;
  [[nodiscard]] FapFile to_fap_file() const;
  [[nodiscard]] std::string sidecar_text() const;

 private:
  std::string name_;
  std::vector<FapFrame> frames_;
};

}  // namespace faceover::anim
