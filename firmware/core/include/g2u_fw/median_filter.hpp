// Causal sliding-window median filter (the Glove2UAV paper's eq. 1), shared by the glove firmware
// and the console: one implementation, two boards. Portable C++17, no allocation.
#pragma once

#include <array>
#include <cstddef>

namespace g2u::fw {

/// Median of the last 2n+1 inputs: the paper's centred window of half-width n, evaluated causally,
/// so the output lags the input by n samples. While fewer than 2n+1 samples have arrived the output
/// is the median of those seen so far (the mean of the two middle ones for an even count).
/// Once the window is full (count() == window()), a burst of up to n outlier samples never reaches
/// the output; during warm-up it can (the very first sample is passed through as it is).
/// Inputs must be finite: a NaN breaks the ordering of the window (the console rejects non-finite
/// samples before they get here).
///
/// kMaxHalfWidth bounds the window at compile time (storage is a fixed array).
template <int kMaxHalfWidth = 7>
class MedianFilter {
 public:
  static constexpr int kMaxWindow = 2 * kMaxHalfWidth + 1;

  /// Half-width 1. Not explicit, so arrays of filters can be value-initialised with `{}`.
  MedianFilter() : MedianFilter(1) {}
  /// half_width n >= 0 (0 passes samples through); values beyond kMaxHalfWidth are clamped.
  explicit MedianFilter(int half_width) { set_half_width(half_width); }

  void set_half_width(int half_width) {
    half_width_ = half_width < 0 ? 0 : (half_width > kMaxHalfWidth ? kMaxHalfWidth : half_width);
    reset();
  }
  int half_width() const { return half_width_; }
  int window() const { return 2 * half_width_ + 1; }
  /// Number of samples currently in the window (saturates at window()).
  int count() const { return count_; }
  void reset() {
    head_ = 0;
    count_ = 0;
  }

  /// Adds x and returns the median of the window.
  double update(double x) {
    const int w = window();
    ring_[static_cast<std::size_t>(head_)] = x;
    head_ = (head_ + 1) % w;
    if (count_ < w) ++count_;
    // Insertion sort of a copy: windows are small (<= 15), this beats heaps and is branch-light.
    std::array<double, kMaxWindow> s{};
    for (int i = 0; i < count_; ++i) {
      const double v = ring_[static_cast<std::size_t>(i)];
      int j = i;
      while (j > 0 && s[static_cast<std::size_t>(j - 1)] > v) {
        s[static_cast<std::size_t>(j)] = s[static_cast<std::size_t>(j - 1)];
        --j;
      }
      s[static_cast<std::size_t>(j)] = v;
    }
    const int mid = count_ / 2;
    if (count_ % 2 == 1) return s[static_cast<std::size_t>(mid)];
    return 0.5 * (s[static_cast<std::size_t>(mid - 1)] + s[static_cast<std::size_t>(mid)]);
  }

 private:
  std::array<double, kMaxWindow> ring_{};
  int half_width_ = 1;
  int head_ = 0;
  int count_ = 0;
};

/// Median filters for the nine channels of one IMU (acc xyz, gyr xyz, mag xyz), in that order.
template <int kMaxHalfWidth = 7>
class ImuMedianFilter {
 public:
  ImuMedianFilter() : ImuMedianFilter(1) {}  ///< half-width 1; not explicit (arrays with `{}`)
  explicit ImuMedianFilter(int half_width) { set_half_width(half_width); }
  void set_half_width(int half_width) {
    for (auto& f : channels_) f.set_half_width(half_width);
  }
  void reset() {
    for (auto& f : channels_) f.reset();
  }
  int half_width() const { return channels_[0].half_width(); }
  /// Filters acc[3], gyr[3] and, when mag is non-null, mag[3] in place.
  void update(double* acc, double* gyr, double* mag) {
    for (int i = 0; i < 3; ++i) acc[i] = channels_[static_cast<std::size_t>(i)].update(acc[i]);
    for (int i = 0; i < 3; ++i) gyr[i] = channels_[static_cast<std::size_t>(3 + i)].update(gyr[i]);
    if (mag != nullptr) {
      for (int i = 0; i < 3; ++i) mag[i] = channels_[static_cast<std::size_t>(6 + i)].update(mag[i]);
    }
  }

 private:
  std::array<MedianFilter<kMaxHalfWidth>, 9> channels_{};
};

}  // namespace g2u::fw
