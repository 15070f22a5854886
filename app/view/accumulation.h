#pragma once
// Progressive refinement in the window: while nothing changes (camera, trace options, grid,
// traced size), each frame's samples join the running mean of the frames before it
// (TraceOptions::accumulate, kBindingAccum), so soft shadows and anti-aliasing converge on a
// slow device instead of flickering; any change starts the mean again. This decides, per
// recorded frame, how many frames the mean already holds.
#include <cstdint>
#include <optional>

#include <vulkan/vulkan.h>

#include "render/renderer.h"
#include "scene/camera.h"

namespace gt::app {

class Accumulation {
public:
    // The frame about to be recorded and what it shows: returns the frames already in the mean
    // (0: it restarts the mean). Frames recorded without `options.accumulate` return 0.
    uint32_t next(const Camera& camera, const TraceOptions& options, VkExtent2D extent);
    // Something next() cannot see changed (a grid rebuilt or switched): the next frame restarts.
    void restart() { last_.reset(); }
    // Frames in the mean the last recorded frame shows (1 after a restart; 0 before any frame or
    // when not accumulating).
    uint32_t frames() const { return frames_; }

private:
    struct View {
        Camera camera;
        TraceOptions options;
        uint32_t width, height;
        bool operator==(const View&) const = default;
    };
    std::optional<View> last_;
    uint32_t frames_ = 0;
};

}  // namespace gt::app
