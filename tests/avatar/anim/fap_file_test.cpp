#include "faceover/anim/fap_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <sstream>

#include "faceover/support/error.h"

using namespace faceover::anim;

namespace {

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("faceover_fap_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

FapFrame frame(int i) {
  FapFrame f;
  f.timecode = faceover::Timecode::parse("10:00:00:00", faceover::FrameRate{}).plus(i);
  f.source_timestamp_ns = 1'000'000'000ull + static_cast<uint64_t>(i) * 40'000'000ull;
  f.source_sequence = static_cast<uint64_t>(100 + i);
  f.latency_frames = 6;
  f.tracked = i % 3 != 0;
  f.confidence = 0.5f;
  for (int n : {3, 4, 5, 19, 20, 48, 49, 50, 53, 54, 59, 60}) {
    f.mask.set(static_cast<size_t>(n - 1));
    f.fap[static_cast<size_t>(n - 1)] = static_cast<float>((n * 37 + i * 11) % 700 - 300);
  }
  f.fap[3 - 1] = 0;  // masked zero: must survive as a masked 0, not vanish
  return f;
}

// An independent reader following Xface FAPFile::open's token rules (standards.md §2.1):
// whitespace tokens via operator>>, '#' lines skipped, 4 header tokens, then per frame
// exactly 68 mask ints and a value list whose first token is the row index (used as an
// index into a pre-sized vector, unchecked in Xface — checked here).
struct XfaceFrames {
  int fps = 0;
  std::vector<std::vector<float>> faps;
};
XfaceFrames xface_open(const std::string& text) {
  std::stringstream clean;
  std::istringstream lines(text);
  std::string l;
  while (std::getline(lines, l))
    if (l.empty() || l[0] != '#') clean << l << '\n';
  XfaceFrames out;
  float version = 0, fps = 0;
  std::string name;
  int n = 0;
  clean >> version >> name >> fps >> n;
  out.fps = static_cast<short>(fps);
  out.faps.assign(static_cast<size_t>(n), std::vector<float>(68, 0.0f));
  for (int f = 0; f < n; ++f) {
    int mask[68];
    for (int& m : mask) {
      if (!(clean >> m)) throw std::runtime_error("mask truncated");
    }
    int row = -1;
    clean >> row;
    if (row < 0 || row >= n) throw std::runtime_error("row out of range");
    for (int k = 0; k < 68; ++k) {
      if (!mask[k]) continue;
      const int tokens = k == 0 ? 4 : (k == 1 ? 6 : 1);
      for (int t = 0; t < tokens; ++t) {
        std::string tok;
        clean >> tok;
        out.faps[static_cast<size_t>(row)][static_cast<size_t>(k)] = static_cast<float>(std::atof(tok.c_str()));
      }
    }
  }
  std::string rest;
  if (clean >> rest) throw std::runtime_error("trailing tokens");
  return out;
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_fap(text, "bad.fap");
  } catch (const faceover::Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string mask_line(std::initializer_list<int> set, int entries = 68) {
  std::string s;
  for (int k = 1; k <= entries; ++k) {
    bool on = false;
    for (int n : set) on |= n == k;
    s += on ? "1" : "0";
    s += k < entries ? " " : "\n";
  }
  return s;
}

}  // namespace

TEST(AnimFapFile, RecorderWritesWhatTheStrictReaderAndXfaceRulesReadBack) {
  FapRecorder rec("faceover test");  // whitespace in the name is replaced
  for (int i = 0; i < 5; ++i) rec.add(frame(i));
  const auto dir = temp_dir();
  const auto path = dir / "out.fap";
  rec.save(path);
  const FapFile back = read_fap_file(path);
  EXPECT_EQ(back.name, "faceover_test");
  EXPECT_EQ(back.fps, 25.0);
  ASSERT_EQ(back.frames.size(), 5u);
  EXPECT_EQ(back.mask_entries, 68);
  for (int i = 0; i < 5; ++i) {
    const FapFrame f = frame(i);
    EXPECT_EQ(back.frames[static_cast<size_t>(i)].mask, f.mask);
    for (int n = 0; n < 68; ++n) EXPECT_EQ(back.frames[static_cast<size_t>(i)].value[static_cast<size_t>(n)], std::round(f.fap[static_cast<size_t>(n)]));
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(text.substr(0, text.find('\n')), "2.1 faceover_test 25 5");
  const XfaceFrames x = xface_open(text);
  EXPECT_EQ(x.fps, 25);
  ASSERT_EQ(x.faps.size(), 5u);
  for (int i = 0; i < 5; ++i)
    for (int n = 0; n < 68; ++n)
      EXPECT_EQ(x.faps[static_cast<size_t>(i)][static_cast<size_t>(n)], std::round(frame(i).fap[static_cast<size_t>(n)]));

  // The timecode sidecar: one row per frame, joined by index.
  std::ifstream sc(timecode_sidecar_path(path));
  std::string header, row0, row4, line;
  std::getline(sc, header);
  std::getline(sc, row0);
  for (int i = 1; i < 5; ++i) std::getline(sc, line);
  row4 = line;
  EXPECT_EQ(header, "frame,timecode,rate,source_timestamp_ns,source_sequence,latency_frames,tracked,confidence");
  EXPECT_EQ(row0, "0,10:00:00:00,25,1000000000,100,6,0,0.5000");
  EXPECT_EQ(row4, "4,10:00:00:04,25,1160000000,104,6,1,0.5000");
  std::filesystem::remove_all(dir);
}

TEST(AnimFapFile, ReadsTheXfaceJoySample) {
  const std::filesystem::path sample = FACEOVER_SOURCE_DIR "/../shared/reference/xface-joy-sample.fap";
  if (!std::filesystem::exists(sample)) GTEST_SKIP() << sample << " absent";
  const FapFile f = read_fap_file(sample);
  EXPECT_EQ(f.version, "2.1");
  EXPECT_EQ(f.fps, 25.0);
  ASSERT_EQ(f.frames.size(), 108u);
  EXPECT_EQ(f.frames[0].mask.count(), 42u);
  EXPECT_FALSE(f.frames[0].mask.test(0));
  EXPECT_TRUE(f.frames[0].mask.test(2));
  // Frame 0's value line starts "0 0 10 10 0 0": index 0, then FAP 3 = 0, FAP 4 = 10,
  // FAP 5 = 10, FAP 6 = 0.
  EXPECT_EQ(f.frames[0].value[2], 0);
  EXPECT_EQ(f.frames[0].value[3], 10);
  EXPECT_EQ(f.frames[0].value[4], 10);
  EXPECT_EQ(f.frames[0].value[5], 0);
  // And the independent Xface-rule reader agrees on every value.
  std::ifstream in(sample);
  std::stringstream ss;
  ss << in.rdbuf();
  const XfaceFrames x = xface_open(ss.str());
  for (size_t i = 0; i < 108; ++i)
    for (size_t n = 2; n < 68; ++n) EXPECT_EQ(x.faps[i][n], f.frames[i].value[n]) << i << " " << n;
}

TEST(AnimFapFile, AcceptsGretaSixtyNineEntryMasks) {
  std::string t = "2.1 greta 25 2\n";
  t += mask_line({1, 3, 69}, 69) + "0 7 120 5\n";
  t += mask_line({3}, 69) + "1 -40\n";
  const FapFile f = parse_fap(t, "greta.fap");
  EXPECT_EQ(f.mask_entries, 69);
  ASSERT_EQ(f.frames.size(), 2u);
  ASSERT_EQ(f.frames[0].viseme.size(), 1u);
  EXPECT_EQ(f.frames[0].viseme[0], 7);
  EXPECT_EQ(f.frames[0].value[2], 120);
  EXPECT_EQ(f.frames[1].value[2], -40);
  // And Xface's FAP 1 with 4 tokens / FAP 2 with 6 in a 68-entry file.
  std::string x = "2.1 x 25 1\n" + mask_line({1, 2, 3}) + "0 1 2 32 0 1 40 2 10 0 0 300\n";
  const FapFile g = parse_fap(x, "x.fap");
  EXPECT_EQ(g.frames[0].viseme.size(), 4u);
  EXPECT_EQ(g.frames[0].expression.size(), 6u);
  EXPECT_EQ(g.frames[0].value[2], 300);
}

TEST(AnimFapFile, MalformedInputsFailClearly) {
  const std::string ok_mask = mask_line({3, 48});
  EXPECT_EQ(error_of(""), "bad.fap: empty .fap file (expected the header 'version name fps frames')");
  EXPECT_NE(error_of("2.1 name 25\n").find("bad.fap:1: header must be 'version name fps frames' (4 tokens), got 3"), std::string::npos);
  EXPECT_NE(error_of("2.1 name fast 1\n").find("bad.fap:1: header fps 'fast'"), std::string::npos);
  EXPECT_NE(error_of("2.1 name 25 -1\n").find("frame count '-1'"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 1\n" + mask_line({3}, 67) + "0 5\n").find("bad.fap:2: frame 0 mask has 67 entries"), std::string::npos);
  std::string m2 = ok_mask;
  m2[4] = '2';
  EXPECT_NE(error_of("2.1 n 25 1\n" + m2 + "0 5 6\n").find("bad.fap:2: mask entry 3 is '2'"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 1\n" + ok_mask + "0 5\n").find("bad.fap:3: frame 0 has 1 values; its mask asks for 2"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 1\n" + ok_mask + "0 5 x7\n").find("bad.fap:3: value 2 (FAP 48) 'x7' is not a number"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 2\n" + ok_mask + "0 5 6\n" + ok_mask + "2 5 6\n").find("bad.fap:5: frame index 2 where 1 was expected"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 2\n" + ok_mask + "0 5 6\n").find("file ends after 1 frames; the header declares 2"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 1\n" + ok_mask + "0 5 6\n7 7\n").find("bad.fap:4: content after the 1 frames"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 1\n" + ok_mask).find("has a mask but no value line"), std::string::npos);
  EXPECT_NE(error_of("2.1 n 25 2\n" + ok_mask + "0 5 6\n" + mask_line({3, 48}, 69) + "1 5 6\n").find("earlier frames 68"), std::string::npos);
  // Comments are allowed anywhere.
  EXPECT_NO_THROW((void)parse_fap("# made by hand\n2.1 n 25 1\n# frame 0\n" + ok_mask + "0 5 6\n", "c.fap"));
  EXPECT_THROW((void)read_fap_file("/nonexistent/none.fap"), faceover::Error);
}

TEST(AnimFapFile, WriterRefusesWhatItCannotWrite) {
  FapFile f;
  f.frames.resize(1);
  f.frames[0].mask.set(0);
  EXPECT_THROW((void)format_fap(f), faceover::Error);
  FapRecorder empty;
  EXPECT_THROW(empty.save(temp_dir() / "never.fap"), faceover::Error);
}
