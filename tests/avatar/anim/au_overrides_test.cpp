#include "faceover/anim/au_overrides.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "faceover/anim/chain.h"
#include "faceover/support/error.h"

using namespace faceover::anim;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("faceover_au_overrides_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const faceover::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AuOverrides, DefaultIsTheExactIdentityAndNanStaysMissing) {
  const AuResponse r;
  EXPECT_TRUE(r.is_identity());
  for (double x : {0.0, 0.1, 0.3333, 0.7, 1.0}) EXPECT_EQ(r.apply(x), x);
  EXPECT_TRUE(std::isnan(r.apply(std::nan(""))));
  AuResponse muted;
  muted.mute = true;
  EXPECT_TRUE(std::isnan(muted.apply(std::nan(""))));
}

TEST(AuOverrides, CurveFollowsTheFormula) {
  AuResponse r;
  r.offset = -0.1;
  r.gain = 2.0;
  r.gamma = 2.0;
  // v = max(0.5 - 0.1, 0) * 2 = 0.8; y = 1 - (1 - 0.8)^2 = 0.96
  EXPECT_NEAR(r.apply(0.5), 0.96, 1e-12);
  // below the dead zone: 0; saturated above 1/gain + 0.1
  EXPECT_EQ(r.apply(0.05), 0.0);
  EXPECT_EQ(r.apply(0.9), 1.0);
  // gamma 1, gain 1: a pure offset
  AuResponse shift;
  shift.offset = 0.2;
  shift.gain = 1.0;
  shift.gamma = 1.0;
  EXPECT_NEAR(shift.apply(0.3), 0.5, 1e-12);
  // monotonic non-decreasing over the whole range
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const double y = r.apply(i / 100.0);
    EXPECT_GE(y, last);
    EXPECT_GE(y, 0.0);
    EXPECT_LE(y, 1.0);
    last = y;
  }
  AuResponse muted;
  muted.mute = true;
  EXPECT_EQ(muted.apply(1.0), 0.0);
}

TEST(AuOverrides, ForAuByFacsNumber) {
  AuOverrides o;
  o.for_au(26).mute = true;
  EXPECT_TRUE(o.au[7].mute);
  o.for_au(2).gain = 0.5;
  EXPECT_EQ(o.au[0].gain, 0.5);
  EXPECT_THROW(o.for_au(1), faceover::Error);
}

TEST(AuOverrides, FirSettingsSetTheChainLatency) {
  AuOverrides o;
  EXPECT_EQ(o.chain_latency_frames(25.0), static_cast<int>(AnimationChain(ChainConfig{}).latency_frames()));
  o.for_au(12).rise_s = 0.1;
  o.for_au(6).rise_s = 0.1;
  o.max_latency_frames = 13;
  ChainConfig c;
  c.au_overrides = o;
  const AnimationChain chain(c);
  EXPECT_EQ(static_cast<int>(chain.latency_frames()), o.chain_latency_frames(25.0));
  EXPECT_EQ(o.natural_delay_frames(4, 25.0), natural_half_length(0.1, 25.0));
  // the cap binds
  o.max_latency_frames = 1;
  EXPECT_EQ(o.chain_latency_frames(25.0), 1);
  DynamicsConfig d;
  o.configure(d);
  EXPECT_EQ(d.max_latency_frames, 1);
  EXPECT_EQ(d.rise_s[channel_index(Channel::Au12)], 0.1);
  EXPECT_EQ(d.rise_s[channel_index(Channel::Au26)], DynamicsConfig{}.rise_s[channel_index(Channel::Au26)]);
}

TEST(AuOverrides, SavedUnderItsOwnKeyKeepingTheRestOfTheProfile) {
  const fs::path dir = temp_dir("save");
  const fs::path p = dir / "actor.json";
  write(p, R"({"format": "faceover.actor_profile", "version": 1, "templates": {"left": "a.png"}, "future_key": [1, 2]})");
  AuOverrides o;
  o.for_au(26).mute = true;
  o.for_au(12).gain = 1.5;
  o.for_au(12).offset = -0.05;
  o.for_au(12).gamma = 0.8;
  o.for_au(12).rise_s = 0.3;
  o.max_latency_frames = 8;
  save_au_overrides(p, o);
  const auto j = nlohmann::json::parse(read(p));
  EXPECT_EQ(j.at("format"), "faceover.actor_profile");
  EXPECT_EQ(j.at("templates").at("left"), "a.png");
  EXPECT_EQ(j.at("future_key"), nlohmann::json::parse("[1, 2]"));
  EXPECT_EQ(j.at("au_overrides").at("version"), 1);
  EXPECT_EQ(load_au_overrides(p), o);
  // a profile without the key reads as the identity
  const fs::path bare = dir / "bare.json";
  write(bare, R"({"format": "faceover.actor_profile", "version": 1})");
  EXPECT_TRUE(load_au_overrides(bare).is_identity());
}

