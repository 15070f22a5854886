#include "timing.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace gt::app {

FrameTimes timeFrames(Renderer& renderer, const Camera& cam, int frames) {
    // Warm-up: at least 2 frames and 0.3 s of rendering, so a GPU has left its idle clocks
    // (a discrete GPU measured cold runs several times slower) and caches are filled.
    FrameTimes t;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i) {
        renderer.render(cam);
        if (i >= 1 && std::chrono::steady_clock::now() - start > std::chrono::milliseconds(300)) break;
    }
    for (int i = 0; i < frames; ++i) t.ms.push_back(renderer.render(cam));
    std::vector<double> sorted = t.ms;
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty()) {
        t.median = sorted[sorted.size() / 2];
        t.p95 = sorted[std::min(sorted.size() - 1, size_t(std::ceil(0.95 * double(sorted.size()))) - 1)];
    }
    return t;
}

}  // namespace gt::app
