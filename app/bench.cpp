// `gridtrace bench`: a benchmark matrix measured with GPU timestamps. Each case (scene, camera,
// resolution; assets/bench/cases.json) runs the device's default configuration and variants that
// switch one mechanism against it, the paper's configuration ("method") and the floor tracer
// ("baseline"), so what each costs or saves is measured on the device at hand. Results go to
// stdout as a table and to a JSON file.
#include "bench.h"

#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_cases.json.h"
#include "cli_util.h"
#include "render/fit_check.h"
#include "scene_args.h"
#include "timing.h"
#include "util/error.h"
#include "util/io.h"

namespace gt::app {

void addBenchFlags(CLI::App* app, BenchArgs& a) {
    app->add_option("--suite", a.suite,
                    "lavapipe (512x512 cases) | gpu (adds 1920x1080 and 4K cases) | effects (one scene with the "
                    "effects added one at a time, and unused effects compiled in or out; --res, --frames apply)")
        ->check(CLI::IsMember({"lavapipe", "gpu", "effects"}))
        ->capture_default_str();
    app->add_option("--effects-scene", a.effectsScene, "--suite effects: the scene the effects are added to")
        ->capture_default_str();
    app->add_option("--plain-scene", a.plainScene,
                    "--suite effects: a scene calling for no effect but shadows, to render with unused effects compiled in")
        ->capture_default_str();
    app->add_option("--cases", a.cases, "cases file (default: the built-in assets/bench/cases.json)");
    app->add_option("--assets", a.assets, "folder with bunny.obj, sponza_dabrovic.obj, ... (cases skip without it)")
        ->capture_default_str();
    app->add_option("--json", a.json, "write results as JSON");
    app->add_option("--variants", a.variantList, "comma-separated variants to run (default: all), e.g. default,primary-default");
    app->add_option("--only", a.only, "run only cases whose scene name contains this");
    app->add_option("--view", a.view, "run only cases with this view label (e.g. hagrid, inside, +z)");
    app->add_option("--res", a.res, "run only cases of this image size WxH");
    app->add_option("--frames", a.frames, "timed frames per run (median)")->check(CLI::Range(1, 10000))->capture_default_str();
    app->add_option("--device", a.device, "Vulkan device: index or name substring");
    app->add_flag("--no-variants", a.noVariants, "only the default configuration (primary and primary+shadow)");
    app->add_flag("--trace-only", a.traceOnly,
                  "time each variant a second time trace-only (camera rays to their nearest hit, t and triangle out, "
                  "no shading, no shadow rays) and report it beside the shaded figure");
    app->add_option("--lambda", a.build.lambda, "base configuration: uniform grid density (default: the device's)")
        ->check(numberIn(0.0, 1000.0, true, false));
    app->add_option("--expand", a.build.expand, "base configuration: adaptive voxel expansion rounds (0 = off)")
        ->check(CLI::Range(0, 1000));
    app->add_option("--max-per-voxel", a.build.maxPerVoxel, "base configuration: adaptive grid K")->check(CLI::Range(1, 100000));
    app->add_option("--refine-cost", a.build.refineCost, "base configuration: adaptive refinement below K (0 = off)")
        ->check(numberIn(0.0, 1000.0, false, false));
    app->add_option("--merge-cost", a.build.mergeCost,
                    "base configuration: adaptive voxel merging, a step priced as C triangle tests (0 = off)")
        ->check(numberIn(0.0, 1000.0, false, false));
    app->add_option("--lattice-fineness", a.build.latticeFineness,
                    "base configuration: adaptive sub-voxels across a small triangle (default 0.5)")
        ->check(numberIn(0.0, 64.0, true, false));
}

namespace {

struct BenchCase {
    std::string scene;  // procedural name or asset file name (under --assets)
    std::string view;   // label
    bool asset = false;
    uint32_t w = 512, h = 512;
    double fov = 45.0;
    std::optional<std::pair<glm::dvec3, glm::dvec3>> eyeTarget;  // default camera when empty
};

std::vector<BenchCase> loadCases(const BenchArgs& a) {
    const std::string name = a.cases.empty() ? "assets/bench/cases.json (built in)" : a.cases;
    nlohmann::json j;
    try {
        if (a.cases.empty()) {
            j = nlohmann::json::parse(kEmbeddedText);
        } else {
            std::ifstream in(a.cases);
            if (!in) throw Error(a.cases + ": cannot be read");
            j = nlohmann::json::parse(in);
        }
        std::vector<BenchCase> out;
        for (const nlohmann::json& c : j.at("cases")) {
            const std::vector<std::string> suites = c.at("suites");
            if (std::find(suites.begin(), suites.end(), a.suite) == suites.end()) continue;
            BenchCase b;
            b.scene = c.at("scene");
            b.view = c.at("view");
            b.asset = c.value("asset", false);
            b.fov = c.value("fov", 45.0);
            if (c.contains("res")) b.w = c["res"].at(0), b.h = c["res"].at(1);
            if (c.contains("eye")) {
                const std::vector<double> e = c.at("eye"), t = c.at("target");
                b.eyeTarget = {{e.at(0), e.at(1), e.at(2)}, {t.at(0), t.at(1), t.at(2)}};
            }
            out.push_back(b);
        }
        return out;
    } catch (const nlohmann::json::exception& e) {
        throw Error(name + ": " + e.what());
    }
}

// One configuration of a case: the default grid (what `render` builds) or a named one, with
// trace options derived from the device's defaults by `change`.
struct Variant {
    std::string name;
    enum class Grid { Default, Uniform, Adaptive } grid = Grid::Default;
    bool shadows = true;
    bool bbox = false;       // uniform grid by bounding boxes
    bool refineFlip = false; // adaptive refinement below K the other way than the default
    bool mergeFlip = false;  // adaptive voxel merging the other way than the base configuration
    double lambda = 0;       // uniform grid density; 0 = the base configuration's
    bool method = false;     // the paper's configuration (methodTraceOptions)
    std::function<void(TraceOptions&)> change = [](TraceOptions&) {};
};

std::vector<Variant> variants() {
    std::vector<Variant> v;
    using G = Variant::Grid;
    for (bool shadows : {true, false}) {
        const std::string p = shadows ? "" : "primary-";
        auto add = [&](const std::string& name, G grid, auto&& setup) {
            Variant x;
            x.name = p + name;
            x.grid = grid;
            x.shadows = shadows;
            setup(x);
            v.push_back(x);
        };
        add("default", G::Default, [](Variant&) {});
        add("uniform", G::Uniform, [](Variant&) {});
        add("adaptive", G::Adaptive, [](Variant&) {});
        add("method-uniform", G::Uniform, [](Variant& x) { x.method = true; });
        add("method-adaptive", G::Adaptive, [](Variant& x) { x.method = true; });
        add("schedule-flip", G::Default, [](Variant& x) { x.change = [](TraceOptions& o) { o.persistent = !o.persistent; }; });
        add("shared-flip", G::Default, [](Variant& x) { x.change = [](TraceOptions& o) { o.sharedCache = !o.sharedCache; }; });
        add("inline-flip", G::Default, [](Variant& x) { x.change = [](TraceOptions& o) { o.inlineTriangles = !o.inlineTriangles; }; });
        add("texel-flip", G::Default, [](Variant& x) { x.change = [](TraceOptions& o) { o.texelLoads = !o.texelLoads; }; });
        add("uniform-bbox", G::Uniform, [](Variant& x) { x.bbox = true; });
        add("uniform-radii-flip", G::Uniform, [](Variant& x) { x.change = [](TraceOptions& o) { o.emptyRadii = !o.emptyRadii; }; });
        add("adaptive-tree", G::Adaptive, [](Variant& x) { x.change = [](TraceOptions& o) { o.treeLookup = true; }; });
        add("adaptive-refine-flip", G::Adaptive, [](Variant& x) { x.refineFlip = true; });
        add("adaptive-merge-flip", G::Adaptive, [](Variant& x) { x.mergeFlip = true; });
        // The floor tracer: a straightforward GLSL uniform-grid tracer (one workgroup per tile, no
        // shared memory, bounding-box insertion, Moller-Trumbore, one point light and, with
        // shadows, one hard shadow ray), on the same device, at the three densities.
        auto floor = [](bool woop) {
            return [woop](Variant& x) {
                x.bbox = true;
                x.change = [woop](TraceOptions& o) {
                    o.baseline = true;
                    o.baselineWoop = woop;
                    o.inlineTriangles = false;
                };
            };
        };
        add("baseline", G::Uniform, floor(false));
        for (double l : {4.0, 8.0, 16.0})
            add("baseline-lambda" + std::to_string(int(l)), G::Uniform, [&](Variant& x) { floor(false)(x); x.lambda = l; });
        if (!shadows) {
            // Trace-only: the camera ray to its nearest hit, no shading (what hagrid's kernel and a
            // ray-tracing pipeline's closest-hit trace time).
            add("trace-only", G::Default, [](Variant& x) { x.change = [](TraceOptions& o) { o.traceOnly = true; }; });
            add("adaptive-trace-only", G::Adaptive, [](Variant& x) { x.change = [](TraceOptions& o) { o.traceOnly = true; }; });
            add("trace-only-texel-flip", G::Default, [](Variant& x) {
                x.change = [](TraceOptions& o) {
                    o.traceOnly = true;
                    o.texelLoads = !o.texelLoads;
                };
            });
            // The floor tracer with the watertight test prices exactness.
            add("baseline-woop", G::Uniform, floor(true));
        }
        // The uniform walk at the floor's densities (where one lambda does not fit all scenes).
        for (double l : {4.0, 8.0, 16.0}) add("uniform-lambda" + std::to_string(int(l)), G::Uniform, [&](Variant& x) { x.lambda = l; });
    }
    return v;
}

// The grids of one case, built on first use and kept for the variants that share them.
class CaseGrids {
public:
    CaseGrids(const vk::Context& ctx, const Scene& scene, const TraceConfig& base) : ctx_(ctx), scene_(scene), base_(base) {}

