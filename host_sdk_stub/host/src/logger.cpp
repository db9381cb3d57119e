#include "faceover/host/logger.h"

#include <cstdio>
#include <exception>

namespace faceover::host {

const char* log_level_name(LogLevel level) {
  switch (level) {
    case LogLevel::error: return "error";
    case LogLevel::warning: return "warning";
    case LogLevel::info: return "info";
    case LogLevel::debug: return "debug";
  }
  return "unknown";
}

Logger::Logger(LogLevel threshold)
    : Logger(threshold, [](LogLevel, const std::string& line) {
        // One fputs per line under the logger's mutex: lines never interleave.
        std::fputs((line + "\n").c_str(), stderr);
        std::fflush(stderr);
      }) {}

Logger::Logger(LogLevel threshold, Sink sink) : threshold_(threshold), sink_(std::move(sink)) {}

void Logger::set_threshold(LogLevel threshold) {
  std::lock_guard lock(mutex_);
  threshold_ = threshold;
}

void Logger::log(LogLevel level, std::string_view source, std::string_view message) {
  std::lock_guard lock(mutex_);
  const auto n = static_cast<uint32_t>(level);
  if (n < counts_.size()) ++counts_[n];
  if (static_cast<uint32_t>(level) > static_cast<uint32_t>(threshold_)) return;
  std::string line = "vshost: ";
  line += log_level_name(level);
  line += ": [";
  line += source;
  line += "] ";
  line += message;
  sink_(level, line);
}

uint64_t Logger::count(LogLevel level) const {
  std::lock_guard lock(mutex_);
  const auto n = static_cast<uint32_t>(level);
  return n < counts_.size() ? counts_[n] : 0;
}

void Logger::vsp_log_callback(VspHostContext ctx, uint32_t level, const char* message) noexcept {
  // A C callback: nothing may escape, whatever the plugin passes.
  try {
    auto* context = reinterpret_cast<LogContext*>(ctx);
    if (context == nullptr || context->logger == nullptr) return;
    Logger* logger = context->logger;
    const char* text = message != nullptr ? message : "(null message)";
    if (level < VSP_LOG_ERROR || level > VSP_LOG_DEBUG) {
      logger->log(LogLevel::error, context->source,
                  "log call with unknown level " + std::to_string(level) + ": " + text);
      return;
    }
    logger->log(static_cast<LogLevel>(level), context->source, text);
  } catch (...) {
    // Out of memory while formatting a log line: drop the line, never the host.
  }
}

}  // namespace faceover::host
