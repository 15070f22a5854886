// `gridtrace bench`: a benchmark matrix measured with GPU timestamps. Each case (scene, camera,
// resolution) runs the default configuration and variants that switch one mechanism
// (interleaved persistent tiles, shared-memory cache, exact insertion, shadow rays), so what
// each costs or saves is measured on the device at hand. Results go to stdout as a table and
// to a JSON file.
#include "bench.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "common.h"
#include "util/error.h"
#include "util/io.h"
#include "vk/context.h"

namespace gt::app {

namespace {

struct BenchCase {
    std::string scene;    // procedural name or asset file name (under --assets)
    std::string view;     // label
    bool asset = false;
    uint32_t w = 512, h = 512;
    double fov = 45.0;
    std::optional<std::pair<glm::dvec3, glm::dvec3>> eyeTarget;  // default camera when empty
};

// Cameras from ../shared/PEERS.md (Embree at 512², hagrid and NVIDIA RT at 1920x1080).
std::vector<BenchCase> suite(const std::string& name) {
    using P = std::pair<glm::dvec3, glm::dvec3>;
    const P bunnyZ{{-0.0168405, 0.110154, 0.325426}, {-0.0168405, 0.110154, -0.001537}};
    const P teapotZ{{0.217, 1.575, 10.7201}, {0.217, 1.575, 0}};
    const P sponzaInside{{13.9352, 7.37331, 0.00148845}, {0.0072403, 7.37331, 0.00148845}};
    const P cornellFront{{278, 273, -800}, {278, 273, 0}};
    std::vector<BenchCase> s = {
        {"cornell", "+z", false},
        {"sphereflake", "+z", false},
        {"teapot-stadium", "+z", false},
        {"random", "+z", false},
        {"bunny.obj", "+z", true, 512, 512, 45, bunnyZ},
        {"bunny_lowres.obj", "+z", true},
        {"teapot.obj", "+z", true, 512, 512, 45, teapotZ},
        {"cornell_box.obj", "from -z", true, 512, 512, 39.3, cornellFront},
        {"sponza_dabrovic.obj", "inside", true, 512, 512, 45, sponzaInside},
    };
    if (name == "gpu" || name == "all") {
        const P sponzaHagrid{{-15, 3, 0}, {10, 5, 0}};
        const P bunnyHagrid{{0.10285, 0.19993, 0.19795}, {-0.01684, 0.11015, -0.00154}};
        const P teapotHagrid{{3.802, 4.264, 5.975}, {0.217, 1.575, 0}};
        s.push_back({"sponza_dabrovic.obj", "hagrid", true, 1920, 1080, 60, sponzaHagrid});
        s.push_back({"bunny.obj", "hagrid", true, 1920, 1080, 60, bunnyHagrid});
        s.push_back({"teapot.obj", "hagrid", true, 1920, 1080, 60, teapotHagrid});
        s.push_back({"cornell_box.obj", "hagrid", true, 1920, 1080, 39.3, cornellFront});
        s.push_back({"sponza_dabrovic.obj", "hagrid", true, 3840, 2160, 60, sponzaHagrid});
        s.push_back({"bunny.obj", "+z", true, 1920, 1080, 45, bunnyZ});
    } else if (name != "lavapipe" && name != "cpu") {
        throw Error("--suite " + name + ": expected lavapipe, gpu or all");
    }
    return s;
}

struct Variant {
    std::string name;
    bool shadows = true;
    int persistent = -1;   // -1 = device default, 2 = the opposite of the default
    int shared = -1;       // -1 = device default, 2 = the opposite of the default
    bool exact = true;
    bool blockSkip = true;
    bool adaptive = false;
    bool treeLookup = false;
    double lambda = 0;     // 0 = --lambda
    uint32_t refsPerIter = 0;
    uint32_t macroShift = 2;
    bool inlineTris = true;
    int flatLoop = -1;     // -1 = default, 0 nested, 1 flat
    bool refineFlip = false;  // adaptive: refinement below K the other way than the device default
    int mailbox = -1;      // -1 = device default, else 0, 4, 8
    int eager = -1;        // -1 = device default, 2 = the opposite
    int radii = -1;        // -1 = device default, 2 = the opposite
    int fusedShear = -1;   // triangle test: sheared vertices may be fused: -1 = base, 0 no, 1 yes
    bool baseline = false; // the yardstick kernel (shaders/baseline.comp)
    bool baselineWoop = false;  // ... with the watertight triangle test
};

// Each variant switches one mechanism off (or to its alternative) against "default"; the
// primary-only sweeps at the end tune the grid density and loop shape on the device at hand.
std::vector<Variant> variants() {
    std::vector<Variant> v;
    for (bool shadows : {true, false}) {
        const std::string p = shadows ? "" : "primary-";
        Variant d;
        d.shadows = shadows;
        auto add = [&](const std::string& name, auto&& change) {
            Variant x = d;
            x.name = p + name;
            change(x);
            v.push_back(x);
        };
        add("default", [](Variant&) {});
        add("schedule-flip", [](Variant& x) { x.persistent = 2; });
        add("shared-flip", [](Variant& x) { x.shared = 2; });
        add("bbox", [](Variant& x) { x.exact = false; });
        add("no-block-skip", [](Variant& x) { x.blockSkip = false; });
        add("adaptive", [](Variant& x) { x.adaptive = true; });
        add("adaptive-shared-flip", [](Variant& x) { x.adaptive = true; x.shared = 2; });
        add("adaptive-tree", [](Variant& x) { x.adaptive = true; x.treeLookup = true; });
        add("no-inline", [](Variant& x) { x.inlineTris = false; });
        add("flat", [](Variant& x) { x.flatLoop = 1; });
        add("lean", [](Variant& x) { x.flatLoop = 2; });
        add("lean-no-block-skip", [](Variant& x) { x.flatLoop = 2; x.blockSkip = false; });
        add("nested", [](Variant& x) { x.flatLoop = 0; });
        add("adaptive-flat", [](Variant& x) { x.adaptive = true; x.flatLoop = 1; });
        add("adaptive-nested", [](Variant& x) { x.adaptive = true; x.flatLoop = 0; });
        add("adaptive-refine-flip", [](Variant& x) { x.adaptive = true; x.refineFlip = true; });
        add("mailbox0", [](Variant& x) { x.mailbox = 0; });
        add("mailbox4", [](Variant& x) { x.mailbox = 4; });
        add("mailbox8", [](Variant& x) { x.mailbox = 8; });
        add("eager-flip", [](Variant& x) { x.eager = 2; });
        add("radii-flip", [](Variant& x) { x.radii = 2; });
        add("fused-shear", [](Variant& x) { x.fusedShear = 1; });
        add("precise-shear", [](Variant& x) { x.fusedShear = 0; });
        add("fused-shear-mailbox8", [](Variant& x) { x.fusedShear = 1; x.mailbox = 8; });
        add("adaptive-fused-shear-refine-flip-mailbox8", [](Variant& x) {
            x.adaptive = true;
            x.fusedShear = 1;
            x.refineFlip = true;
            x.mailbox = 8;
        });
        add("radii-flip-mailbox8", [](Variant& x) { x.radii = 2; x.mailbox = 8; });
        add("adaptive-mailbox0", [](Variant& x) { x.adaptive = true; x.mailbox = 0; });
        add("adaptive-mailbox4", [](Variant& x) { x.adaptive = true; x.mailbox = 4; });
        add("adaptive-mailbox8", [](Variant& x) { x.adaptive = true; x.mailbox = 8; });
        // Combinations: refinement below K and the mailbox together, in both loop shapes.
        add("adaptive-refine-flip-mailbox8", [](Variant& x) { x.adaptive = true; x.refineFlip = true; x.mailbox = 8; });
        add("adaptive-refine-flip-mailbox8-flat", [](Variant& x) {
            x.adaptive = true;
            x.refineFlip = true;
            x.mailbox = 8;
            x.flatLoop = 1;
        });
        add("mailbox8-flat", [](Variant& x) { x.mailbox = 8; x.flatLoop = 1; });
        if (!shadows) {
            // The issue's floor, "a straightforward GLSL uniform-grid tracer (one workgroup per
            // tile, no shared memory, bounding-box insertion)", run on the same device.
            add("baseline", [](Variant& x) { x.baseline = true; x.exact = false; x.inlineTris = false; });
            // ... moved toward the real kernel one piece at a time: exact insertion, the
            // watertight test, inline triangles.
            add("baseline-exact", [](Variant& x) { x.baseline = true; x.inlineTris = false; });
            add("baseline-woop", [](Variant& x) { x.baseline = true; x.exact = false; x.inlineTris = false; x.baselineWoop = true; });
            add("baseline-inline", [](Variant& x) { x.baseline = true; x.exact = false; });
            add("baseline-exact-woop-inline", [](Variant& x) { x.baseline = true; x.baselineWoop = true; });
            add("lambda4", [](Variant& x) { x.lambda = 4; });
            add("lambda8", [](Variant& x) { x.lambda = 8; });
            add("lambda16", [](Variant& x) { x.lambda = 16; });
            add("refs1", [](Variant& x) { x.refsPerIter = 1; });
            add("refs2", [](Variant& x) { x.refsPerIter = 2; });
            add("refs4", [](Variant& x) { x.refsPerIter = 4; });
            add("shift3", [](Variant& x) { x.macroShift = 3; });
            add("flat-refs2", [](Variant& x) { x.flatLoop = 1; x.refsPerIter = 2; });
            add("flat-lambda16", [](Variant& x) { x.flatLoop = 1; x.lambda = 16; });
            add("lambda12-mailbox8", [](Variant& x) { x.lambda = 12; x.mailbox = 8; });
            add("lambda16-mailbox8", [](Variant& x) { x.lambda = 16; x.mailbox = 8; });
            add("lambda16-mailbox8-radii-flip", [](Variant& x) { x.lambda = 16; x.mailbox = 8; x.radii = 2; });
            add("adaptive-flat-refs2", [](Variant& x) { x.adaptive = true; x.flatLoop = 1; x.refsPerIter = 2; });
        }
    }
    return v;
}

}  // namespace

int runBench(const BenchArgs& a) {
    vk::ContextOptions co;
    co.device = a.device;
    vk::Context ctx(co);
    const bool sharedDefault = defaultSharedCache(ctx);
    // Base configuration: the device's defaults unless the command line set them.
    const uint32_t baseMailbox = a.mailbox >= 0 ? uint32_t(a.mailbox) : defaultMailbox(ctx);
    const bool baseEager = a.eagerCells == "auto" ? defaultEagerCells(ctx) : a.eagerCells == "on";
    const bool baseRadii = a.emptyRadii == "auto" ? defaultEmptyRadii(ctx) : a.emptyRadii == "on";
    const int baseLoop = parseLoop(ctx, a.loop);
    const double baseRefine = a.refineCost >= 0 ? a.refineCost : defaultRefineCost(ctx);
    const uint32_t baseExpand = a.expand >= 0 ? uint32_t(a.expand) : defaultExpandLayers(ctx);
    TraceOptions shapeBase;
    a.shape.apply(ctx, shapeBase);
    std::printf("base: mailbox %u, eager cells %s, empty radii %s, loop %s, %s shear, refine cost %.2g, K %u, expansion %u, %s\n",
                baseMailbox, baseEager ? "on" : "off", baseRadii ? "on" : "off", baseLoop == 2 ? "lean" : baseLoop == 1 ? "flat" : "nested",
                a.fusedShear ? "fused" : "precise", baseRefine, a.maxPerVoxel,
                baseExpand, a.shape.describe(shapeBase).c_str());
    const double lambda = a.lambda > 0 ? a.lambda : defaultLambda(ctx);
    nlohmann::json results = nlohmann::json::array();
    std::printf("\n| scene | view | res | tris | variant | build ms | frame ms | Mrays/s (pixels) | total Mrays/s |\n");
    std::printf("|---|---|---|---:|---|---:|---:|---:|---:|\n");
    for (const BenchCase& c : suite(a.suite)) {
        if (!a.only.empty() && c.scene.find(a.only) == std::string::npos) continue;
        if (!a.view.empty() && c.view != a.view) continue;
        if (!a.res.empty() && a.res != std::to_string(c.w) + "x" + std::to_string(c.h)) continue;
        std::string path = c.scene;
        if (c.asset) {
            path = a.assets + "/" + c.scene;
            if (!std::filesystem::exists(path)) {
                std::printf("| %s | %s | skipped: %s not found (pass --assets DIR) |\n", c.scene.c_str(),
                            c.view.c_str(), path.c_str());
                continue;
            }
        }
        const Scene scene = loadScene(path);
        Camera cam = Camera::defaultFor(scene.worldBounds(), c.w, c.h, c.fov);
        if (c.eyeTarget) {
            cam.eye = c.eyeTarget->first;
            cam.target = c.eyeTarget->second;
        }
        GridBuildOptions go;
        go.lambda = lambda;
        const UniformGrid exact = buildUniformGrid(scene, go);
        go.exactInsertion = false;
        std::unique_ptr<UniformGrid> bbox;
        std::unique_ptr<AdaptiveGrid> adaptive, adaptiveFlip;
        std::unique_ptr<Renderer> rAdaptiveFlip;
        std::unique_ptr<Renderer> rExact = std::make_unique<Renderer>(ctx, scene, exact), rBbox, rAdaptive, rLambda;
        std::unique_ptr<UniformGrid> lambdaGrid;
        for (const Variant& v : variants()) {
            if (!a.variants && v.name != "default" && v.name != "primary-default") continue;
            if ((a.grid == "uniform" && v.adaptive) || (a.grid == "adaptive" && !v.adaptive)) continue;
            if (!a.variantList.empty() && ("," + a.variantList + ",").find("," + v.name + ",") == std::string::npos)
                continue;
            if (!v.exact && !bbox) {
                bbox = std::make_unique<UniformGrid>(buildUniformGrid(scene, go));
                rBbox = std::make_unique<Renderer>(ctx, scene, *bbox);
            }
            auto buildAdaptive = [&](double refineCost) {
                AdaptiveBuildOptions ao;
                ao.maxMapSubVoxels = kMapSubVoxels;
                ao.refineStepCost = refineCost;
                ao.maxPerVoxel = a.maxPerVoxel;
                ao.expandLayers = baseExpand;
                return std::make_unique<AdaptiveGrid>(buildAdaptiveGrid(scene, ao));
            };
            if (v.adaptive && v.refineFlip && !adaptiveFlip) {
                const double flipped = baseRefine > 0 ? 0.0 : kRefineCost;
                adaptiveFlip = buildAdaptive(flipped);
                rAdaptiveFlip = std::make_unique<Renderer>(ctx, scene, *adaptiveFlip);
                std::printf("| %s | %s | adaptive grid, refine cost %.2g: %u voxels, build %.1f ms |\n", c.scene.c_str(),
                            c.view.c_str(), flipped, adaptiveFlip->stats.voxels, adaptiveFlip->stats.buildMs);
            }
            if (v.adaptive && !adaptive) {
                adaptive = buildAdaptive(baseRefine);
                rAdaptive = std::make_unique<Renderer>(ctx, scene, *adaptive);
                std::printf("| %s | %s | adaptive grid: %u voxels, %.1f MiB (tree %.2f, map %.2f), max %u per voxel, "
                            "build %.1f ms; uniform %ux%ux%u, %.1f MiB, max %u per cell |\n",
                            c.scene.c_str(), c.view.c_str(), adaptive->stats.voxels,
                            (adaptive->stats.bytesVoxels + adaptive->stats.bytesRefs + adaptive->stats.bytesTree) / 1048576.0,
                            adaptive->stats.bytesTree / 1048576.0, adaptive->stats.bytesMap / 1048576.0,
                            adaptive->stats.maxPerVoxel, adaptive->stats.buildMs, exact.res.x, exact.res.y, exact.res.z,
                            exact.stats.bytes / 1048576.0, exact.stats.maxPerCell);
            }
            if (v.lambda > 0) {
                GridBuildOptions lo;
                lo.lambda = v.lambda;
                rLambda.reset();
                lambdaGrid = std::make_unique<UniformGrid>(buildUniformGrid(scene, lo));
                rLambda = std::make_unique<Renderer>(ctx, scene, *lambdaGrid);
            }
            Renderer& r = v.lambda > 0 ? *rLambda : v.adaptive ? (v.refineFlip ? *rAdaptiveFlip : *rAdaptive) : v.exact ? *rExact : *rBbox;
            const UniformGrid* ug = v.lambda > 0 ? lambdaGrid.get() : v.exact ? &exact : bbox.get();
            const AdaptiveGrid* ag = v.refineFlip ? adaptiveFlip.get() : adaptive.get();
            const double buildMs = v.adaptive ? ag->stats.buildMs : ug->stats.buildMs;
            const uint64_t gridBytes = v.adaptive ? ag->stats.bytesVoxels + ag->stats.bytesRefs +
                                                        ((v.treeLookup || !ag->hasMap()) ? ag->stats.bytesTree : ag->stats.bytesMap)
                                                  : ug->stats.bytes;
            TraceOptions o;
            o.width = c.w;
            o.height = c.h;
            o.shadows = v.shadows;
            const bool persistentDefault = defaultPersistent(ctx, v.shadows, v.adaptive);
            o.persistent = v.persistent == -1 ? persistentDefault : v.persistent == 2 ? !persistentDefault : v.persistent == 1;
            o.sharedCache = v.shared == -1 ? sharedDefault : v.shared == 2 ? !sharedDefault : v.shared == 1;
            o.blockSkip = v.blockSkip ? 1 : 0;
            o.refsPerIter = v.refsPerIter;
            o.macroShift = v.macroShift;
            o.inlineTriangles = v.inlineTris;
            o.flatLoop = v.flatLoop == -1 ? baseLoop : v.flatLoop;
            o.treeLookup = v.treeLookup;
            o.mailbox = v.mailbox >= 0 ? uint32_t(v.mailbox) : baseMailbox;
            o.eagerCells = v.eager == 2 ? !baseEager : baseEager;
            o.preciseShear = v.fusedShear == -1 ? !a.fusedShear : v.fusedShear == 0;
            o.emptyRadii = v.radii == 2 ? !baseRadii : baseRadii;
            a.shape.apply(ctx, o);
            o.baseline = v.baseline;
            o.baselineWoop = v.baselineWoop;
            FrameTimes t;
            gpu::TraceCounters k{};
            try {
                r.setOptions(o);
                t = timeFrames(r, cam, a.frames);
                // Ray count from one counting frame (not timed).
                TraceOptions counted = r.options();
                counted.countStats = true;
                r.setOptions(counted);
                r.render(cam);
                k = r.readCounters();
            } catch (const Error& e) {
                std::printf("| %s | %s | %ux%u | %zu | %s | failed: %s |\n", c.scene.c_str(), c.view.c_str(), c.w, c.h,
                            scene.triangles.size(), v.name.c_str(), e.what());
                results.push_back({{"device", ctx.deviceName()}, {"driver", ctx.driver()}, {"scene", c.scene}, {"view", c.view}, {"width", c.w},
                                   {"height", c.h}, {"variant", v.name}, {"error", e.what()}});
                continue;
            }
            const double pixMrays = double(c.w) * c.h / (t.median * 1e3);
            const double totalMrays = double(k.rays) / (t.median * 1e3);
            std::printf("| %s | %s | %ux%u | %zu | %s (%s%s) | %.1f | %.3f | %.1f | %.1f |\n", c.scene.c_str(),
                        c.view.c_str(), c.w, c.h, scene.triangles.size(), v.name.c_str(),
                        r.options().persistent ? "persistent" : "tile", o.sharedCache ? ", shared" : "", buildMs, t.median, pixMrays, totalMrays);
            std::fflush(stdout);
            results.push_back({{"device", ctx.deviceName()}, {"driver", ctx.driver()}, {"scene", c.scene}, {"view", c.view},
                               {"width", c.w}, {"height", c.h}, {"fov", c.fov}, {"tris", scene.triangles.size()},
                               {"variant", v.name}, {"shadows", o.shadows}, {"persistent", o.persistent},
                               {"shared_cache", o.sharedCache}, {"exact_insertion", v.exact},
                               {"grid", v.adaptive ? "adaptive" : "uniform"}, {"block_skip", v.blockSkip},
                               {"tree_lookup", v.treeLookup}, {"persistent_actual", r.options().persistent},
                               {"groups", std::to_string(r.groupsX()) + "x" + std::to_string(r.groupsY())},
                               {"lambda", v.lambda > 0 ? v.lambda : lambda}, {"refs_per_iter", v.refsPerIter},
                               {"macro_shift", v.macroShift}, {"inline_triangles", v.inlineTris}, {"flat_loop", o.flatLoop == 1},
                               {"mailbox", o.mailbox}, {"eager_cells", o.eagerCells}, {"precise_shear", o.preciseShear},
                               {"empty_radii", r.emptyRadiiInUse()}, {"late_bary", o.lateBary},
                               {"voxel_links", o.voxelLinks}, {"baseline", o.baseline}, {"baseline_woop", o.baselineWoop},
                               {"max_per_voxel", a.maxPerVoxel}, {"expand", baseExpand}, {"grid_bytes", gridBytes}, {"build_ms", buildMs},
                               {"frame_ms_median", t.median}, {"frame_ms", t.ms}, {"mrays_pixels", pixMrays},
                               {"rays", k.rays}, {"primary_hits", k.hits}, {"mrays_total", totalMrays},
                               {"cells_per_ray", double(k.cellsVisited) / std::max(1u, k.rays)},
                               {"tris_per_ray", double(k.trisTested) / std::max(1u, k.rays)},
                               {"pipeline_stats", r.pipelineStats()}});
        }
    }
    if (!a.json.empty()) {
        const std::string text = results.dump(1) + "\n";
        writeFileAtomic(a.json, text.data(), text.size());
        std::printf("\nwrote %s\n", a.json.c_str());
    }
    std::printf("device=%s driver=%s suite=%s cases=%zu\n", noSpaces(ctx.deviceName()).c_str(),
                noSpaces(ctx.driver()).c_str(), a.suite.c_str(), results.size());
    return 0;
}

}  // namespace gt::app