    struct Built {
        Renderer* renderer;
        double buildMs;
        uint64_t bytes;
        GridKind kind;
    };
    Built get(const Variant& v) {
        const GridKind kind = v.grid == Variant::Grid::Default ? base_.grid
                              : v.grid == Variant::Grid::Adaptive ? GridKind::Adaptive
                                                                  : GridKind::Uniform;
        if (kind == GridKind::Adaptive) {
            AdaptiveBuildOptions ao = base_.adaptive;
            if (v.refineFlip) ao.refineStepCost = ao.refineStepCost > 0 ? 0.0 : defaultAdaptiveBuild(ctx_).refineStepCost;
            if (v.mergeFlip) ao.mergeStepCost = ao.mergeStepCost > 0 ? 0.0 : kMergeStepCost;
            const std::string key = "adaptive:" + std::to_string(ao.refineStepCost) + ":" + std::to_string(ao.mergeStepCost);
            Entry& e = entries_[key];
            if (!e.renderer) {
                checkSceneFits(ctx_, scene_, kind, base_.uniform, ao);
                e.adaptive = std::make_unique<AdaptiveGrid>(buildAdaptiveGrid(scene_, ao));
                checkBuffersFit(ctx_, scene_.name, gridBuffers(scene_, *e.adaptive), "");
                e.renderer = std::make_unique<Renderer>(ctx_, scene_, *e.adaptive);
                const AdaptiveStats& s = e.adaptive->stats;
                e.buildMs = s.buildMs;
                e.bytes = s.bytesVoxels + s.bytesRefs + s.bytesTree + s.bytesMap;
            }
            return {e.renderer.get(), e.buildMs, e.bytes, kind};
        }
        GridBuildOptions go = base_.uniform;
        if (v.lambda > 0) go.lambda = v.lambda;
        go.exactInsertion = !v.bbox;
        const std::string key = "uniform:" + std::to_string(go.lambda) + (go.exactInsertion ? ":exact" : ":bbox");
        Entry& e = entries_[key];
        if (!e.renderer) {
            checkSceneFits(ctx_, scene_, kind, go, base_.adaptive);
            e.uniform = std::make_unique<UniformGrid>(buildUniformGrid(scene_, go));
            checkBuffersFit(ctx_, scene_.name, gridBuffers(scene_, *e.uniform), "");
            e.renderer = std::make_unique<Renderer>(ctx_, scene_, *e.uniform);
            e.buildMs = e.uniform->stats.buildMs;
            e.bytes = e.uniform->stats.bytes;
        }
        return {e.renderer.get(), e.buildMs, e.bytes, kind};
    }

private:
    struct Entry {
        std::unique_ptr<UniformGrid> uniform;
        std::unique_ptr<AdaptiveGrid> adaptive;
        std::unique_ptr<Renderer> renderer;
        double buildMs = 0;
        uint64_t bytes = 0;
    };
    const vk::Context& ctx_;
    const Scene& scene_;
    TraceConfig base_;
    std::map<std::string, Entry> entries_;
};

bool selected(const BenchArgs& a, const Variant& v) {
    if (a.noVariants) return v.name == "default" || v.name == "primary-default";
    return a.variantList.empty() || ("," + a.variantList + ",").find("," + v.name + ",") != std::string::npos;
}

// What the renderer's frame binds, per structure, and the total.
nlohmann::json boundBytesJson(const Renderer& r) {
    nlohmann::json j = nlohmann::json::object();
    uint64_t total = 0;
    for (const auto& [name, bytes] : r.boundBytes()) {
        j[name] = bytes;
        total += bytes;
    }
    j["total"] = total;
    return j;
}

// The same configuration timed trace-only (camera rays, t and triangle out), then set back.
nlohmann::json timeTraceOnly(Renderer& r, const Camera& cam, const BenchCase& c, int frames) {
    const TraceOptions shaded = r.options();
    TraceOptions o = shaded;
    o.traceOnly = true;
    r.setOptions(o);
    const FrameTimes t = timeFrames(r, cam, frames);
    r.setOptions(shaded);
    return {{"frame_ms_median", t.median}, {"cpu_ms_median", t.cpuMedian},
            {"mrays_pixels", double(c.w) * c.h / (t.median * 1e3)}};
}

// Runs one variant of one case: timed frames, then one counting frame (not timed).
nlohmann::json runVariant(const vk::Context& ctx, const BenchCase& c, const Scene& scene, const Camera& cam,
                          CaseGrids& grids, const Variant& v, int frames, bool traceOnly) {
    nlohmann::json row = {{"device", ctx.deviceName()}, {"driver", ctx.driver()}, {"scene", c.scene}, {"view", c.view},
                          {"width", c.w}, {"height", c.h}, {"fov", c.fov}, {"tris", scene.triangles.size()},
                          {"variant", v.name}};
    try {
        const CaseGrids::Built b = grids.get(v);
        TraceOptions o = v.method ? methodTraceOptions(ctx, b.kind, v.shadows) : defaultTraceOptions(ctx, b.kind, v.shadows);
        o.width = c.w;
        o.height = c.h;
        v.change(o);
        Renderer& r = *b.renderer;
        r.setOptions(o);
        const FrameTimes t = timeFrames(r, cam, frames);
        const TraceOptions used = r.options();
        const nlohmann::json bound = boundBytesJson(r);
        const bool alsoTraceOnly = traceOnly && !used.traceOnly && !used.baseline;
        const nlohmann::json traced = alsoTraceOnly ? timeTraceOnly(r, cam, c, frames) : nlohmann::json();
        TraceOptions counted = used;
        counted.countStats = true;
        r.setOptions(counted);
        r.render(cam);
        const gpu::TraceCounters k = r.readCounters();
        const double pixMrays = double(c.w) * c.h / (t.median * 1e3);
        const double totalMrays = double(k.rays) / (t.median * 1e3);
        std::printf("| %s | %s | %ux%u | %zu | %s (%s, %s%s%s) | %.1f | %.3f | %.3f | %.1f | %.1f |\n", c.scene.c_str(),
                    c.view.c_str(), c.w, c.h, scene.triangles.size(), v.name.c_str(), gridKindName(b.kind),
                    used.persistent ? "persistent" : "tile", r.scheduleFellBack() ? " (fallback)" : "",
                    r.sharedCacheInUse() ? ", shared" : "", b.buildMs, t.median, t.cpuMedian, pixMrays, totalMrays);
        if (alsoTraceOnly)
            std::printf("| %s | %s | %ux%u | %zu | %s, trace-only | | %.3f | %.3f | %.1f | %.1f |\n", c.scene.c_str(),
                        c.view.c_str(), c.w, c.h, scene.triangles.size(), v.name.c_str(), traced["frame_ms_median"].get<double>(),
                        traced["cpu_ms_median"].get<double>(), traced["mrays_pixels"].get<double>(),
                        traced["mrays_pixels"].get<double>());
        std::fflush(stdout);
        row.update({{"grid", gridKindName(b.kind)}, {"shadows", used.shadows}, {"persistent", o.persistent},
                    {"persistent_actual", used.persistent}, {"schedule_fell_back", r.scheduleFellBack()},
                    {"shared_cache", r.sharedCacheInUse()}, {"tree_lookup", used.treeLookup},
                    {"empty_radii", r.emptyRadiiInUse()}, {"inline_triangles", used.inlineTriangles},
                    {"texel_loads", r.texelLoadsInUse()}, {"texel_loads_fell_back", r.texelLoadsFellBack()},
                    {"baseline", used.baseline}, {"baseline_woop", used.baselineWoop},
                    {"groups", std::to_string(r.groupsX()) + "x" + std::to_string(r.groupsY())},
                    {"grid_bytes", b.bytes}, {"build_ms", b.buildMs}, {"frame_ms_median", t.median},
                    {"frame_ms_p95", t.p95}, {"frame_ms", t.ms}, {"cpu_ms_median", t.cpuMedian}, {"mrays_pixels", pixMrays}, {"rays", k.rays},
                    {"primary_hits", k.hits}, {"mrays_total", totalMrays},
                    {"cells_per_ray", double(k.cellsVisited) / std::max(1u, k.rays)},
                    {"tris_per_ray", double(k.trisTested) / std::max(1u, k.rays)}, {"pipeline_stats", r.pipelineStats()},
                    {"trace_only", used.traceOnly}, {"bound_bytes", bound}});
        if (alsoTraceOnly) row["trace_only_timing"] = traced;
    } catch (const Error& e) {
        std::printf("| %s | %s | %ux%u | %zu | %s | failed: %s |\n", c.scene.c_str(), c.view.c_str(), c.w, c.h,
                    scene.triangles.size(), v.name.c_str(), e.what());
        row["error"] = e.what();
    }
    return row;
}

}  // namespace

int runBench(const BenchArgs& a) {
    if (a.suite == "effects") return runEffectsBench(a);
    const std::vector<BenchCase> cases = loadCases(a);
    vk::ContextOptions co;
    co.device = a.device;
    vk::Context ctx(co);
    nlohmann::json results = nlohmann::json::array();
    std::printf("| scene | view | res | tris | variant | build ms | frame ms | CPU ms | Mrays/s (pixels) | total Mrays/s |\n");
    std::printf("|---|---|---|---:|---|---:|---:|---:|---:|---:|\n");
    for (const BenchCase& c : cases) {
        if (!a.only.empty() && c.scene.find(a.only) == std::string::npos) continue;
        if (!a.view.empty() && c.view != a.view) continue;
        if (!a.res.empty() && a.res != std::to_string(c.w) + "x" + std::to_string(c.h)) continue;
        const std::string path = c.asset ? a.assets + "/" + c.scene : c.scene;
        if (c.asset && !std::filesystem::exists(path)) {
            std::printf("| %s | %s | skipped: %s not found (pass --assets DIR) |\n", c.scene.c_str(), c.view.c_str(),
                        path.c_str());
            continue;
        }
        const Scene scene = loadScene(path);
        Camera cam = Camera::defaultFor(scene.worldBounds(), c.w, c.h, c.fov);
        if (c.eyeTarget) {
            cam.eye = c.eyeTarget->first;
            cam.target = c.eyeTarget->second;
        }
        const TraceConfig base = resolveConfig(a.build, ctx, scene, c.w, c.h);
        std::printf("| %s | %s | base: %s; default grid %s |\n", c.scene.c_str(), c.view.c_str(), base.describeGrid().c_str(),
                    gridKindName(base.grid));
        CaseGrids grids(ctx, scene, base);
        for (const Variant& v : variants())
            if (selected(a, v)) results.push_back(runVariant(ctx, c, scene, cam, grids, v, a.frames, a.traceOnly));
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
