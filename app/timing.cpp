#include "timing.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <sys/resource.h>

namespace gt::app {

namespace {

double cpuMs() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return 1e3 * (double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec));
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

FrameTimes timeFrames(Renderer& renderer, const Camera& cam, int frames) {
    // Warm-up: at least 2 frames and 0.3 s of rendering (2 s on a GPU's first call in the
    // process), so a GPU has left its idle clocks and caches are filled. Counted in time, not
    // frames: after a 200-frame cap (6 ms of 30 µs frames) the H100's first round of the suite
    // ran some cases 1.7-5x slower than the rounds after it, every frame alike (docs/benchmarks.md).
    FrameTimes t;
    static bool firstOnGpu = true;
    const bool gpu = !renderer.context().isCpu();
    const auto warmUp = std::chrono::milliseconds(gpu && firstOnGpu ? 2000 : 300);
    if (gpu) firstOnGpu = false;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0;; ++i) {
        renderer.render(cam);
        if (i >= 1 && std::chrono::steady_clock::now() - start > warmUp) break;
    }
    std::vector<double> cpu;
    for (int i = 0; i < frames; ++i) {
        const double c0 = cpuMs();
        t.ms.push_back(renderer.render(cam));
        cpu.push_back(cpuMs() - c0);
    }
    t.cpuMedian = median(cpu);
    std::vector<double> sorted = t.ms;
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty()) {
        t.median = sorted[sorted.size() / 2];
        t.p95 = sorted[std::min(sorted.size() - 1, size_t(std::ceil(0.95 * double(sorted.size()))) - 1)];
    }
    return t;
}

}  // namespace gt::app
