#include "render/gpu_fixture.h"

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

}  // namespace gt::test
