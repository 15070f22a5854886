// Golden images: each procedural scene rendered at 160x120 on lavapipe (Lambert + shadow)
// against tests/golden/NAME.png, in each configuration a device ships: the uniform grid, the
// adaptive grid, and whatever the device policy picks on this device (render/device_policy.h) —
// the same hits, so the same image. The teapot in a stadium has a second camera close to the
// teapot (the default view of the stadium shows none of it).
//
// Tolerance: a pixel differs when any channel is off by more than 8/255; the test fails when
// more than 0.1 % of the pixels differ (shadow terminators and shared-edge ties may flip a few
// pixels between drivers). On failure it writes NAME.actual.png, NAME.expected.png and
// NAME.diff.png to $GT_TEST_OUT (default build/test-out) and names the worst pixels.
// Regenerating is an explicit, separate step: `make golden` (GT_BLESS=1); a test never blesses.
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
constexpr int kChannelTolerance = 8;
constexpr double kMaxDifferingFraction = 0.001;

std::string outDir() {
    const char* env = std::getenv("GT_TEST_OUT");
    std::string d = env ? env : std::string(GT_BINARY_DIR) + "/test-out";
    std::filesystem::create_directories(d);
    return d;
}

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

    const std::string file = gc.golden;
    const std::string golden = std::string(GT_SOURCE_DIR) + "/tests/golden/" + file + ".png";
    if (const char* bless = std::getenv("GT_BLESS"); bless && std::string(bless) == "1" && gc.config == Config::Uniform) {
        writePng(golden, f.color.data(), kW, kH);
        std::printf("blessed %s\n", golden.c_str());
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing; run `make golden` once and commit it";
    uint32_t gw = 0, gh = 0;
    const std::vector<uint32_t> expected = readPng(golden, gw, gh);
    ASSERT_EQ(gw, kW);
    ASSERT_EQ(gh, kH);

    // Per-pixel comparison; collect the worst offenders.
    std::vector<uint32_t> diff(expected.size());
    std::vector<std::pair<int, size_t>> bad;
    for (size_t i = 0; i < expected.size(); ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int((f.color[i] >> (8 * c)) & 255) - int((expected[i] >> (8 * c)) & 255)));
        const uint32_t v = uint32_t(std::min(255, worst * 8));
        diff[i] = v | (v << 8) | (v << 16) | 0xFF000000u;
        if (worst > kChannelTolerance) bad.push_back({worst, i});
    }
    const double fraction = double(bad.size()) / expected.size();
    if (fraction > kMaxDifferingFraction) {
        const std::string base = outDir() + "/" + file;
        writePng(base + ".actual.png", f.color.data(), kW, kH);
        writePng(base + ".expected.png", expected.data(), kW, kH);
        writePng(base + ".diff.png", diff.data(), kW, kH);
        std::sort(bad.rbegin(), bad.rend());
        std::string worst;
        for (size_t k = 0; k < std::min<size_t>(bad.size(), 5); ++k)
            worst += " (" + std::to_string(bad[k].second % kW) + "," + std::to_string(bad[k].second / kW) +
                     "): off by " + std::to_string(bad[k].first) + ";";
        ADD_FAILURE() << name << ": " << bad.size() << " pixels (" << 100.0 * fraction
                      << " %) differ by more than " << kChannelTolerance << "/255; worst:" << worst
                      << " images in " << base << ".{actual,expected,diff}.png";
    }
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
