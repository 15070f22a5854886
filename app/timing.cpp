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
    // Warm-up: at least 2 frames and 0.3 s of rendering, so a GPU has left its idle clocks
    // (a discrete GPU measured cold runs several times slower) and caches are filled.
    FrameTimes t;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i) {
        renderer.render(cam);
        if (i >= 1 && std::chrono::steady_clock::now() - start > std::chrono::milliseconds(300)) break;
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
