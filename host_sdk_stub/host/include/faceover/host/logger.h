// faceover/host/logger.h — the host's log, and the VspHostApi.log callback into it.
//
// Every message, the host's own and every plugin's, goes to one sink (stderr by
// default) as one line: "vshost: <level>: [<source>] <message>". Messages above the
// threshold are dropped. The logger also counts messages per level so the run loop
// (and tests) can tell that a plugin reported something.
//
// Threading: log() may be called from any thread (the ABI lets a plugin log from its
// own workers until unload() returns); lines never interleave.
// Ownership: the Logger must outlive every plugin loaded with it, because its
// address is the VspHostContext handed to the plugin.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include <vsp/vsp_plugin.h>

namespace faceover::host {

/// Severity, numerically equal to VSP_LOG_*.
class Logger;

enum class LogLevel : uint32_t { error = VSP_LOG_ERROR, warning = VSP_LOG_WARNING, info = VSP_LOG_INFO, debug = VSP_LOG_DEBUG };

/// "error", "warning", "info", "debug".
const char* log_level_name(LogLevel level);

class Logger {
 public:
  /// Receives each formatted line (without a trailing newline).
  using Sink = std::function<void(LogLevel, const std::string& line)>;

  /// Logs to stderr at `threshold` and above (error is the most severe).
  explicit Logger(LogLevel threshold = LogLevel::info);
  /// Logs to `sink` instead of stderr.
  Logger(LogLevel threshold, Sink sink);

  void set_threshold(LogLevel threshold);
  void log(LogLevel level, std::string_view source, std::string_view message);

  void error(std::string_view message) { log(LogLevel::error, "host", message); }
  void warning(std::string_view message) { log(LogLevel::warning, "host", message); }
  void info(std::string_view message) { log(LogLevel::info, "host", message); }
  void debug(std::string_view message) { log(LogLevel::debug, "host", message); }

  /// Messages logged at `level` so far (counted even when below the threshold).
  [[nodiscard]] uint64_t count(LogLevel level) const;

  /// The VspLogFn the host puts in VspHostApi.log; `ctx` must point to a
  /// LogContext. Never throws; an unknown level is logged as an error naming it.
  static void vsp_log_callback(VspHostContext ctx, uint32_t level, const char* message) noexcept;

 private:
  mutable std::mutex mutex_;
  LogLevel threshold_;
  Sink sink_;
  std::array<uint64_t, 5> counts_{};
};

/// What a plugin's VspHostContext points at: the logger and the name its lines
/// are tagged with (the plugin's file name until its id is known).
struct LogContext {
  Logger* logger = nullptr;
  std::string source;
};

}  // namespace faceover::host
