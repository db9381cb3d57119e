#include "faceover/host/output_workers.h"

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>

namespace faceover::host {

OutputWorkers::OutputWorkers(int width_px, int height_px, std::size_t layer_count, std::size_t depth, bool realtime,
                             Sink record, Sink monitor, int writer_nice, std::function<void()> on_record_start)
    : realtime_(realtime), writer_nice_(writer_nice), on_record_start_(std::move(on_record_start)) {
  for (std::size_t i = 0; i < std::max<std::size_t>(depth, 1); ++i) {
    auto f = std::make_unique<OutputFrame>();
    f->composite = Layer(width_px, height_px, LayerFormat::rgba16f);
    for (std::size_t l = 0; l < layer_count; ++l) f->layers.emplace_back(width_px, height_px, LayerFormat::rgba16f);
    f->records.resize(layer_count);
    free_.push_back(f.get());
    frames_.push_back(std::move(f));
  }
  users_.assign(frames_.size(), 0);
  for (Sink* s : {&record, &monitor}) {
    if (!*s) continue;
    auto w = std::make_unique<Worker>();
    w->sink = std::move(*s);
    if (s == &record) record_ = w.get();
    workers_.push_back(std::move(w));
  }
  for (auto& w : workers_) {
    w->thread = std::thread([this, wp = w.get()] { run(*wp); });
    // Named, so `top -H` and /proc/<pid>/task/*/comm tell the writers apart.
    pthread_setname_np(w->thread.native_handle(), w.get() == record_ ? "vshost-record" : "vshost-monitor");
  }
  std::unique_lock lock(mutex_);
  started_cv_.wait(lock, [this] { return started_ == workers_.size(); });
}

OutputWorkers::~OutputWorkers() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  for (auto& w : workers_) w->wake.notify_all();
  for (auto& w : workers_) {
    if (w->thread.joinable()) w->thread.join();
  }
}

void OutputWorkers::rethrow_locked() {
  if (error_) {
    std::exception_ptr e = error_;
    std::rethrow_exception(e);
  }
}

OutputFrame* OutputWorkers::acquire() {
  std::unique_lock lock(mutex_);
  rethrow_locked();
  if (free_.empty()) {
    if (realtime_) {
      ++dropped_;
      return nullptr;
    }
    freed_.wait(lock, [&] { return !free_.empty() || error_; });
    rethrow_locked();
  }
  OutputFrame* f = free_.front();
  free_.pop_front();
  return f;
}

void OutputWorkers::submit(OutputFrame* frame) {
  std::unique_lock lock(mutex_);
  rethrow_locked();
  const auto index = static_cast<std::size_t>(
      std::find_if(frames_.begin(), frames_.end(), [&](const auto& p) { return p.get() == frame; }) - frames_.begin());
  if (workers_.empty()) {
    free_.push_back(frame);
    return;
  }
  users_[index] = static_cast<int>(workers_.size());
  for (auto& w : workers_) {
    w->queue.push_back(frame);
    w->wake.notify_one();
  }
}

void OutputWorkers::submit_records_only(uint64_t tick_index, uint64_t host_time_ns,
                                        const std::vector<FrameRecord>& records) {
  if (record_ == nullptr) return;
  auto f = std::make_unique<OutputFrame>();  // no pixels: a few hundred bytes per layer
  f->tick_index = tick_index;
  f->host_time_ns = host_time_ns;
  f->records = records;
  f->records_only = true;
  std::unique_lock lock(mutex_);
  rethrow_locked();
  record_->queue.push_back(f.get());
  records_only_.push_back(std::move(f));
  record_->wake.notify_one();
}

void OutputWorkers::release(OutputFrame* frame) {
  // Called with mutex_ held.
  if (frame->records_only) {
    // Taken in order by the one record worker: it is the oldest entry.
    records_only_.pop_front();
    freed_.notify_all();
    return;
  }
  const auto index = static_cast<std::size_t>(
      std::find_if(frames_.begin(), frames_.end(), [&](const auto& p) { return p.get() == frame; }) - frames_.begin());
  if (--users_[index] == 0) {
    free_.push_back(frame);
    freed_.notify_all();
  }
}

void OutputWorkers::run(Worker& w) {
  if (writer_nice_ > 0) {
    // Linux: nice is per thread; threads this one creates inherit it.
    const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
    errno = 0;
    const int now = ::getpriority(PRIO_PROCESS, tid);
    if (errno == 0) (void)::setpriority(PRIO_PROCESS, tid, std::min(now + writer_nice_, 19));
  }
  if (&w == record_ && on_record_start_) {
    try {
      on_record_start_();
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
      freed_.notify_all();
    }
  }
  std::unique_lock lock(mutex_);
  ++started_;
  started_cv_.notify_all();
  for (;;) {
    w.wake.wait(lock, [&] { return stop_ || !w.queue.empty(); });
    if (stop_) return;
    OutputFrame* frame = w.queue.front();
    w.queue.pop_front();
    const bool skip = error_ != nullptr;
    lock.unlock();
    std::exception_ptr failed;
    const auto t0 = std::chrono::steady_clock::now();
    if (!skip) {
      try {
        w.sink(*frame);
      } catch (...) {
        failed = std::current_exception();
      }
    }
    const auto ns = static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
    lock.lock();
    if (!frame->records_only) {
      ++w.timing.frames;
      w.timing.total_ns += ns;
      w.timing.max_ns = std::max(w.timing.max_ns, ns);
    }
    if (failed && !error_) error_ = failed;
    release(frame);
    if (failed) freed_.notify_all();
  }
}

void OutputWorkers::drain() {
  std::unique_lock lock(mutex_);
  freed_.wait(lock, [&] { return (free_.size() == frames_.size() && records_only_.empty()) || error_; });
  rethrow_locked();
}

OutputWorkers::SinkTiming OutputWorkers::record_timing() const {
  std::lock_guard lock(mutex_);
  return record_ != nullptr ? record_->timing : SinkTiming{};
}

OutputWorkers::SinkTiming OutputWorkers::monitor_timing() const {
  std::lock_guard lock(mutex_);
  for (const auto& w : workers_) {
    if (w.get() != record_) return w->timing;
  }
  return SinkTiming{};
}

std::size_t OutputWorkers::in_flight() const {
  std::lock_guard lock(mutex_);
  return frames_.size() - free_.size();
}

}  // namespace faceover::host
