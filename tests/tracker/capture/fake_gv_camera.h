// Test helper: Aravis' own GigE Vision fake camera (arv-fake-gv-camera-0.8) as a child
// process on 127.0.0.1, so tests speak real GVCP/GVSP over loopback.
//
// Only one fake camera can own 127.0.0.1:3956 (the GVCP port). A second instance does not
// exit: it keeps running without the port and never answers. So start() waits until the
// port is free, spawns the camera with a unique serial, and then checks in /proc that its
// own child holds the port; if another process won the race it kills its child and waits.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace faceover::capture::testing {

class FakeGvCamera {
 public:
  // The serial makes the device id ("Aravis-Fake-<serial>") ours and no one else's.
  explicit FakeGvCamera(std::string serial) : serial_(std::move(serial)) {}
  ~FakeGvCamera() { stop(); }
  FakeGvCamera(const FakeGvCamera&) = delete;
  FakeGvCamera& operator=(const FakeGvCamera&) = delete;

  std::string device_id() const { return "Aravis-Fake-" + serial_; }

  static bool installed() { return std::filesystem::exists("/usr/bin/arv-fake-gv-camera-0.8"); }

  // Returns false when the port stayed taken for `patience`.
  bool start(std::chrono::milliseconds patience = std::chrono::milliseconds(30000)) {
    const auto give_up = std::chrono::steady_clock::now() + patience;
    while (std::chrono::steady_clock::now() < give_up) {
      if (!gvcp_port_inode().empty()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // someone else's camera
        continue;
      }
      spawn();
      for (int i = 0; i < 50; ++i) {  // up to 1 s for it to bind
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (owns_port()) return true;
        if (!alive()) break;
      }
      stop();  // lost the race or failed: try again
    }
    return false;
  }

  // Kills the camera at once (SIGKILL), like pulling the cable.
  void kill_hard() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill_hard();
  }

 private:
  void spawn() {
    std::vector<std::string> args{"arv-fake-gv-camera-0.8", "-i", "127.0.0.1", "-s", serial_};
    std::vector<char*> argv;
    for (auto& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    if (posix_spawn(&pid, "/usr/bin/arv-fake-gv-camera-0.8", &actions, nullptr, argv.data(), environ) != 0)
      pid = -1;
    posix_spawn_file_actions_destroy(&actions);
    pid_ = pid;
  }

  bool alive() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }

  bool owns_port() const { return pid_owns_port(pid_); }

 public:
  // The socket inode bound to 127.0.0.1:3956 (0100007F:0F74 in /proc/net/udp), or "".
  static std::string gvcp_port_inode() {
    std::ifstream udp("/proc/net/udp");
    std::string line;
    std::getline(udp, line);  // header
    while (std::getline(udp, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retrnsmt, uid, timeout, inode;
      fields >> slot >> local >> remote >> state >> queues >> timer >> retrnsmt >> uid >> timeout >> inode;
      if (local == "0100007F:0F74") return inode;
    }
    return {};
  }

  // Whether process `pid` holds the socket bound to 127.0.0.1:3956.
  static bool pid_owns_port(pid_t pid) {
    const std::string inode = gvcp_port_inode();
    if (inode.empty() || pid <= 0) return false;
    const std::string wanted = "socket:[" + inode + "]";
    std::error_code ec;
    for (const auto& fd : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
      std::error_code link_ec;
      if (std::filesystem::read_symlink(fd.path(), link_ec).string() == wanted) return true;
    }
    return false;
  }


 private:
  std::string serial_;
  pid_t pid_ = -1;
};

}  // namespace faceover::capture::testing
