#include "render/gpu_fixture.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "util/io.h"

namespace gt::test {

namespace {
uint32_t g_seenErrors = 0;
std::unique_ptr<vk::Context> g_ctx;

class ValidationEnvironment : public ::testing::Environment {
public:
    void TearDown() override {
        if (g_ctx) {
            EXPECT_EQ(g_ctx->validationErrors(), 0u) << "Vulkan validation errors during the GPU tests";
        }
        g_ctx.reset();
    }
};
const auto* g_env = ::testing::AddGlobalTestEnvironment(new ValidationEnvironment);
}  // namespace

vk::Context& gpu() {
    if (!g_ctx) {
        vk::ContextOptions o;
        o.validation = true;  // always on in tests
        o.quiet = true;
        g_ctx = std::make_unique<vk::Context>(o);
        std::printf("[gpu] %s, validation on\n", g_ctx->deviceName().c_str());
    }
    return *g_ctx;
}

namespace {
GpuFrame renderWith(Renderer& r, const Camera& cam, TraceOptions opt) {
    opt.dumpHits = true;
    r.setOptions(opt);
    r.render(cam);
    GpuFrame f;
    f.color = r.readColor();
    f.t = r.readHitT();
    f.prim = r.readHitPrim();
    f.counters = r.readCounters();
    f.effects = r.effects();
    f.lightSamples = r.lightSamples();
    expectNoNewValidationErrors();
    return f;
}
}  // namespace

GpuFrame renderOnGpu(const Scene& scene, const UniformGrid& grid, const Camera& cam, TraceOptions opt) {
    Renderer r(gpu(), scene, grid);
    return renderWith(r, cam, opt);
}

GpuFrame renderOnGpu(const Scene& scene, const AdaptiveGrid& grid, const Camera& cam, TraceOptions opt) {
    Renderer r(gpu(), scene, grid);
    return renderWith(r, cam, opt);
}

void expectNoNewValidationErrors() {
    const uint32_t now = gpu().validationErrors();
    EXPECT_EQ(now, g_seenErrors) << "Vulkan validation layers reported " << (now - g_seenErrors) << " error(s)";
    g_seenErrors = now;
}

void expectMatchesGolden(const std::string& name, const std::vector<uint32_t>& color, uint32_t w, uint32_t h,
                         bool mayBless) {
    constexpr int kChannelTolerance = 8;
    constexpr double kMaxDifferingFraction = 0.001;
    const std::string golden = std::string(GT_SOURCE_DIR) + "/tests/golden/" + name + ".png";
    if (const char* bless = std::getenv("GT_BLESS"); mayBless && bless && std::string(bless) == "1") {
        writePng(golden, color.data(), w, h);
        std::printf("blessed %s\n", golden.c_str());
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing; run `make golden` once and commit it";
    uint32_t gw = 0, gh = 0;
    const std::vector<uint32_t> expected = readPng(golden, gw, gh);
    ASSERT_EQ(gw, w);
    ASSERT_EQ(gh, h);
    ASSERT_EQ(color.size(), expected.size());

    // Per-pixel comparison; collect the worst offenders.
    std::vector<uint32_t> diff(expected.size());
    std::vector<std::pair<int, size_t>> bad;
    for (size_t i = 0; i < expected.size(); ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int((color[i] >> (8 * c)) & 255) - int((expected[i] >> (8 * c)) & 255)));
        const uint32_t v = uint32_t(std::min(255, worst * 8));
        diff[i] = v | (v << 8) | (v << 16) | 0xFF000000u;
        if (worst > kChannelTolerance) bad.push_back({worst, i});
    }
    const double fraction = double(bad.size()) / double(expected.size());
    if (fraction <= kMaxDifferingFraction) return;
    const char* env = std::getenv("GT_TEST_OUT");
    const std::string dir = env ? env : std::string(GT_BINARY_DIR) + "/test-out";
    std::filesystem::create_directories(dir);
    const std::string base = dir + "/" + name;
    writePng(base + ".actual.png", color.data(), w, h);
    writePng(base + ".expected.png", expected.data(), w, h);
    writePng(base + ".diff.png", diff.data(), w, h);
    std::sort(bad.rbegin(), bad.rend());
    std::string worst;
    for (size_t k = 0; k < std::min<size_t>(bad.size(), 5); ++k)
        worst += " (" + std::to_string(bad[k].second % w) + "," + std::to_string(bad[k].second / w) +
                 "): off by " + std::to_string(bad[k].first) + ";";
    ADD_FAILURE() << name << ": " << bad.size() << " pixels (" << 100.0 * fraction << " %) differ by more than "
                  << kChannelTolerance << "/255; worst:" << worst << " images in " << base
                  << ".{actual,expected,diff}.png";
}

}  // namespace gt::test
