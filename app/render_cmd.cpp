#include "render_cmd.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "render/fit_check.h"
#include "render/trace_layout.h"
#include "timing.h"
#include "util/error.h"
#include "util/io.h"

namespace gt::app {

void addRenderFlags(CLI::App* app, RenderArgs& a) {
    addSceneFlag(app, a.scene);
    app->add_option("--res", a.res, "image size WIDTHxHEIGHT")->capture_default_str();
    app->add_option("--out", a.out, "PNG to write ('' for none)")->capture_default_str();
    app->add_option("--dump-hits", a.dumpHits, "write PREFIX_t.bin (float32) and PREFIX_prim.bin (uint32)");
    app->add_option("--frames", a.frames, "timed frames after the warm-up (median reported), >= 1")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app->add_flag("--stats", a.stats, "one extra counting frame: rays, cells visited, triangles tested");
    addDeviceFlags(app, a.device, a.validation);
    addCameraFlags(app, a.camera);
    addBuildFlags(app, a.trace);
    addTraceFlags(app, a.trace);
}

namespace {

// A built grid of either kind and the renderer over it.
struct GridAndRenderer {
    std::unique_ptr<UniformGrid> uniform;
    std::unique_ptr<AdaptiveGrid> adaptive;
    std::unique_ptr<Renderer> renderer;
    double buildMs = 0;
    std::string stats;
};

// What may fit where a built grid (exact sizes) does not: the estimate before the build let it through.
constexpr const char* kBuiltHint = "the estimate before the build was too low; use --grid uniform or a smaller --lambda";

GridAndRenderer buildGrid(const vk::Context& ctx, const Scene& scene, const TraceConfig& cfg) {
    GridAndRenderer g;
    if (cfg.grid == GridKind::Adaptive) {
        g.adaptive = std::make_unique<AdaptiveGrid>(buildAdaptiveGrid(scene, cfg.adaptive));
        checkBuffersFit(ctx, scene.name, gridBuffers(scene, *g.adaptive), kBuiltHint);
        g.renderer = std::make_unique<Renderer>(ctx, scene, *g.adaptive);
        g.buildMs = g.adaptive->stats.buildMs;
        g.stats = g.adaptive->stats.summary();
    } else {
        g.uniform = std::make_unique<UniformGrid>(buildUniformGrid(scene, cfg.uniform));
        checkBuffersFit(ctx, scene.name, gridBuffers(scene, *g.uniform), kBuiltHint);
        g.renderer = std::make_unique<Renderer>(ctx, scene, *g.uniform);
        g.buildMs = g.uniform->stats.buildMs;
        g.stats = g.uniform->stats.summary();
    }
    return g;
}

void writeOutputs(const RenderArgs& a, const Renderer& r, uint32_t width, uint32_t height) {
    if (!a.out.empty()) {
        const std::vector<uint32_t> px = r.readColor();
        writePng(a.out, px.data(), width, height);
        std::printf("wrote %s\n", a.out.c_str());
    }
    if (!a.dumpHits.empty()) {
        const std::vector<float> t = r.readHitT();
        const std::vector<uint32_t> p = r.readHitPrim();
        writeFileAtomic(a.dumpHits + "_t.bin", t.data(), t.size() * 4);
        writeFileAtomic(a.dumpHits + "_prim.bin", p.data(), p.size() * 4);
        std::printf("wrote %s_t.bin %s_prim.bin\n", a.dumpHits.c_str(), a.dumpHits.c_str());
    }
}

// The rays of the counting frame by kind, for the summary line.
std::string rayKinds(const gpu::TraceCounters& c) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " rays_primary=%u rays_shadow=%u rays_reflection=%u rays_refraction=%u",
                  c.raysPrimary, c.raysShadow, c.raysReflection, c.raysRefraction);
    return buf;
}

// One extra counting frame (not timed): rays, cells visited, triangles tested; returns the
// summary line's extra fields.
std::string countingFrame(Renderer& r, const Camera& cam, double medianMs) {
    TraceOptions so = r.options();
    so.countStats = true;
    r.setOptions(so);
    r.render(cam);
    const gpu::TraceCounters c = r.readCounters();
    const double rays = std::max(1u, c.rays);
    std::printf("rays: %u (%u primary hits), %.2f cells visited and %.2f triangles tested per ray\n", c.rays, c.hits,
                c.cellsVisited / rays, c.trisTested / rays);
    // The GPU data the frame binds and reads, per structure.
    uint64_t total = 0;
    std::printf("bytes bound:");
    for (const auto& [name, bytes] : r.boundBytes()) {
        std::printf(" %s=%llu", name, static_cast<unsigned long long>(bytes));
        total += bytes;
    }
    std::printf(" total=%llu (%.2f MiB)\n", static_cast<unsigned long long>(total), double(total) / 1048576.0);
    char buf[200];
    std::snprintf(buf, sizeof buf, " rays=%u cells_per_ray=%.3f tris_per_ray=%.3f total_mrays=%.3f bound_bytes=%llu", c.rays,
                  c.cellsVisited / rays, c.trisTested / rays, c.rays / (medianMs * 1e3),
                  static_cast<unsigned long long>(total));
    return buf + rayKinds(c);
}

}  // namespace

