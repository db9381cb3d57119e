#include "faceover/anim/dynamics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "faceover/support/error.h"

namespace faceover::anim {
namespace {
constexpr double kRiseToSigma = 2.563;  // 10–90 % rise of a Gaussian step, in σ: 2·1.2816
constexpr double kSupportSigmas = 2.5;
}  // namespace

int natural_half_length(double rise_s, double fps) {
  if (rise_s < 0 || !std::isfinite(rise_s)) throw Error("dynamics: rise time must be >= 0 s, got " + std::to_string(rise_s));
  if (!(fps > 0)) throw Error("dynamics: fps must be > 0");
  if (rise_s == 0) return 0;
  const double sigma_frames = rise_s / kRiseToSigma * fps;
  return static_cast<int>(std::ceil(kSupportSigmas * sigma_frames));
}

std::vector<double> design_rise_time_taps(double rise_s, double fps, int half_length) {
  if (half_length < 0) throw Error("dynamics: half_length must be >= 0");
  (void)natural_half_length(rise_s, fps);  // validates
  const int n = 2 * half_length + 1;
  std::vector<double> taps(static_cast<size_t>(n), 0.0);
  const int own = std::min(half_length, natural_half_length(rise_s, fps));
  if (rise_s == 0 || own == 0) {
    taps[static_cast<size_t>(half_length)] = 1.0;
    return taps;
  }
  const double sigma_frames = rise_s / kRiseToSigma * fps;
  const cv::Mat k = cv::getGaussianKernel(2 * own + 1, sigma_frames, CV_64F);
  double sum = 0;
  for (int i = 0; i < 2 * own + 1; ++i) sum += k.at<double>(i);
  for (int i = 0; i < 2 * own + 1; ++i)
    taps[static_cast<size_t>(half_length - own + i)] = k.at<double>(i) / sum;
  return taps;
}

FirFilter::FirFilter(std::vector<double> taps) {
  if (taps.empty() || taps.size() % 2 == 0) throw Error("FIR filter: need an odd, non-zero number of taps");
  taps_ = Eigen::Map<const Eigen::VectorXd>(taps.data(), static_cast<Eigen::Index>(taps.size()));
  const double s = taps_.sum();
  if (!(std::abs(s - 1.0) < 1e-9)) throw Error("FIR filter: taps must sum to 1 (unity DC gain), sum is " + std::to_string(s));
  for (Eigen::Index i = 0; i < taps_.size(); ++i)
    if (std::abs(taps_[i] - taps_[taps_.size() - 1 - i]) > 1e-12)
      throw Error("FIR filter: taps must be symmetric (linear phase)");
  reset();
}

void FirFilter::reset() {
  values_ = Eigen::VectorXd::Zero(taps_.size());
  present_ = Eigen::VectorXd::Zero(taps_.size());
  has_last_ = false;
  last_ = 0;
}

double FirFilter::push(double x) {
  const Eigen::Index n = taps_.size();
  if (n > 1) {
    values_.tail(n - 1) = values_.head(n - 1).eval();
    present_.tail(n - 1) = present_.head(n - 1).eval();
  }
  const bool ok = std::isfinite(x);
  values_[0] = ok ? x : 0.0;
  present_[0] = ok ? 1.0 : 0.0;
  const double w = taps_.dot(present_);
  if (w > 1e-9) {
    last_ = taps_.dot(values_) / w;
    has_last_ = true;
  }
  return has_last_ ? last_ : kMissing;
}

Dynamics::Dynamics(const DynamicsConfig& config, double fps) {
  if (config.max_latency_frames < 0) throw Error("dynamics: max_latency_frames must be >= 0");
  for (double r : config.rise_s) latency_ = std::max(latency_, natural_half_length(r, fps));
  latency_ = std::min(latency_, config.max_latency_frames);
  filters_.reserve(kChannelCount);
  for (double r : config.rise_s) filters_.emplace_back(design_rise_time_taps(r, fps, latency_));
}

ChannelFrame Dynamics::push(const ChannelFrame& in) {
  ChannelFrame out{};
  for (size_t i = 0; i < static_cast<size_t>(kChannelCount); ++i) {
    double y = filters_[i].push(in[i]);
    const Channel c = channel_at(i);
    if (is_missing(y)) y = 0;
    if (is_au_channel(c) || c == Channel::Blink) y = std::clamp(y, 0.0, 1.0);
    if (c == Channel::Brow) y = std::clamp(y, -1.0, 1.0);
    out[i] = y;
  }
  return out;
}

}  // namespace faceover::anim
