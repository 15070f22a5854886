// Golden images: each procedural scene rendered at 160x120 on lavapipe (Lambert + shadow)
// against tests/golden/NAME.png, in each configuration a device ships: the uniform grid, the
// adaptive grid, and whatever the device policy picks on this device (render/device_policy.h) —
// the same hits, so the same image. The teapot in a stadium has a second camera close to the
// teapot (the default view of the stadium shows none of it).
//
// Tolerance and what a failure writes: expectMatchesGolden (render/gpu_fixture.h). Regenerating
// is an explicit, separate step: `make golden` (GT_BLESS=1) blesses the uniform grid's image; a
// test never blesses.
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "render/device_policy.h"
#include "render/gpu_fixture.h"
#include "scene/procedural.h"
#include "util/io.h"

namespace gt::test {
namespace {

constexpr uint32_t kW = 160, kH = 120;

enum class Config { Uniform, Adaptive, DeviceDefaults };

struct GoldenCase {
    const char* scene;
    const char* golden;  // file name under tests/golden/, without .png
    bool closeUp;        // the camera near the teapot instead of the default view
    Config config;
};

// The frame a device ships for this case: the grid and trace options of the device policy
// (DeviceDefaults), or one grid with the device's options for it.
GpuFrame renderCase(const GoldenCase& c, const Scene& scene, const Camera& cam) {
    const vk::Context& ctx = gpu();
    GridKind kind = c.config == Config::Adaptive ? GridKind::Adaptive : GridKind::Uniform;
    if (c.config == Config::DeviceDefaults) kind = defaultGrid(ctx, scene);
    TraceOptions opt = defaultTraceOptions(ctx, kind, true);
    opt.width = kW;
    opt.height = kH;
    if (kind == GridKind::Adaptive) return renderOnGpu(scene, buildAdaptiveGrid(scene, defaultAdaptiveBuild(ctx)), cam, opt);
    return renderOnGpu(scene, buildUniformGrid(scene, defaultUniformBuild(ctx)), cam, opt);
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReferenceImage) {
    const GoldenCase& gc = GetParam();
    const std::string name = gc.scene;
    const Scene scene = makeProceduralScene(name);
    Camera cam = Camera::defaultFor(scene.bounds(), kW, kH);
    if (gc.closeUp) {
        cam.eye = {0.0, 1.5, 4.0};
        cam.target = {0.0, 0.8, 0.0};
    }
    const GpuFrame f = renderCase(gc, scene, cam);
    size_t hits = 0;
    for (uint32_t p : f.prim) hits += p != 0xFFFFFFFFu;
    EXPECT_GT(hits, f.prim.size() / 20) << "the camera sees too little of the scene to guard it";

    expectMatchesGolden(gc.golden, f.color, kW, kH, gc.config == Config::Uniform);
}

std::vector<GoldenCase> goldenCases() {
    const GoldenCase scenes[] = {{"cornell:point", "cornell", false, Config::Uniform},
                                 {"sphereflake:2", "sphereflake_2", false, Config::Uniform},
                                 {"teapot-stadium:4096", "teapot-stadium_4096", false, Config::Uniform},
                                 {"teapot-stadium:4096", "teapot-stadium_4096_teapot", true, Config::Uniform},
                                 {"random:4000:3", "random_4000_3", false, Config::Uniform}};
    std::vector<GoldenCase> all;
    for (const GoldenCase& c : scenes)
        for (Config k : {Config::Uniform, Config::Adaptive, Config::DeviceDefaults}) {
            GoldenCase x = c;
            x.config = k;
            all.push_back(x);
        }
    return all;
}

INSTANTIATE_TEST_SUITE_P(Procedural, Golden, ::testing::ValuesIn(goldenCases()), [](const auto& info) {
    std::string n = info.param.golden;
    for (char& ch : n)
        if (!isalnum(ch)) ch = '_';
    const Config k = info.param.config;
    return n + (k == Config::Uniform ? "_uniform" : k == Config::Adaptive ? "_adaptive" : "_device_defaults");
});

}  // namespace
}  // namespace gt::test
