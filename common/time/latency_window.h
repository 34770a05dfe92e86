#pragma once
// Latencies of the most recent scans (publish to acknowledged, publish to fused): a sliding
// window of samples, for stats, reports and benchmarks. Not thread-safe: the owner serializes
// access.
#include <algorithm>
#include <cstddef>
#include <deque>
#include <vector>

namespace comap {

struct LatencySummary {
  std::size_t count = 0;
  double p50_s = 0, p99_s = 0, max_s = 0;
};

class LatencyWindow {
 public:
  explicit LatencyWindow(std::size_t window = 10000) : window_(window) {}

  void add(double seconds) {
    if (samples_.size() == window_) samples_.pop_front();
    samples_.push_back(seconds);
  }

  // The window's samples, oldest first (seconds).
  std::vector<double> samples() const { return {samples_.begin(), samples_.end()}; }

  // Nearest-rank quantiles of the window; count 0 when empty.
  LatencySummary summary() const {
    LatencySummary s;
    if (samples_.empty()) return s;
    std::vector<double> sorted(samples_.begin(), samples_.end());
    std::sort(sorted.begin(), sorted.end());
    const auto at = [&](double q) {
      return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(q * sorted.size()))];
    };
    s.count = sorted.size();
    s.p50_s = at(0.5);
    s.p99_s = at(0.99);
    s.max_s = sorted.back();
    return s;
  }

 private:
  std::size_t window_;
  std::deque<double> samples_;
};

}  // namespace comap
