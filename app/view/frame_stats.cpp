#include "view/frame_stats.h"

#include <algorithm>
#include <cmath>

namespace gt::app {

Percentiles percentiles(std::vector<double> v) {
    Percentiles p;
    if (v.empty()) return p;
    std::sort(v.begin(), v.end());
    p.median = v[v.size() / 2];
    p.p95 = v[std::min(v.size() - 1, size_t(std::ceil(0.95 * double(v.size()))) - 1)];
    return p;
}

void FrameStats::add(double ms, uint64_t pixels) {
    if (!std::isfinite(ms)) return;
    all_.push_back({ms, pixels});
    plot_.push_back(float(ms));
    if (plot_.size() > kWindow) plot_.erase(plot_.begin());
}

double FrameStats::lastMrays() const {
    return all_.empty() || all_.back().ms <= 0 ? 0.0 : double(all_.back().pixels) / (all_.back().ms * 1e3);
}

Percentiles FrameStats::recent() const {
    return percentiles(std::vector<double>(plot_.begin(), plot_.end()));
}

Percentiles FrameStats::overall() const {
    std::vector<double> v;
    v.reserve(all_.size());
    for (const Frame& f : all_) v.push_back(f.ms);
    return percentiles(std::move(v));
}

double FrameStats::overallMrays() const {
    std::vector<double> v;
    v.reserve(all_.size());
    for (const Frame& f : all_)
        if (f.ms > 0) v.push_back(double(f.pixels) / (f.ms * 1e3));
    return percentiles(std::move(v)).median;
}

void FrameStats::clear() {
    all_.clear();
    plot_.clear();
}

}  // namespace gt::app