int runRender(const RenderArgs& a) {
    // Every flag is checked before any work (scene load, grid build, Vulkan).
    uint32_t width, height;
    parseSize("--res", a.res, width, height);
    checkCameraFlags(a.camera);
    checkTraceFlags(a.trace);
    checkOutputPath("--out", a.out);
    if (!a.dumpHits.empty()) checkOutputPath("--dump-hits", a.dumpHits + "_t.bin");

    std::optional<Camera> fileCamera;
    Scene scene = loadScene(a.scene, &fileCamera);
    applyLight(a.camera, scene);
    const Camera cam = resolveCamera(a.camera, scene, fileCamera, width, height);

    vk::ContextOptions co;
    co.validation = a.validation;
    co.device = a.device;
    vk::Context ctx(co);
    TraceConfig cfg = resolveConfig(a.trace, ctx, scene, width, height);
    cfg.trace.dumpHits = !a.dumpHits.empty();
    checkSceneFits(ctx, scene, cfg.grid, cfg.uniform, cfg.adaptive);
    GridAndRenderer g = buildGrid(ctx, scene, cfg);
    Renderer& renderer = *g.renderer;
    renderer.setOptions(cfg.trace);
    if (a.trace.emptyRadii == "on" && !renderer.emptyRadiiInUse())
        std::fprintf(stderr, "warning: --empty-radii on has no effect %s\n",
                     cfg.grid == GridKind::Adaptive ? "on the adaptive grid" : "with the shared-memory cache");

    std::printf("scene: %s, %zu triangles, %zu materials\n", scene.name.c_str(), scene.triangles.size(),
                scene.materials.size());
    std::printf("camera: eye %.9g,%.9g,%.9g target %.9g,%.9g,%.9g fov %.6g\n", cam.eye.x, cam.eye.y, cam.eye.z,
                cam.target.x, cam.target.y, cam.target.z, cam.fovDeg);
    std::printf("grid: %s\n%s", cfg.describeGrid().c_str(), g.stats.c_str());
    std::printf("%s\n", renderer.describe().c_str());
    const EffectSet fx = renderer.effects();
    std::printf("effects: %s (max depth %u, light samples %u, spp %u)\n", fx.names().c_str(), fx.maxDepth,
                renderer.lightSamples(), fx.multiSample ? renderer.options().spp : 1u);
    if (const std::string ps = renderer.pipelineStats(); !ps.empty()) std::printf("pipeline: %s\n", ps.c_str());

    const FrameTimes times = timeFrames(renderer, cam, a.frames);
    std::printf("frame times (ms):");
    for (double m : times.ms) std::printf(" %.3f", m);
    std::printf("\n");
    writeOutputs(a, renderer, width, height);
    const std::string extra = a.stats ? countingFrame(renderer, cam, times.median) : "";
    if (ctx.validationEnabled() && ctx.validationErrors() > 0) {
        std::fprintf(stderr, "error: %u Vulkan validation errors\n", ctx.validationErrors());
        return 3;
    }

    const TraceOptions& used = renderer.options();  // as applied (--baseline forces some; the fallback)
    const std::string schedule = std::string(used.persistent ? "persistent" : "tile") +
                                 (renderer.scheduleFellBack() ? "(fallback)" : "");
    // The inline triangle copies as in force (left out where they do not fit: the fallback) and
    // the descriptors the references take (1: bound whole).
    const char* inlineTris = renderer.inlineTrianglesFellBack() ? "off(fallback)"
                             : used.inlineTriangles ? "on" : "off";
    const char* texel = renderer.texelLoadsFellBack() ? "off(fallback)" : renderer.texelLoadsInUse() ? "on" : "off";
    const uint64_t refCount = g.uniform ? g.uniform->refs.size() : g.adaptive->refs.size();
    const uint32_t refChunks = chunkCount(refCount, renderer.grid().refChunkShift());
    const uint32_t triChunks = chunkCount(3ull * scene.triangles.size(), renderer.scene().triChunkShift());
    const uint32_t cellChunks = g.uniform ? chunkCount(g.uniform->cellStart.size(), renderer.grid().cellChunkShift()) : 0u;
    std::printf("device=%s scene=%s tris=%zu res=%ux%u grid=%s build_ms=%.3f frame_ms=%.4f p95_ms=%.4f mrays=%.3f "
                "shadows=%d effects=%s max_depth=%u light_samples=%u spp=%u shared=%d schedule=%s inline_tris=%s texel_loads=%s ref_chunks=%u "
                "tri_chunks=%u cell_chunks=%u groups=%ux%u driver=%s%s\n",
                noSpaces(ctx.deviceName()).c_str(), noSpaces(scene.name).c_str(), scene.triangles.size(), width, height,
                a.trace.baseline ? "uniform-baseline" : gridKindName(cfg.grid), g.buildMs, times.median, times.p95,
                double(width) * height / (times.median * 1e3), int(used.shadows), fx.names().c_str(), fx.maxDepth,
                renderer.lightSamples(), fx.multiSample ? used.spp : 1u,
                int(renderer.sharedCacheInUse()),
                schedule.c_str(), inlineTris, texel, refChunks, triChunks, cellChunks, renderer.groupsX(), renderer.groupsY(),
                ctx.driver().empty() ? "unknown" : noSpaces(ctx.driver()).c_str(), extra.c_str());
    return 0;
}

}  // namespace gt::app
