// gridtrace CLI: `render` (headless frame -> PNG, hit dumps, GPU frame time), `devices`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "bench.h"
#include "common.h"
#include "render/renderer.h"
#include "scene/camera.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "util/error.h"
#include "util/io.h"
#include "util/memory.h"
#include "vk/context.h"

namespace {

using namespace gt;
using namespace gt::app;

struct RenderArgs {
    std::string scene = "cornell";
    std::string grid = "auto";
    std::string res = "512x512";
    std::string out = "gridtrace.png";
    std::string eye, target, up = "0,1,0";
    double fov = 45.0;
    std::string dumpHits;
    int frames = 5;
    double lambda = 0;  // 0 = device default
    uint32_t maxPerVoxel = 6;
    int expand = -1;         // adaptive voxel expansion rounds; -1 = device default
    double refineCost = -1;  // -1 = device default
    double latticeLambda = 8.0;
    std::string lookup = "auto";
    bool bboxInsertion = false;
    bool noShadows = false;
    std::string sharedCache = "auto";
    std::string schedule = "auto";
    std::string groups;
    uint32_t sharedKb = 0;
    uint32_t macroShift = 2;
    std::string blockSkip = "auto";
    uint32_t refsPerIter = 0;
    std::string loop = "auto";
    int mailbox = -1;  // -1 = device default
    std::string eagerCells = "auto";
    std::string emptyRadii = "auto";
    bool fusedShear = false;
    WalkShapeFlags shape;
    bool baseline = false;
    std::string device;
    bool validation = false;
    bool stats = false;
    bool fovGiven = false, upGiven = false;  // --fov / --up on the command line (override a scene file's camera)
};

int runRender(const RenderArgs& a) {
    uint32_t width, height;
    parseSize("--res", a.res, width, height);
    if (a.baseline && a.grid == "adaptive") throw Error("--baseline walks the uniform grid: drop --grid adaptive");
    // The other flags are checked before any work (scene load, grid build, Vulkan).
    if (!a.eye.empty()) parseVec3("--eye", a.eye);
    if (!a.target.empty()) parseVec3("--target", a.target);
    if (glm::length(parseVec3("--up", a.up)) == 0.0) throw Error("--up " + a.up + ": must not be the zero vector");
    if (!a.groups.empty()) {
        uint32_t gx, gy;
        parseSize("--groups", a.groups, gx, gy);
    }
    checkOutputPath("--out", a.out);
    if (!a.dumpHits.empty()) checkOutputPath("--dump-hits", a.dumpHits + "_t.bin");

    // Scene and camera. A scene file's camera is used unless --eye or --target is given;
    // --fov and --up, where given, override its values.
    std::optional<Camera> fileCamera;
    Scene scene = loadScene(a.scene, &fileCamera);
    Camera cam = Camera::defaultFor(scene.worldBounds(), width, height, a.fov);
    const bool useFileCamera = fileCamera && a.eye.empty() && a.target.empty();
    if (useFileCamera) {
        cam = *fileCamera;
        if (a.fovGiven) cam.fovDeg = a.fov;
    }
    if (!a.eye.empty()) cam.eye = parseVec3("--eye", a.eye);
    if (!a.target.empty()) cam.target = parseVec3("--target", a.target);
    if (!useFileCamera || a.upGiven) cam.up = parseVec3("--up", a.up);
    const glm::dvec3 f = cam.target - cam.eye;
    if (glm::length(f) == 0.0) throw Error("--eye and --target must differ");
    if (glm::length(glm::cross(glm::normalize(f), cam.up)) < 1e-9)
        throw Error("--up must not be parallel to the view direction");

    // GPU.
    vk::ContextOptions co;
    co.validation = a.validation;
    co.device = a.device;
    vk::Context ctx(co);
    // Grid.
    const bool adaptive = a.grid == "adaptive" || (a.grid == "auto" && !a.baseline && defaultAdaptiveGrid(ctx));
    GridBuildOptions go;
    go.lambda = a.lambda > 0 ? a.lambda : defaultLambda(ctx);
    go.exactInsertion = !a.bboxInsertion;
    AdaptiveBuildOptions ao;
    ao.maxPerVoxel = a.maxPerVoxel;
    ao.expandLayers = a.expand >= 0 ? uint32_t(a.expand) : defaultExpandLayers(ctx);
    ao.refineStepCost = a.refineCost >= 0 ? a.refineCost : defaultRefineCost(ctx);
    ao.latticeLambda = a.latticeLambda;
    ao.maxMapSubVoxels = kMapSubVoxels;
    go.maxBuildBytes = ao.maxBuildBytes = defaultBuildByteLimit();  // half of MemAvailable
    std::unique_ptr<UniformGrid> ugrid;
    std::unique_ptr<AdaptiveGrid> agrid;
    if (adaptive) agrid = std::make_unique<AdaptiveGrid>(buildAdaptiveGrid(scene, ao));
    else ugrid = std::make_unique<UniformGrid>(buildUniformGrid(scene, go));
    const double buildMs = adaptive ? agrid->stats.buildMs : ugrid->stats.buildMs;

    std::unique_ptr<Renderer> rendererPtr =
        adaptive ? std::make_unique<Renderer>(ctx, scene, *agrid) : std::make_unique<Renderer>(ctx, scene, *ugrid);
    Renderer& renderer = *rendererPtr;
    TraceOptions opt;
    opt.width = width;
    opt.height = height;
    opt.shadows = !a.noShadows;
    opt.persistent = a.schedule == "auto" ? defaultPersistent(ctx, opt.shadows, adaptive) : a.schedule == "persistent";
    opt.sharedCache = a.sharedCache == "auto" ? defaultSharedCache(ctx) : a.sharedCache == "on";
    opt.sharedBytes = a.sharedKb * 1024;
    opt.macroShift = a.macroShift;
    opt.blockSkip = a.blockSkip == "auto" ? -1 : a.blockSkip == "on";
    opt.refsPerIter = a.refsPerIter;
    opt.flatLoop = parseLoop(ctx, a.loop);
    opt.mailbox = a.mailbox >= 0 ? uint32_t(a.mailbox) : defaultMailbox(ctx);
    opt.eagerCells = a.eagerCells == "auto" ? defaultEagerCells(ctx) : a.eagerCells == "on";
    opt.emptyRadii = a.emptyRadii == "auto" ? defaultEmptyRadii(ctx) : a.emptyRadii == "on";
    opt.preciseShear = !a.fusedShear;
    a.shape.apply(ctx, opt);
    opt.baseline = a.baseline;
    opt.dumpHits = !a.dumpHits.empty();
    opt.treeLookup = a.lookup == "tree";  // auto and map: the map where the build made one
    if (!a.groups.empty()) {
        uint32_t gx, gy;
        parseSize("--groups", a.groups, gx, gy);
        opt.groupsX = gx;
        opt.groupsY = gy;
    }
    renderer.setOptions(opt);
    if (a.emptyRadii == "on" && !renderer.emptyRadiiInUse())
        std::fprintf(stderr, "warning: --empty-radii on has no effect %s\n",
                     adaptive ? "on the adaptive grid" : "with the shared-memory cache or without block skipping");

    std::printf("scene: %s, %zu triangles, %zu materials\n", scene.name.c_str(), scene.triangles.size(),
                scene.materials.size());
    std::printf("camera: eye %.6g,%.6g,%.6g target %.6g,%.6g,%.6g fov %.4g\n", cam.eye.x, cam.eye.y, cam.eye.z,
                cam.target.x, cam.target.y, cam.target.z, cam.fovDeg);
    if (adaptive)
        std::printf("grid: adaptive (K %u, lattice lambda %.3g, expansion %u)\n%s", ao.maxPerVoxel, ao.latticeLambda,
                    ao.expandLayers, agrid->stats.summary().c_str());
    else
        std::printf("grid: uniform (%s insertion, lambda %.3g)\n%s", go.exactInsertion ? "exact" : "bounding-box",
                    go.lambda, ugrid->stats.summary().c_str());
    std::printf("%s\n", renderer.describe().c_str());
    if (const std::string ps = renderer.pipelineStats(); !ps.empty()) std::printf("pipeline: %s\n", ps.c_str());

    // Warm-up, then the median of `frames` timed frames.
    const FrameTimes times = timeFrames(renderer, cam, a.frames);
    const double median = times.median;
    std::printf("frame times (ms):");
    for (double m : times.ms) std::printf(" %.3f", m);
    std::printf("\n");

    // Outputs.
    if (!a.out.empty()) {
        const std::vector<uint32_t> px = renderer.readColor();
        writePng(a.out, px.data(), width, height);
        std::printf("wrote %s\n", a.out.c_str());
    }
    if (!a.dumpHits.empty()) {
        const std::vector<float> t = renderer.readHitT();
        const std::vector<uint32_t> p = renderer.readHitPrim();
        writeFileAtomic(a.dumpHits + "_t.bin", t.data(), t.size() * 4);
        writeFileAtomic(a.dumpHits + "_prim.bin", p.data(), p.size() * 4);
        std::printf("wrote %s_t.bin %s_prim.bin\n", a.dumpHits.c_str(), a.dumpHits.c_str());
    }

    // Optional counting frame (not timed): rays, cells visited, triangles tested.
    std::string extra;
    if (a.stats) {
        TraceOptions so = opt;
        so.countStats = true;
        renderer.setOptions(so);
        renderer.render(cam);
        const gpu::TraceCounters c = renderer.readCounters();
        const double rays = std::max(1u, c.rays);
        std::printf("rays: %u (%u primary hits), %.2f cells visited and %.2f triangles tested per ray\n", c.rays,
                    c.hits, c.cellsVisited / rays, c.trisTested / rays);
        char buf[160];
        std::snprintf(buf, sizeof buf, " rays=%u cells_per_ray=%.3f tris_per_ray=%.3f total_mrays=%.3f", c.rays,
                      c.cellsVisited / rays, c.trisTested / rays, c.rays / (median * 1e3));
        extra = buf;
    }
    if (ctx.validationEnabled() && ctx.validationErrors() > 0) {
        std::fprintf(stderr, "error: %u Vulkan validation errors\n", ctx.validationErrors());
        return 3;
    }

    const double mrays = double(width) * height / (median * 1e3);
    const TraceOptions& used = renderer.options();  // as the renderer applied them (--baseline forces some)
    std::printf("device=%s scene=%s tris=%zu res=%ux%u grid=%s build_ms=%.3f frame_ms=%.4f mrays=%.3f "
                "shadows=%d shared=%d schedule=%s groups=%ux%u driver=%s%s\n",
                noSpaces(ctx.deviceName()).c_str(), noSpaces(scene.name).c_str(), scene.triangles.size(), width,
                height, a.baseline ? "uniform-baseline" : adaptive ? "adaptive" : "uniform", buildMs, median, mrays, int(used.shadows),
                int(used.sharedCache), used.persistent ? "persistent" : "tile", renderer.groupsX(), renderer.groupsY(),
                ctx.driver().empty() ? "unknown" : noSpaces(ctx.driver()).c_str(), extra.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"gridtrace: a Vulkan compute ray tracer over uniform and adaptive grids (3DDDA)"};
    app.require_subcommand(0, 1);
    RenderArgs ra;
    CLI::App* render = app.add_subcommand("render", "render one frame headless, write a PNG, print the GPU frame time");
    render->add_option("--scene", ra.scene, "procedural scene name (cornell, sphereflake, teapot-stadium, random), an OBJ file or a scene file (.json)")
        ->capture_default_str();
    render->add_option("--grid", ra.grid,
                       "acceleration grid: auto (measured default: adaptive on GPUs, uniform on CPU drivers) | uniform | adaptive")
        ->check(CLI::IsMember({"auto", "uniform", "adaptive"}))->capture_default_str();
    render->add_option("--refine-cost", ra.refineCost,
                       "adaptive grid: also split voxels of <= K triangles where the surface-area cost drops, a step "
                       "costing C triangle tests (0 = off; default: device's)")
        ->check(CLI::Range(0.0, 1000.0));
    render->add_option("--expand", ra.expand,
                       "adaptive grid: rounds of voxel expansion (each voxel's walk box grows by a layer per face "
                       "over neighbours listing only its triangles); 0 = off, default: the device's")
        ->check(CLI::Range(0, 1000));
    render->add_option("--max-per-voxel", ra.maxPerVoxel, "adaptive grid: split voxels until at most K triangles, K in [0, 100000]")
        ->check(CLI::Range(0, 100000))->capture_default_str();
    render->add_option("--lattice-lambda", ra.latticeLambda, "adaptive grid: at least lambda x triangles sub-voxels, (0, 1000]")
        ->check(CLI::Range(1e-6, 1000.0))->capture_default_str();
    render->add_option("--lookup", ra.lookup,
                       "adaptive grid voxel lookup: auto (map where built) | tree (split-tree descent) | map")
        ->check(CLI::IsMember({"auto", "tree", "map"}))->capture_default_str();
    render->add_option("--res", ra.res, "image size WIDTHxHEIGHT")->capture_default_str();
    render->add_option("--out", ra.out, "PNG to write ('' for none)")->capture_default_str();
    render->add_option("--eye", ra.eye, "camera position x,y,z (default: from +Z, bounding sphere fits)");
    render->add_option("--target", ra.target, "point looked at x,y,z (default: box centre)");
    render->add_option("--up", ra.up, "up vector x,y,z")->capture_default_str();
    render->add_option("--fov", ra.fov, "vertical field of view in degrees, (0, 180)")
        ->check(numberIn(0.0, 180.0, true, true))->capture_default_str();
    render->add_option("--dump-hits", ra.dumpHits, "write PREFIX_t.bin (float32) and PREFIX_prim.bin (uint32)");
    render->add_option("--frames", ra.frames, "timed frames after one warm-up (median reported), >= 1")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    render->add_option("--lambda", ra.lambda,
                       "grid density: cells ~ lambda x triangles, (0, 1000] (default: 8 on GPUs, 4 on CPU drivers)")
        ->check(numberIn(0.0, 1000.0, true, false));
    render->add_flag("--bbox-insertion", ra.bboxInsertion, "insert triangles by bounding box instead of the exact SAT test");
    render->add_flag("--no-shadows", ra.noShadows, "primary rays only");
    render->add_option("--shared-cache", ra.sharedCache, "occupancy bits in shared memory: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    render->add_option("--shared-kb", ra.sharedKb, "shared-memory budget of the cache in KiB (0 = default)")
        ->check(CLI::Range(0, 1024));
    render->add_option("--macro-shift", ra.macroShift, "empty blocks of 2^S cells per axis are crossed in one step, S in [0, 6]")
        ->check(CLI::Range(0, 6))->capture_default_str();
    render->add_option("--block-skip", ra.blockSkip, "uniform grid: cross empty occupancy blocks in one step: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    render->add_option("--empty-radii", ra.emptyRadii,
                       "uniform grid: per block the distance to the nearest occupied block, so a ray crosses the whole "
                       "cube of empty blocks around it in one step: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    render->add_flag("--fused-shear", ra.fusedShear,
                     "triangle test: let the driver fuse the sheared vertex coordinates (fewer instructions; the edge "
                     "functions stay unfused, so the test stays watertight)");
    addWalkShapeFlags(render, ra.shape);
    render->add_option("--refs-per-iter", ra.refsPerIter, "triangle references per loop iteration, 1..4 (0 = device default)")
        ->check(CLI::Range(0, 4));
    render->add_option("--loop", ra.loop,
                       "loop shape: auto (lean on GPUs, nested on CPU drivers) | nested (while-while) | flat (if-if) | "
                       "lean (uniform grid: the textbook's control flow, empty blocks skipped from empty cells; same "
                       "cells and hits)")
        ->check(CLI::IsMember({"auto", "nested", "flat", "lean"}))->capture_default_str();
    render->add_option("--mailbox", ra.mailbox,
                       "triangles each ray remembers as tested so a triangle in several cells is tested once: 0 (off), 4 or 8 "
                       "(default: the device's)")
        ->check(CLI::IsMember({0, 4, 8}));
    render->add_option("--eager-cells", ra.eagerCells,
                       "uniform grid: load a cell's reference range together with its block's occupancy bit: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    render->add_option("--schedule", ra.schedule,
                       "tile schedule: auto (measured default: persistent on CPU drivers with shadows, else per tile) | "
                       "persistent (interleaved) | tile (one workgroup per tile)")
        ->check(CLI::IsMember({"auto", "persistent", "tile"}))->capture_default_str();
    render->add_option("--groups", ra.groups, "persistent workgroups WxH (default: from the device)");
    render->add_option("--device", ra.device, "Vulkan device: index or name substring (default: best GPU, else lavapipe)");
    render->add_flag("--validation", ra.validation, "enable Vulkan validation layers (errors fail the run)");
    render->add_flag("--baseline", ra.baseline,
                     "run the yardstick kernel instead: a textbook uniform-grid tracer (one workgroup per tile, no "
                     "shared memory, Moller-Trumbore, primary rays; pair with --bbox-insertion for the issue's floor)");
    render->add_flag("--stats", ra.stats, "one extra counting frame: rays, cells visited, triangles tested");

    BenchArgs ba;
    CLI::App* bench = app.add_subcommand("bench", "benchmark matrix (GPU timestamps): scenes x mechanisms on/off");
    bench->add_option("--suite", ba.suite, "lavapipe (512x512 cases) | gpu (adds 1920x1080 and 4K cases)")
        ->check(CLI::IsMember({"lavapipe", "cpu", "gpu", "all"}))->capture_default_str();
    bench->add_option("--assets", ba.assets, "folder with bunny.obj, sponza_dabrovic.obj, ... (cases skip without it)")
        ->capture_default_str();
    bench->add_option("--json", ba.json, "write results as JSON");
    bench->add_option("--variants", ba.variantList, "comma-separated variants to run (default: all), e.g. default,primary-default");
    bench->add_option("--grid", ba.grid, "grids to run: uniform | adaptive | both")
        ->check(CLI::IsMember({"uniform", "adaptive", "both"}))->capture_default_str();
    bench->add_option("--only", ba.only, "run only cases whose scene name contains this");
    bench->add_option("--view", ba.view, "run only cases with this view label (e.g. hagrid, inside, +z)");
    bench->add_option("--res", ba.res, "run only cases of this image size WxH");
    bench->add_option("--frames", ba.frames, "timed frames per run (median)")->check(CLI::Range(1, 10000))->capture_default_str();
    bench->add_option("--lambda", ba.lambda, "grid density (default: 8 on GPUs, 4 on CPU drivers)")
        ->check(numberIn(0.0, 1000.0, true, false));
    bench->add_option("--device", ba.device, "Vulkan device: index or name substring");
    bench->add_option("--mailbox", ba.mailbox, "base configuration: mailbox 0, 4 or 8 (default: the device's)")
        ->check(CLI::IsMember({0, 4, 8}));
    bench->add_option("--eager-cells", ba.eagerCells, "base configuration: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    bench->add_option("--empty-radii", ba.emptyRadii, "base configuration: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    bench->add_option("--loop", ba.loop, "base configuration: auto|nested|flat|lean")
        ->check(CLI::IsMember({"auto", "nested", "flat", "lean"}))->capture_default_str();
    bench->add_flag("--fused-shear", ba.fusedShear, "base configuration: fused sheared vertices in the triangle test");
    bench->add_option("--refine-cost", ba.refineCost, "base configuration: adaptive refinement below K (0 = off)")
        ->check(numberIn(0.0, 1000.0, false, false));
    addWalkShapeFlags(bench, ba.shape);
    bench->add_option("--expand", ba.expand, "base configuration: adaptive voxel expansion rounds (0 = off)")
        ->check(CLI::Range(0, 1000));
    bench->add_option("--max-per-voxel", ba.maxPerVoxel, "base configuration: adaptive grid K")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    bool noVariants = false;
    bench->add_flag("--no-variants", noVariants, "only the default configuration (primary and primary+shadow)");

    CLI::App* devices = app.add_subcommand("devices", "list Vulkan devices");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    ra.fovGiven = render->count("--fov") > 0;
    ra.upGiven = render->count("--up") > 0;
    try {
        if (*devices) {
            for (const vk::DeviceInfo& d : vk::Context::listDevices())
                std::printf("%u: %s (Vulkan %u.%u)\n", d.index, d.name.c_str(), VK_API_VERSION_MAJOR(d.apiVersion),
                            VK_API_VERSION_MINOR(d.apiVersion));
            return 0;
        }
        if (*bench) {
            checkOutputPath("--json", ba.json);
            ba.variants = !noVariants;
            return runBench(ba);
        }
        return runRender(ra);  // `render` is also the default command
    } catch (const gt::Error& e) {
        std::fprintf(stderr, "gridtrace: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gridtrace: internal error: %s\n", e.what());
        return 2;
    }
}
