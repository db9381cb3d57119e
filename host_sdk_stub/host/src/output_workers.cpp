#include "faceover/host/output_workers.h"

#include <algorithm>

namespace faceover::host {

OutputWorkers::OutputWorkers(int width_px, int height_px, std::size_t layer_count, std::size_t depth, bool realtime,
                             Sink record, Sink monitor)
    : realtime_(realtime) {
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
  for (auto& w : workers_) w->thread = std::thread([this, wp = w.get()] { run(*wp); });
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
  std::unique_lock lock(mutex_);
  for (;;) {
    w.wake.wait(lock, [&] { return stop_ || !w.queue.empty(); });
    if (stop_) return;
    OutputFrame* frame = w.queue.front();
    w.queue.pop_front();
    const bool skip = error_ != nullptr;
    lock.unlock();
    std::exception_ptr failed;
    if (!skip) {
      try {
        w.sink(*frame);
      } catch (...) {
        failed = std::current_exception();
      }
    }
    lock.lock();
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

std::size_t OutputWorkers::in_flight() const {
  std::lock_guard lock(mutex_);
  return frames_.size() - free_.size();
}

}  // namespace faceover::host
