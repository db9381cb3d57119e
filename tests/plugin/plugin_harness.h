// The one harness for the tests that load the real faceover.so and drive it through the
// C ABI exactly as a host does (entry_test.cpp, live_test.cpp): the dlopen'd library, a
// thread-safe log sink behind the host table's log callback, parameter lookup by name,
// string values and ticks. Header-only; the tests pass FACEOVER_PLUGIN_PATH (set by CMake).
#pragma once

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <vsp/vsp_plugin.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace faceover::test {

/// Every line the plugin logs, from any of its threads.
class LogSink {
 public:
  /// The VspLogFn to put in a VspHostApi whose ctx is this sink.
  static void callback(VspHostContext ctx, uint32_t level, const char* msg) {
    auto* sink = reinterpret_cast<LogSink*>(ctx);
    std::lock_guard<std::mutex> lock(sink->m_);
    sink->lines_.emplace_back(level, msg);
  }
  [[nodiscard]] bool contains(const std::string& s) const { return count(s) > 0; }
  /// How many lines contain `s` ("logged once" checks).
  [[nodiscard]] size_t count(const std::string& s) const {
    std::lock_guard<std::mutex> lock(m_);
    size_t n = 0;
    for (const auto& l : lines_) n += l.second.find(s) != std::string::npos;
    return n;
  }
  /// The newest line ("" before any), for checking the reason a call was refused.
  [[nodiscard]] std::string last() const {
    std::lock_guard<std::mutex> lock(m_);
    return lines_.empty() ? std::string() : lines_.back().second;
  }
  /// Every line, one per row, for a failure message.
  [[nodiscard]] std::string text() const {
    std::lock_guard<std::mutex> lock(m_);
    std::string out;
    for (const auto& l : lines_) out += l.second + "\n";
    return out;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(m_);
    lines_.clear();
  }
  /// Polls for up to `timeout` (the plugin's threads log asynchronously to the ticks).
  [[nodiscard]] bool wait_for(const std::string& s, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!contains(s)) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

 private:
  mutable std::mutex m_;
  std::vector<std::pair<uint32_t, std::string>> lines_;
};

/// The plugin library, dlopen'd RTLD_NOW | RTLD_LOCAL for the object's lifetime.
class PluginLibrary {
 public:
  explicit PluginLibrary(const char* path) : handle_(dlopen(path, RTLD_NOW | RTLD_LOCAL)) {
    if (!handle_) {
      error_ = dlerror();
      return;
    }
    get_api_ = reinterpret_cast<VspGetApiFn>(dlsym(handle_, VSP_ENTRY_SYMBOL));
    if (!get_api_) error_ = std::string(path) + ": no " + VSP_ENTRY_SYMBOL;
  }
  ~PluginLibrary() {
    if (handle_) dlclose(handle_);
  }
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  [[nodiscard]] void* handle() const { return handle_; }
  /// The entry point; nullptr when loading failed (error() says why).
  [[nodiscard]] VspGetApiFn get_api() const { return get_api_; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  void* handle_ = nullptr;
  VspGetApiFn get_api_ = nullptr;
  std::string error_;
};

/// A host table at this header's ABI version, with the default OCIO config, working
/// space lin_rec709, and `sink` behind the log callback.
inline VspHostApi host_api(LogSink& sink, const char* host_name, const char* ocio_config = "faceover://default",
                           const char* working_space = "lin_rec709") {
  return VspHostApi{sizeof(VspHostApi), VSP_ABI_VERSION, reinterpret_cast<VspHostContext>(&sink),
                    host_name, ocio_config, working_space, &LogSink::callback};
}

/// The index of the parameter called `name`; a test failure and param_count (an index
/// set_param refuses) when the plugin has none.
inline uint32_t param_index(const VspPluginApi& api, const std::string& name) {
  for (uint32_t i = 0; i < api.param_count; ++i)
    if (name == api.params[i].name) return i;
  ADD_FAILURE() << "the plugin has no parameter " << name;
  return api.param_count;
}

/// A string parameter value (the pointer must outlive the set_param call).
inline VspParamValue string_value(const char* s) {
  return VspParamValue{sizeof(VspParamValue), VSP_PARAM_STRING, 0, 0, s};
}

/// A tick at `index` with timecode `tc` (host_time_ns 0).
inline VspTick tick_at(uint64_t index, VspTimecode tc) {
  VspTick t{};
  t.struct_size = sizeof t;
  t.tick_index = index;
  t.timecode = tc;
  return t;
}

}  // namespace faceover::test
