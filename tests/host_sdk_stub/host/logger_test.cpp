#include "faceover/host/logger.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

using faceover::host::LogContext;
using faceover::host::Logger;
using faceover::host::LogLevel;

namespace {
struct Capture {
  std::vector<std::string> lines;
  Logger make(LogLevel threshold) {
    return Logger(threshold, [this](LogLevel, const std::string& line) { lines.push_back(line); });
  }
};
}  // namespace

TEST(HostLogger, FormatsLevelSourceAndMessage) {
  Capture c;
  Logger log = c.make(LogLevel::debug);
  log.warning("plate is small");
  ASSERT_EQ(c.lines.size(), 1u);
  EXPECT_EQ(c.lines[0], "vshost: warning: [host] plate is small");
}

TEST(HostLogger, ThresholdDropsButStillCounts) {
  Capture c;
  Logger log = c.make(LogLevel::warning);
  log.info("hidden");
  log.debug("hidden too");
  log.error("shown");
  ASSERT_EQ(c.lines.size(), 1u);
  EXPECT_NE(c.lines[0].find("shown"), std::string::npos);
  EXPECT_EQ(log.count(LogLevel::info), 1u);
  EXPECT_EQ(log.count(LogLevel::debug), 1u);
  EXPECT_EQ(log.count(LogLevel::error), 1u);
}

TEST(HostLogger, PluginCallbackTagsTheSourceAndSurvivesBadInput) {
  Capture c;
  Logger log = c.make(LogLevel::debug);
  LogContext ctx{&log, "tv.example.plugin"};
  auto* handle = reinterpret_cast<VspHostContext>(&ctx);
  Logger::vsp_log_callback(handle, VSP_LOG_INFO, "hello");
  Logger::vsp_log_callback(handle, 99, "odd level");
  Logger::vsp_log_callback(handle, VSP_LOG_ERROR, nullptr);
  Logger::vsp_log_callback(nullptr, VSP_LOG_ERROR, "no context");  // ignored, no crash
  ASSERT_EQ(c.lines.size(), 3u);
  EXPECT_EQ(c.lines[0], "vshost: info: [tv.example.plugin] hello");
  EXPECT_NE(c.lines[1].find("unknown level 99"), std::string::npos);
  EXPECT_NE(c.lines[1].find("error"), std::string::npos);
  EXPECT_NE(c.lines[2].find("(null message)"), std::string::npos);
}

TEST(HostLogger, ConcurrentCallersNeverInterleave) {
  Capture c;
  Logger log = c.make(LogLevel::debug);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&log, t] {
      for (int i = 0; i < 200; ++i) log.info("thread " + std::to_string(t) + " line " + std::to_string(i));
    });
  }
  for (auto& th : threads) th.join();
  ASSERT_EQ(c.lines.size(), 800u);
  for (const auto& line : c.lines) EXPECT_EQ(line.rfind("vshost: info: [host] thread ", 0), 0u) << line;
}
