#include "faceover/host/output_workers.h"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <cerrno>

#include "faceover/support/error.h"

using namespace faceover;
using namespace faceover::host;

TEST(HostOutputWorkers, OfflineWaitsSoEveryFrameIsWrittenInTickOrder) {
  std::mutex m;
  std::vector<uint64_t> recorded, monitored;
  {
    OutputWorkers w(
        8, 4, 2, 2, /*realtime=*/false,
        [&](const OutputFrame& f) {
          std::this_thread::sleep_for(std::chrono::milliseconds(3));  // a slow writer
          std::lock_guard l(m);
          recorded.push_back(f.tick_index);
        },
        [&](const OutputFrame& f) {
          std::lock_guard l(m);
          monitored.push_back(f.tick_index);
        });
    for (uint64_t t = 0; t < 20; ++t) {
      OutputFrame* f = w.acquire();
      ASSERT_NE(f, nullptr);
      EXPECT_EQ(f->layers.size(), 2u);
      EXPECT_EQ(f->composite.format(), LayerFormat::rgba16f);
      f->tick_index = t;
      w.submit(f);
    }
    w.drain();
    EXPECT_EQ(w.dropped(), 0u);
    EXPECT_EQ(w.in_flight(), 0u);
  }
  std::vector<uint64_t> expected(20);
  for (uint64_t t = 0; t < 20; ++t) expected[t] = t;
  EXPECT_EQ(recorded, expected);
  EXPECT_EQ(monitored, expected);
}

TEST(HostOutputWorkers, RealtimeCountsADropWhenEveryFrameIsQueued) {
  std::atomic<bool> release{false};
  std::atomic<int> written{0};
  OutputWorkers w(
      4, 4, 1, 2, /*realtime=*/true,
      [&](const OutputFrame&) {
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++written;
      },
      {});
  for (int i = 0; i < 2; ++i) w.submit(w.acquire());
  EXPECT_EQ(w.acquire(), nullptr);  // both frames are held by the stuck writer
  EXPECT_EQ(w.acquire(), nullptr);
  EXPECT_EQ(w.dropped(), 2u);
  release = true;
  w.drain();
  EXPECT_EQ(written, 2);
  EXPECT_NE(w.acquire(), nullptr);
}

TEST(HostOutputWorkers, AWriterErrorReachesTheTickThread) {
  OutputWorkers w(
      4, 4, 1, 3, false, [](const OutputFrame& f) {
        if (f.tick_index == 1) throw Error("EXR 'x': disk full");
      },
      {});
  for (uint64_t t = 0; t < 2; ++t) {
    OutputFrame* f = w.acquire();
    f->tick_index = t;
    w.submit(f);
  }
  try {
    w.drain();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "EXR 'x': disk full");
  }
}

// A dropped realtime frame keeps its record: the records-only entry reaches the record
// sink (and only it), without pixels, in tick order behind the frames already queued.
TEST(HostOutputWorkers, ADroppedFrameKeepsItsRecordsInTickOrder) {
  std::atomic<bool> release{false};
  std::mutex m;
  std::vector<std::pair<uint64_t, bool>> recorded;  // tick, records_only
  std::vector<uint64_t> monitored;
  {
    OutputWorkers w(
        4, 4, 2, 2, /*realtime=*/true,
        [&](const OutputFrame& f) {
          while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
          std::lock_guard l(m);
          recorded.emplace_back(f.tick_index, f.records_only);
          EXPECT_EQ(f.records.size(), 2u);
          if (f.records_only) {
            EXPECT_TRUE(f.records[0].output_dropped);
            EXPECT_EQ(f.records[1].tick_index, f.tick_index);
            EXPECT_TRUE(f.layers.empty());
          }
        },
        [&](const OutputFrame& f) {
          std::lock_guard l(m);
          monitored.push_back(f.tick_index);
        });
    for (uint64_t t = 0; t < 5; ++t) {
      OutputFrame* f = w.acquire();
      if (f == nullptr) {
        std::vector<FrameRecord> records(2);
        for (auto& r : records) {
          r.tick_index = t;
          r.output_dropped = true;
        }
        w.submit_records_only(t, 1000 + t, records);
        continue;
      }
      f->tick_index = t;
      f->records_only = false;
      w.submit(f);
    }
    EXPECT_EQ(w.dropped(), 3u);  // ticks 2, 3, 4: both frames held by the stuck writer
    release = true;
    w.drain();
    EXPECT_EQ(w.in_flight(), 0u);
  }
  const std::vector<std::pair<uint64_t, bool>> expected{{0, false}, {1, false}, {2, true}, {3, true}, {4, true}};
  EXPECT_EQ(recorded, expected);
  EXPECT_EQ(monitored, (std::vector<uint64_t>{0, 1}));  // nothing to show for a dropped tick
}

// --realtime writers run below the tick's priority, and so does whatever they start
// (OpenEXR's pool is created in on_record_start, on the record thread).
TEST(HostOutputWorkers, WritersRunAtTheLowerPriorityAndWhatTheyStartInheritsIt) {
  const auto nice_of_this_thread = [] {
    errno = 0;
    return ::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)));
  };
  const int tick_nice = nice_of_this_thread();
  // The kernel caps nice at 19: when the test run itself is already at nice 15 or more
  // (e.g. started under `nice -n 15`), a writer 5 steps lower cannot be told apart from
  // the tick thread, so there is nothing to measure. CI and scripts/test run at nice 0.
  if (tick_nice + 5 > 19) GTEST_SKIP() << "already at nice " << tick_nice << "; the kernel caps nice at 19";
  std::atomic<int> record_nice{-100}, monitor_nice{-100}, started_nice{-100}, frames_before_start{-1};
  std::atomic<int> frames{0};
  {
    OutputWorkers w(
        4, 4, 1, 2, /*realtime=*/true,
        [&](const OutputFrame&) {
          record_nice = nice_of_this_thread();
          ++frames;
        },
        [&](const OutputFrame&) { monitor_nice = nice_of_this_thread(); }, /*writer_nice=*/5,
        [&] {
          frames_before_start = frames.load();
          std::thread child([&] { started_nice = nice_of_this_thread(); });
          child.join();
        });
    w.submit(w.acquire());
    w.drain();
  }
  EXPECT_EQ(frames_before_start, 0);
  EXPECT_EQ(record_nice, tick_nice + 5);
  EXPECT_EQ(monitor_nice, tick_nice + 5);
  EXPECT_EQ(started_nice, tick_nice + 5);
  EXPECT_EQ(nice_of_this_thread(), tick_nice);  // the tick's own priority is untouched
}

TEST(HostOutputWorkers, AFailingRecordStartReachesTheTickThread) {
  OutputWorkers w(4, 4, 1, 2, false, [](const OutputFrame&) {}, {}, 0, [] { throw Error("pool: cannot start"); });
  try {
    // The error reaches whichever of these comes after the record thread failed.
    w.submit(w.acquire());
    w.drain();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "pool: cannot start");
  }
}
