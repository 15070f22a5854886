#pragma once
// GPU frame times as the window shows them: the last 120 frames (current, median, p95, a plot)
// and, for scripted runs, every frame since the start (the summary line).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gt::app {

struct Percentiles {
    double median = 0, p95 = 0;
};
// Median and 95th percentile as `render` reports them (the upper median; the ceil(0.95 n)-th value).
Percentiles percentiles(std::vector<double> values);

class FrameStats {
public:
    static constexpr size_t kWindow = 120;

    // One measured frame: its GPU milliseconds and how many pixels it traced.
    void add(double ms, uint64_t pixels);
    size_t count() const { return all_.size(); }
    double last() const { return all_.empty() ? 0.0 : all_.back().ms; }
    double lastMrays() const;
    // Over the last kWindow frames.
    Percentiles recent() const;
    // The last kWindow times, oldest first (for a plot).
    const std::vector<float>& plot() const { return plot_; }
    // Over every frame so far: times, and Mrays/s (pixels per microsecond) per frame.
    Percentiles overall() const;
    double overallMrays() const;  // median over frames of pixels / time
    void clear();

private:
    struct Frame {
        double ms;
        uint64_t pixels;
    };
    std::vector<Frame> all_;
    std::vector<float> plot_;
};

}  // namespace gt::app
