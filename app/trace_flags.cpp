#include "trace_flags.h"

#include <cstdio>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "util/error.h"
#include "util/memory.h"

namespace gt::app {

void addBuildFlags(CLI::App* app, TraceFlags& f) {
    app->add_option("--grid", f.grid,
                    "acceleration grid: auto (the device's default, docs/benchmarks.md) | uniform | adaptive")
        ->check(CLI::IsMember({"auto", "uniform", "adaptive"}))
        ->capture_default_str();
    app->add_option("--lambda", f.lambda, "uniform grid density: cells ~ lambda x triangles, (0, 1000] (default: the device's)")
        ->check(numberIn(0.0, 1000.0, true, false));
    app->add_flag("--bbox-insertion", f.bboxInsertion, "insert triangles by bounding box instead of the exact SAT test");
    app->add_option("--max-per-voxel", f.maxPerVoxel, "adaptive grid: split voxels until at most K triangles, K in [0, 100000]")
        ->check(CLI::Range(0, 100000));
    app->add_option("--lattice-lambda", f.latticeLambda, "adaptive grid: at least lambda x triangles sub-voxels, (0, 1000]")
        ->check(numberIn(0.0, 1000.0, true, false));
    app->add_option("--lattice-fineness", f.latticeFineness,
                    "adaptive grid: sub-voxels across a small triangle (the 10 % quantile of the triangles' sizes; "
                    "default 0.5, one sub-voxel spanning two), (0, 64]")
        ->check(numberIn(0.0, 64.0, true, false));
    app->add_option("--lookup", f.lookup, "adaptive grid voxel lookup: auto (the map where built) | tree | map")
        ->check(CLI::IsMember({"auto", "tree", "map"}))
        ->capture_default_str();
    app->add_option("--expand", f.expand,
                    "adaptive grid: rounds of voxel expansion (each voxel's walk box grows by a layer per face over "
                    "neighbours listing only its triangles); 0 = off, default: the device's")
        ->check(CLI::Range(0, 1000));
    app->add_option("--refine-cost", f.refineCost,
                    "adaptive grid: also split voxels of <= K triangles where the surface-area cost drops, a step "
                    "costing C triangle tests (0 = off; default: the device's)")
        ->check(numberIn(0.0, 1000.0, false, false));
    app->add_option("--merge-cost", f.mergeCost,
                    "adaptive grid: merge neighbouring voxels whose shared face is whole on both where the "
                    "surface-area cost, a step priced as C triangle tests, does not rise (0 = off; default: the "
                    "device's)")
        ->check(numberIn(0.0, 1000.0, false, false));
    app->add_option("--max-build-mb", f.maxBuildMb,
                    "refuse a grid build that would need more than this many MiB of memory (default: half of the "
                    "machine's available memory)")
        ->check(numberIn(0.0, 1e9, true, false));
}

void addTraceFlags(CLI::App* app, TraceFlags& f) {
    app->add_option("--schedule", f.schedule,
                    "tile schedule: auto (the device's default) | persistent (a fixed set of workgroups dealt the "
                    "tiles interleaved) | tile (one workgroup per tile)")
        ->check(CLI::IsMember({"auto", "persistent", "tile"}))
        ->capture_default_str();
    app->add_option("--groups", f.groups, "persistent workgroups WxH (default: from the device)");
    app->add_option("--shared-cache", f.sharedCache,
                    "the grid's lookup data in shared memory (uniform: occupancy bits; adaptive: the tree lookup's "
                    "start nodes): auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
    app->add_option("--empty-radii", f.emptyRadii,
                    "uniform grid: per block the distance to the nearest occupied block, so a ray crosses the whole "
                    "cube of empty blocks around it in one step: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
    app->add_option("--texel-loads", f.texelLoads,
                    "read the grid's arrays and the triangles through texel buffers instead of storage buffers "
                    "(where they fit; a CPU driver fetches texels for a whole SIMD row at once): auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
    app->add_flag("--no-shadows", f.noShadows, "primary rays only");
    app->add_flag("--trace-only", f.traceOnly,
                  "camera rays traced to their nearest hit (t and triangle kept), no shading and no other ray: the "
                  "work a trace-only kernel (hagrid, a ray query) times; the image is grey where a ray hit");
    app->add_option("--effects", f.effects,
                    "effects to keep of those the scene calls for, comma-separated: shadows, reflection, refraction, "
                    "specular, emission, smooth-normals, textures, soft-shadows, multi-sample; 'all', 'none', or -NAME to switch one off (never turns on "
                    "what the scene does not call for)")
        ->capture_default_str();
    app->add_option("--max-depth", f.maxDepth,
                    "secondary bounces (reflection, refraction) per path, 0-64; default: the scene's (0 without "
                    "mirrors and glass)")
        ->check(CLI::Range(0, 64));
    app->add_option("--light-samples", f.lightSamples,
                    "shadow-ray samples per hit on each area light (soft shadows), stratified, 1-1024; default: " +
                        std::to_string(kDefaultLightSamples) +
                        " where the scene has area lights or emissive triangles (a point light always casts one)")
        ->check(CLI::Range(1, int(gpu::kMaxLightSamples)));
    app->add_option("--spp", f.spp,
                    "camera rays per pixel, stratified and jittered in the pixel (multi-sample anti-aliasing), "
                    "1-1024; 1: one ray through the centre")
        ->check(CLI::Range(1, int(gpu::kMaxSpp)))
        ->capture_default_str();
    app->add_option("--seed", f.seed, "random seed of the light samples and jitter (the same seed renders the same image)")
        ->check(CLI::Range(0, 2147483647))
        ->capture_default_str();
    app->add_flag("--baseline", f.baseline,
                  "run the yardstick kernel instead: a textbook uniform-grid tracer (one workgroup per tile, no shared "
                  "memory, Lambert from one point light with a hard shadow ray unless --no-shadows; with --bbox-insertion the "
                  "floor tracer of the benchmark)");
    app->add_option("--triangle-test", f.triangleTest,
                    "baseline kernel's triangle test: mt (Moller-Trumbore) | watertight (Woop-Benthin-Wald, as the "
                    "real kernel)")
        ->check(CLI::IsMember({"mt", "watertight"}))
        ->capture_default_str();
}

void checkTraceFlags(const TraceFlags& f) {
    if (f.baseline && f.grid == "adaptive") throw Error("--baseline walks the uniform grid: drop --grid adaptive");
    if (f.baseline && f.traceOnly) throw Error("--trace-only runs the real kernel: drop --baseline");
    restrictEffects(EffectSet::everything(), f.effects);  // names known
    if (!f.groups.empty()) {
        uint32_t gx, gy;
        parseSize("--groups", f.groups, gx, gy);
    }
}

TraceConfig resolveConfig(const TraceFlags& f, const vk::Context& ctx, const Scene& scene, uint32_t width,
                          uint32_t height) {
    TraceConfig c;
    if (f.baseline || f.grid == "uniform") c.grid = GridKind::Uniform;
    else if (f.grid == "adaptive") c.grid = GridKind::Adaptive;
    else c.grid = defaultGrid(ctx, scene);

    c.uniform = defaultUniformBuild(ctx);
    if (f.lambda > 0) c.uniform.lambda = f.lambda;
    c.uniform.exactInsertion = !f.bboxInsertion;
    c.adaptive = defaultAdaptiveBuild(ctx);
    if (f.maxPerVoxel >= 0) c.adaptive.maxPerVoxel = uint32_t(f.maxPerVoxel);
    if (f.latticeLambda > 0) c.adaptive.latticeLambda = f.latticeLambda;
    if (f.latticeFineness > 0) c.adaptive.subVoxelsPerTriangle = f.latticeFineness;
    if (f.expand >= 0) c.adaptive.expandLayers = uint32_t(f.expand);
    if (f.refineCost >= 0) c.adaptive.refineStepCost = f.refineCost;
    if (f.mergeCost >= 0) c.adaptive.mergeStepCost = f.mergeCost;
    // The builds' absolute memory limit: --max-build-mb, else half of the machine's available memory.
    const uint64_t limit = f.maxBuildMb > 0 ? uint64_t(f.maxBuildMb * 1048576.0) : defaultBuildByteLimit();
    c.uniform.maxBuildBytes = c.adaptive.maxBuildBytes = limit;

    // The scene's effects, less those --effects and --no-shadows switch off.
    EffectSet called = sceneEffects(scene);
    called.multiSample = f.spp > 1;  // the options call for it, not the scene
    const EffectSet kept = restrictEffects(called, f.effects);
    const bool shadows = !f.noShadows && kept.shadows;
    const bool sampled = kept.multiSample || (kept.softShadows && f.lightSamples != 1);
    c.trace = defaultTraceOptions(ctx, c.grid, shadows, sampled);
    c.trace.effects = kept.bits();
    c.trace.maxDepth = f.maxDepth;
    c.trace.lightSamples = uint32_t(f.lightSamples);
    c.trace.spp = uint32_t(f.spp);
    c.trace.seed = uint32_t(f.seed);
    c.trace.width = width;
    c.trace.height = height;
    if (f.schedule != "auto") c.trace.persistent = f.schedule == "persistent";
    if (f.sharedCache != "auto") c.trace.sharedCache = f.sharedCache == "on";
    if (f.emptyRadii != "auto") c.trace.emptyRadii = f.emptyRadii == "on";
    if (f.texelLoads != "auto") c.trace.texelLoads = f.texelLoads == "on";
    if (f.lookup != "auto") c.trace.treeLookup = f.lookup == "tree";
    c.trace.traceOnly = f.traceOnly;
    if (!f.groups.empty()) parseSize("--groups", f.groups, c.trace.groupsX, c.trace.groupsY);
    c.trace.baseline = f.baseline;
    c.trace.baselineWoop = f.triangleTest == "watertight";
    return c;
}

std::string TraceConfig::describeGrid() const {
    char buf[256];
    if (grid == GridKind::Adaptive)
        std::snprintf(buf, sizeof buf, "adaptive (K %u, lattice lambda %.3g, fineness %.3g, refinement cost %.3g, merge cost %.3g, expansion %u)",
                      adaptive.maxPerVoxel, adaptive.latticeLambda, adaptive.subVoxelsPerTriangle, adaptive.refineStepCost,
                      adaptive.mergeStepCost, adaptive.expandLayers);
    else
        std::snprintf(buf, sizeof buf, "uniform (%s insertion, lambda %.3g)",
                      uniform.exactInsertion ? "exact" : "bounding-box", uniform.lambda);
    return buf;
}

}  // namespace gt::app
