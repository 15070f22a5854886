#pragma once
// Timed frames: GPU timestamps around each frame's dispatch, after a warm-up.
#include <vector>

#include "render/renderer.h"
#include "scene/camera.h"

namespace gt::app {

struct FrameTimes {
    std::vector<double> ms;  // each timed frame, in order
    double median = 0;
    double p95 = 0;
};
// Warm-up frames (>= 2 and >= 0.3 s), then `frames` timed frames (GPU timestamps).
FrameTimes timeFrames(Renderer& renderer, const Camera& cam, int frames);

}  // namespace gt::app
