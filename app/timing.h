#pragma once
// Timed frames: GPU timestamps around each frame's dispatch, after a warm-up.
#include <vector>

#include "render/renderer.h"
#include "scene/camera.h"

namespace gt::app {

struct FrameTimes {
    std::vector<double> ms;  // each timed frame, in order (GPU timestamps)
    double median = 0;
    double p95 = 0;
    // CPU time this process spent per frame (user + system, all threads), median. On a CPU
    // driver (llvmpipe runs the shader on this process's threads) it is the frame's work,
    // which other processes on a shared machine disturb far less than the wall-clock
    // timestamps; on a GPU it is only the host's share.
    double cpuMedian = 0;
};
// Warm-up frames (>= 2 and >= 0.3 s), then `frames` timed frames.
FrameTimes timeFrames(Renderer& renderer, const Camera& cam, int frames);

}  // namespace gt::app
