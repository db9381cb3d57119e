// The avatar layer's warm-up (issue 14: no tick pays for an avatar's first draw): every
// avatar, and every new render target, is drawn once off screen on the context that
// will draw it live before any tile of it is returned; a live layer (WarmUpWait::Never)
// keeps the avatar on air drawing while a new one warms up beside it, and lockstep
// (WarmUpWait::Always) waits, so a run shows the same avatar on the same tick.
//
// The observable is AvatarTile::context_draws_before (how many draws the context behind
// a tile had made before it), not wall time: a shared CI machine makes timings noisy.
// GL: EGL surfaceless (llvmpipe here).
#include "avatar_layer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "faceover/anim/fap_frame.h"
#include <opencv2/imgproc.hpp>

using namespace faceover::plugin;

namespace {

constexpr uint32_t kW = 640, kH = 360;
constexpr const char* kConfig = "faceover://default";

Settings test_settings() {
  Settings s = Settings::defaults();
  s.head_height = 0.6;
  return s;
}

// A live-layer render every 20 ms until `done(tile)` or 120 s.
template <typename Done>
std::vector<AvatarTile> render_until(AvatarLayer& layer, const Settings& s, Done done) {
  std::vector<AvatarTile> tiles;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  faceover::anim::FapFrame frame;
  while (std::chrono::steady_clock::now() < deadline) {
    tiles.push_back(layer.render(frame, s, {}));
    if (done(tiles.back())) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return tiles;
}

}  // namespace

TEST(AvatarLayer, ALiveLayerDrawsNothingUntilTheAvatarIsWarmAndThenNeverAColdContext) {
  const Settings s = test_settings();
  AvatarLayer layer(nullptr, kConfig, "", FrameFormat{kW, kH, 1.0}, s, WarmUpWait::Never);
  const auto tiles = render_until(layer, s, [](const AvatarTile& t) { return t.asset != nullptr; });
  ASSERT_NE(tiles.back().asset, nullptr) << "the generic head never became ready";
  EXPECT_GT(tiles.size(), 1u) << "render() returned the avatar at once: it waited for the load and warm-up";
  for (size_t i = 0; i + 1 < tiles.size(); ++i) {
    EXPECT_EQ(tiles[i].asset, nullptr) << "tile " << i;
    EXPECT_TRUE(tiles[i].image.empty()) << "tile " << i << ": something drawn before the avatar was warm";
  }
  EXPECT_TRUE(layer.ready());
  EXPECT_EQ(layer.warm_ups(), 1u);
  EXPECT_EQ(tiles.back().context_draws_before, 1u) << "the first tile on air is the context's second draw";
  EXPECT_FALSE(tiles.back().tight.empty());
  EXPECT_EQ(layer.take_warm_up_error(), "");
}

TEST(AvatarLayer, ASwappedAvatarWarmsUpWhileTheOneOnAirKeepsDrawing) {
  const Settings s = test_settings();
  AvatarLayer layer(nullptr, kConfig, "", FrameFormat{kW, kH, 1.0}, s, WarmUpWait::Never);
  const auto first = render_until(layer, s, [](const AvatarTile& t) { return t.asset != nullptr; });
  const auto* old_asset = first.back().asset;
  ASSERT_NE(old_asset, nullptr);
  // Another avatar (its own copy of the generic head, told apart by its address).
  auto next = load_avatar("", kConfig, "", "");
  layer.set_asset(next);
  const auto tiles = render_until(layer, s, [&](const AvatarTile& t) { return t.asset == next.get(); });
  ASSERT_EQ(tiles.back().asset, next.get()) << "the new avatar never went on air";
  ASSERT_GT(tiles.size(), 1u) << "the first render after set_asset waited for the new avatar's warm-up";
  for (size_t i = 0; i + 1 < tiles.size(); ++i) {
    EXPECT_EQ(tiles[i].asset, old_asset) << "tick " << i << " of the swap";
    EXPECT_FALSE(tiles[i].tight.empty()) << "tick " << i << ": the old avatar left the air before the new one was warm";
    EXPECT_GE(tiles[i].context_draws_before, 1u);
  }
  EXPECT_EQ(tiles.back().context_draws_before, 1u) << "the new avatar's first tile on air is its context's first draw";
  EXPECT_EQ(layer.warm_ups(), 2u);
}

TEST(AvatarLayer, ANewHeadSizeIsDrawnOnAWarmContextAndTheOldSizeUntilThen) {
  Settings s = test_settings();
  AvatarLayer layer(nullptr, kConfig, "", FrameFormat{kW, kH, 1.0}, s, WarmUpWait::Never);
  const auto first = render_until(layer, s, [](const AvatarTile& t) { return t.asset != nullptr; });
  ASSERT_NE(first.back().asset, nullptr);
  const int big = first.back().tight.height;
  s.head_height = 0.3;
  const auto tiles = render_until(layer, s, [&](const AvatarTile& t) { return t.tight.height < 0.75 * big; });
  ASSERT_LT(tiles.back().tight.height, 0.75 * big) << "the smaller head never went on air";
  ASSERT_GT(tiles.size(), 1u) << "the new size was drawn at once: render() waited for its context";
  for (size_t i = 0; i + 1 < tiles.size(); ++i) {
    EXPECT_NEAR(tiles[i].tight.height, big, 2) << "tick " << i << ": the head on air until the new size is warm";
    EXPECT_GE(tiles[i].context_draws_before, 1u);
  }
  EXPECT_EQ(tiles.back().context_draws_before, 1u);
  EXPECT_EQ(layer.warm_ups(), 2u);
}

TEST(AvatarLayer, LockstepWaitsForEveryWarmUpSoTheChangeShowsOnTheNextTick) {
  const Settings s = test_settings();
  AvatarLayer layer(nullptr, kConfig, "", FrameFormat{kW, kH, 1.0}, s, WarmUpWait::Always);
  faceover::anim::FapFrame frame;
  const AvatarTile t0 = layer.render(frame, s, {});
  ASSERT_NE(t0.asset, nullptr) << "lockstep's first tick has the avatar";
  EXPECT_EQ(t0.context_draws_before, 1u) << "after the warm-up, not instead of it";
  auto next = load_avatar("", kConfig, "", "");
  layer.set_asset(next);
  const AvatarTile t1 = layer.render(frame, s, {});
  EXPECT_EQ(t1.asset, next.get()) << "the swapped avatar shows on the next lockstep tick";
  EXPECT_EQ(t1.context_draws_before, 1u);
  // The same pose twice on two warm contexts of the same avatar: the same pixels.
  ASSERT_EQ(t0.tight, t1.tight);
  cv::Mat a, b;
  t0.image(t0.tight).convertTo(a, CV_32F);
  t1.image(t1.tight).convertTo(b, CV_32F);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(AvatarLayer, AnAvatarWhoseWarmUpDrawFailsIsReportedAndTheOneOnAirStays) {
  const Settings s = test_settings();
  AvatarLayer layer(nullptr, kConfig, "", FrameFormat{kW, kH, 1.0}, s, WarmUpWait::Always);
  faceover::anim::FapFrame frame;
  const AvatarTile t0 = layer.render(frame, s, {});
  ASSERT_NE(t0.asset, nullptr);
  ASSERT_FALSE(t0.tight.empty());
  EXPECT_EQ(layer.take_warm_up_error(), "");
  // An avatar that loads but cannot be drawn: its live skin index list is one index
  // longer than whole triangles, which the renderer refuses in the warm-up's draw.
  auto broken = std::make_shared<AvatarAsset>(*load_avatar("", kConfig, "", ""));
  broken->name = "broken-test-avatar";
  broken->live[0].mesh.indices.push_back(0);
  layer.set_asset(broken);
  const AvatarTile t1 = layer.render(frame, s, {});
  const std::string error = layer.take_warm_up_error();
  EXPECT_NE(error.find("avatar 'broken-test-avatar': the warm-up draw failed"), std::string::npos) << error;
  EXPECT_NE(error.find("multiple of 3"), std::string::npos) << error;
  EXPECT_EQ(t1.asset, t0.asset) << "the avatar on air stays on air";
  ASSERT_EQ(t0.tight, t1.tight);
  cv::Mat a, b;
  t0.image(t0.tight).convertTo(a, CV_32F);
  t1.image(t1.tight).convertTo(b, CV_32F);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "and draws as before";
  const AvatarTile t2 = layer.render(frame, s, {});
  EXPECT_EQ(t2.asset, t0.asset);
  EXPECT_EQ(layer.take_warm_up_error(), "") << "the failure is reported once";
}

TEST(AvatarLayer, TheLiveMeshStaysWithinHalfAPixelOfTheDefaultHeadAt1080p) {
  // The live layer draws the generic head simplified: at most half a pixel from the
  // dense surface for the default head size in a 1080p frame, and far fewer triangles
  // than the dense mesh (llvmpipe's cost follows the triangles' edges).
  const auto asset = load_avatar("", kConfig, "", "");
  const double px_per_m = Settings::defaults().head_height * 1080.0 / asset->geometry.height_m;
  EXPECT_GT(asset->live_error_m, 0.0f) << "the mesh was simplified";
  EXPECT_LE(asset->live_error_m, 0.5 / px_per_m) << "metres; half a pixel is " << 0.5 / px_per_m;
  EXPECT_LT(asset->live_triangles, asset->triangles * 15 / 100);
  EXPECT_GT(asset->live_triangles, asset->triangles / 20) << "not coarser than the quality checked by eye";
}


TEST(AvatarLayer, TheLiveHeadHasNoHoleInTheFaceTurnedOrTiltedUpTo30Degrees) {
  // Nothing tears at the lids (issue 11): the rest pose turned and tilted by the
  // placement's extra rotation, drawn by the live layer (simplified, back faces culled).
  // No pixel the head encloses is transparent in the middle of the head's box (the
  // ears, at its sides, stand off the head with background between).
  Settings s = test_settings();
  s.head_height = 0.9;  // a close-up in 1080p: about 7 pixels a centimetre
  AvatarLayer layer(nullptr, kConfig, "", FrameFormat{1920, 1080, 1.0}, s, WarmUpWait::Always);
  faceover::anim::FapFrame frame;
  for (auto [yaw, pitch] : {std::pair{0.0, 0.0}, {30.0, 0.0}, {-30.0, 0.0}, {0.0, 30.0}, {0.0, -30.0}, {21.0, 21.0},
                            {-21.0, -21.0}}) {
    s.head_yaw_deg = yaw;
    s.head_pitch_deg = pitch;
    const AvatarTile t = layer.render(frame, s, {});
    ASSERT_FALSE(t.tight.empty());
    cv::Mat tile;
    t.image(t.tight).convertTo(tile, CV_32F);
    std::vector<cv::Mat> ch;
    cv::split(tile, ch);
    cv::Mat clear = ch[3] < 0.5f;
    cv::Mat label, stats, centroids;
    const int n = cv::connectedComponentsWithStats(clear, label, stats, centroids, 4);
    int holes = 0;
    for (int k = 1; k < n; ++k) {
      const int x0 = stats.at<int>(k, cv::CC_STAT_LEFT), y0 = stats.at<int>(k, cv::CC_STAT_TOP);
      const int x1 = x0 + stats.at<int>(k, cv::CC_STAT_WIDTH), y1 = y0 + stats.at<int>(k, cv::CC_STAT_HEIGHT);
      const bool enclosed = x0 > 0 && y0 > 0 && x1 < tile.cols && y1 < tile.rows;
      const bool middle = x0 > tile.cols / 5 && x1 < tile.cols * 4 / 5;
      if (enclosed && middle) holes += stats.at<int>(k, cv::CC_STAT_AREA);
    }
    EXPECT_EQ(holes, 0) << "turned " << yaw << " deg, tilted " << pitch << " deg";
  }
}
