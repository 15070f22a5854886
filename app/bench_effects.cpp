// `gridtrace bench --suite effects`: what each effect costs. One scene that calls for them all
// (the Cornell box with a mirror, a glass sphere and an area light) is rendered with the effects
// added one at a time, frame time and rays by kind per step; then a scene that calls for none
// of them (the point-lit Cornell box) is rendered with each unused effect compiled out (what
// the renderer does) and compiled in (TraceOptions::forceEffects), to show that an effect the
// scene does not use costs nothing once it is compiled out, and what its code costs when it is not.
#include "bench.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_util.h"
#include "scene_args.h"
#include "timing.h"
#include "util/error.h"

namespace gt::app {

namespace {

struct EffectStep {
    std::string name;
    bool shadows = true;
    uint32_t effects = 0;      // TraceOptions::effects (what stays on of what the scene calls for)
    uint32_t force = 0;        // TraceOptions::forceEffects
    uint32_t spp = 1;
    int maxDepth = -1;
};

struct StepResult {
    FrameTimes times;
    gpu::TraceCounters counters{};
    std::vector<uint32_t> color;
    std::string names;
};

StepResult runStep(Renderer& r, const Camera& cam, const EffectStep& s, uint32_t w, uint32_t h, int frames) {
    TraceOptions o = r.options();
    o.width = w;
    o.height = h;
    o.shadows = s.shadows;
    o.effects = s.effects;
    o.forceEffects = s.force;
    o.spp = s.spp;
    o.maxDepth = s.maxDepth;
    o.countStats = false;
    r.setOptions(o);
    StepResult out;
    out.times = timeFrames(r, cam, frames);
    out.color = r.readColor();
    out.names = r.effects().names();
    o.countStats = true;
    r.setOptions(o);
    r.render(cam);
    out.counters = r.readCounters();
    return out;
}

void printRow(const std::string& scene, const EffectStep& s, const StepResult& r, const std::string& note) {
    const gpu::TraceCounters& k = r.counters;
    std::printf("| %s | %s | %s | %.2f | %.2f | %u | %u | %u | %u | %u | %s |\n", scene.c_str(), s.name.c_str(),
                r.names.c_str(), r.times.median, r.times.cpuMedian, k.rays, k.raysPrimary, k.raysShadow,
                k.raysReflection, k.raysRefraction, note.c_str());
    std::fflush(stdout);
}

std::unique_ptr<Renderer> makeRenderer(const vk::Context& ctx, const Scene& scene, const BenchArgs& a, uint32_t w,
                                       uint32_t h, std::unique_ptr<UniformGrid>& grid) {
    const TraceConfig base = resolveConfig(a.build, ctx, scene, w, h);
    grid = std::make_unique<UniformGrid>(buildUniformGrid(scene, base.uniform));
    auto r = std::make_unique<Renderer>(ctx, scene, *grid);
    r->setOptions(base.trace);
    return r;
}

}  // namespace

int runEffectsBench(const BenchArgs& a) {
    uint32_t w = 256, h = 256;
    if (!a.res.empty()) parseSize("--res", a.res, w, h);
    vk::ContextOptions co;
    co.device = a.device;
    vk::Context ctx(co);
    std::printf("| scene | step | effects compiled in | frame ms | CPU ms | rays | primary | shadow | reflection | "
                "refraction | note |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n");

    // Effects added one at a time (each step keeps the ones before it).
    {
        std::optional<Camera> cam;
        const Scene scene = loadScene(a.effectsScene, &cam);
        const Camera c = cam ? *cam : Camera::defaultFor(scene.worldBounds(), w, h);
        std::unique_ptr<UniformGrid> grid;
        auto r = makeRenderer(ctx, scene, a, w, h, grid);
        const uint32_t soft = gpu::kFxSoftShadows, refl = gpu::kFxReflection, refr = gpu::kFxRefraction;
        const std::vector<EffectStep> steps = {
            {"primary rays only", false, 0},
            {"+ hard shadows (area light as a point)", true, 0},
            {"+ soft shadows (" + std::to_string(kDefaultLightSamples) + " samples)", true, soft},
            {"+ reflection", true, soft | refl},
            {"+ refraction", true, soft | refl | refr},
            {"+ multi-sample (4 spp)", true, soft | refl | refr | gpu::kFxMultiSample, 0, 4},
        };
        for (const EffectStep& s : steps) printRow(a.effectsScene, s, runStep(*r, c, s, w, h, a.frames), "");
    }

    // Unused effects compiled out (as rendered) and compiled in: the same image, the same rays.
    {
        std::optional<Camera> cam;
        const Scene scene = loadScene(a.plainScene, &cam);
        const Camera c = cam ? *cam : Camera::defaultFor(scene.worldBounds(), w, h);
        std::unique_ptr<UniformGrid> grid;
        auto r = makeRenderer(ctx, scene, a, w, h, grid);
        const EffectStep out{"unused effects compiled out", true, gpu::kFxAll};
        const StepResult base = runStep(*r, c, out, w, h, a.frames);
        printRow(a.plainScene, out, base, "as rendered");
        const std::vector<EffectStep> forced = {
            {"soft shadows compiled in", true, gpu::kFxAll, gpu::kFxSoftShadows},
            {"specular and emission compiled in", true, gpu::kFxAll, gpu::kFxSpecular | gpu::kFxEmission},
            {"reflection and refraction compiled in (depth 5)", true, gpu::kFxAll, gpu::kFxReflection | gpu::kFxRefraction,
             1, 5},
            {"all of them compiled in", true, gpu::kFxAll,
             gpu::kFxSoftShadows | gpu::kFxSpecular | gpu::kFxEmission | gpu::kFxReflection | gpu::kFxRefraction, 1, 5},
        };
        for (const EffectStep& s : forced) {
            const StepResult res = runStep(*r, c, s, w, h, a.frames);
            const bool same = res.color == base.color && res.counters.rays == base.counters.rays;
            printRow(a.plainScene, s, res, same ? "same image and rays" : "DIFFERS from compiled out");
        }
    }
    std::printf("device=%s driver=%s suite=effects res=%ux%u frames=%d\n", noSpaces(ctx.deviceName()).c_str(),
                noSpaces(ctx.driver()).c_str(), w, h, a.frames);
    return 0;
}

}  // namespace gt::app
