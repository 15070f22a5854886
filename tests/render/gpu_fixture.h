#pragma once
// One Vulkan context (validation layers on) shared by all GPU tests, and helpers to render a
// scene with given options. Every test ends by checking that the validation layers reported
// no error; the environment checks it once more at exit.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "accel/uniform_grid.h"
#include "render/renderer.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace gt::test {

vk::Context& gpu();

struct GpuFrame {
    std::vector<uint32_t> color;
    std::vector<float> t;
    std::vector<uint32_t> prim;
    gpu::TraceCounters counters{};  // rays by kind etc. (counted where opt.countStats)
    EffectSet effects;              // the effect set the frame compiled in
    uint32_t lightSamples = 1;      // light samples per hit on an area light in force
};

GpuFrame renderOnGpu(const Scene& scene, const UniformGrid& grid, const Camera& cam, TraceOptions opt);
GpuFrame renderOnGpu(const Scene& scene, const AdaptiveGrid& grid, const Camera& cam, TraceOptions opt);

// Fails the current test if the validation layers reported errors since the last call.
void expectNoNewValidationErrors();

// The golden-image check (tests/golden/NAME.png against an RGBA8 frame of w x h): a pixel
// differs when any channel is off by more than 8/255, and the test fails when more than 0.1 %
// of the pixels differ (shadow terminators and shared-edge ties may flip a few pixels between
// drivers). On failure it writes NAME.actual.png, NAME.expected.png and NAME.diff.png to
// $GT_TEST_OUT (default build/test-out) and names the worst pixels. With GT_BLESS=1 (`make
// golden`) and `mayBless` it writes the golden instead (a case that may not bless is still
// compared, with the image just blessed); a test run never blesses.
void expectMatchesGolden(const std::string& name, const std::vector<uint32_t>& color, uint32_t w, uint32_t h,
                         bool mayBless = true);

}  // namespace gt::test