TEST(AuOverrides, DamagedProfileIsRefusedAndNotOverwritten) {
  const fs::path dir = temp_dir("damaged");
  const fs::path p = dir / "actor.json";
  const std::string damaged = R"({"format": "faceover.actor_profile", "vers)";
  write(p, damaged);
  AuOverrides o;
  o.for_au(26).mute = true;
  const std::string e = error_of([&] { save_au_overrides(p, o); });
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  EXPECT_EQ(read(p), damaged);
  EXPECT_NE(error_of([&] { (void)load_au_overrides(dir / "missing.json"); }).find("cannot open"), std::string::npos);
}

TEST(AuOverrides, BadFieldsNameTheField) {
  auto err = [](const std::string& block) {
    return error_of([&] { (void)au_overrides_from_profile_json(R"({"au_overrides": )" + block + "}", "p.json"); });
  };
  EXPECT_NE(err(R"({"version": 2})").find("au_overrides.version 2 is not supported"), std::string::npos);
  EXPECT_NE(err(R"({"aus": {}})").find("au_overrides.version is missing"), std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "aus": {"26": {"gain": -1}}})").find("au_overrides.aus.26.gain must be >= 0"),
            std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "aus": {"26": {"gamma": 0}}})").find("au_overrides.aus.26.gamma must be > 0"),
            std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "aus": {"27": {}}})").find("AU27 is not one the tracker reports"), std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "aus": {"x": {}}})").find("'x' is not a FACS number"), std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "aus": {"26": {"mute": 1}}})").find("aus.26.mute must be true or false"),
            std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "max_latency_frames": -2})").find("max_latency_frames must be an integer"),
            std::string::npos);
  EXPECT_NE(err(R"({"version": 1, "aus": {"26": {"rise_s": "fast"}}})").find("aus.26.rise_s must be a number"),
            std::string::npos);
  EXPECT_NE(err(R"([1])").find("au_overrides must be an object"), std::string::npos);
  EXPECT_EQ(err(R"({"version": 1})"), "");
}

TEST(AuOverrides, MergedIntoProfileKeysOrRefusedBeforeAnythingIsWritten) {
  AuOverrides o;
  o.for_au(26).mute = true;
  // Into the keys a profile keeps (what faceover-studio hands ActorProfile::save).
  const std::string merged = profile_json_with_au_overrides(R"({"future_key": 3, "au_overrides": {"version": 1}})", o, "a.json");
  const auto j = nlohmann::json::parse(merged);
  EXPECT_EQ(j.at("future_key"), 3);
  EXPECT_EQ(au_overrides_from_profile_json(merged, "a.json"), o);
  EXPECT_EQ(au_overrides_from_profile_json(profile_json_with_au_overrides("", o, "a.json"), "a.json"), o);
  // Overrides that would not load are refused with the field, not returned.
  AuOverrides bad;
  bad.for_au(4).gain = -2;
  const std::string e = error_of([&] { (void)profile_json_with_au_overrides("{}", bad, "a.json"); });
  EXPECT_NE(e.find("a.json"), std::string::npos) << e;
  EXPECT_NE(e.find("au_overrides.aus.4.gain must be >= 0"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { (void)profile_json_with_au_overrides("[1]", o, "a.json"); }).find("not a JSON object"),
            std::string::npos);
}

TEST(AuOverrides, ChainMutesAndReshapesLiveFromTheNextTick) {
  ChainConfig c;
  c.secondary.blink_enabled = false;
  c.secondary.idle_enabled = false;
  AnimationChain chain(c);
  const auto tc0 = faceover::Timecode::parse("10:00:00:00", faceover::FrameRate{});
  TrackSample s;
  s.found = true;
  s.au[7] = 1.0f;  // AU26 wide open
  s.confidence = 1;
  int t = 0;
  auto run = [&](int n) {
    FapFrame f;
    for (int i = 0; i < n; ++i) {
      chain.push(s);
      f = chain.tick(tc0.plus(t++), 0);
    }
    return f;
  };
  const FapFrame open = run(30);
  ASSERT_GT(open.fap[2], 100) << "open_jaw (FAP 3) moves with AU26 unmuted";
  AuOverrides o;
  o.for_au(26).mute = true;
  chain.set_au_overrides(o);
  const FapFrame muted = run(30);  // longer than the FIR
  EXPECT_EQ(muted.fap[2], 0) << "a muted AU26 leaves open_jaw at rest";
  EXPECT_EQ(muted.au[7], 0.0f);
  // half gain on a sustained input: half the activation once the FIR has settled
  o.for_au(26) = AuResponse{};
  o.for_au(26).gain = 0.5;
  chain.set_au_overrides(o);
  const FapFrame half = run(30);
  EXPECT_NEAR(half.au[7], 0.5f, 1e-6);
}
