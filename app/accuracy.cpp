// `gridtrace accuracy`: each knob that trades accuracy for time, swept over its values. For every
// point and case: GPU frame times (timeFrames: warm-up, then timed frames; the options as the
// renderer runs them, no hit dumps), then one untimed frame whose hits or colours are measured
// against the double-precision reference (engine/reference; metrics in accuracy_metrics.h). A
// point's time is the sum over the knob's cases of each case's median (p95: the sum of the
// p95s); its error is the sum of the case errors.
#include "accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "accuracy_cases.h"
#include "accuracy_figures.h"
#include "accuracy_metrics.h"
#include "accuracy_plot.py.h"
#include "cli_util.h"
#include "accel/uniform_grid_dda.h"
#include "render/device_policy.h"
#include "scene/effects.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "timing.h"
#include "util/error.h"
#include "util/io.h"

namespace gt::app {

using nlohmann::json;
using acc::View;

void addAccuracyFlags(CLI::App* app, AccuracyArgs& a) {
    app->add_option("--suite", a.suite,
                    "quick (a few minutes on lavapipe) | full (more scenes, cameras and values, e.g. for a GPU)")
        ->check(CLI::IsMember({"quick", "full", "tiny"}))
        ->capture_default_str();
    app->add_option("--out", a.out, "output folder: accuracy.json, accuracy.md, *.png (created if missing)")->required();
    app->add_option("--device", a.device, "Vulkan device: index or name substring");
    app->add_option("--knobs", a.knobs, "comma-separated knobs to sweep (default: all of the suite's)");
    app->add_flag("--validation", a.validation, "enable Vulkan validation layers (errors fail the run)");
    app->add_flag("--no-plots", a.noPlots, "write JSON and Markdown only");
}

namespace {

// ---------------------------------------------------------------------------------------------
// Suites.
struct Suite {
    std::string name;
    int frames = 5;
    uint32_t closedSize = 129;    // closed-mesh views (odd: the centre pixel aims at the vertex)
    bool allViews = false;        // every closed-mesh / axis view of the stability suite
    uint32_t sceneSize = 129;     // ordinary scenes compared with the brute force
    std::vector<std::string> refScenes{"cornell:point", "sphereflake:1"};
    uint32_t traversalSize = 65;
    uint32_t shadowW = 96, shadowH = 72;
    std::vector<acc::Placement> placements;
    bool shadowCornell = true;
    std::vector<std::string> offsets;       // "robust", "none", "fixed:EPS"
    std::vector<std::pair<double, double>> adaptiveEnlargement;  // relative, ulps
    int flakeDepth = 2;
    std::vector<int> flakeDetails;          // the largest is the reference
    uint32_t flakeSize = 256;
    std::vector<std::string> speedScenes{"sphereflake"};
    uint32_t speedSize = 256;
    std::vector<double> lambdas{2, 4, 8, 16};
    std::vector<uint32_t> ks{3, 4, 6, 8, 12};
    std::vector<uint32_t> expands{0, 4, 16, 32};
    std::vector<double> latticeLambdas{2, 4, 8, 16};
    // Sampling knobs: values swept, the converged reference's value, the image size.
    std::vector<uint32_t> spps{1, 2, 4, 8}, lightSamples{1, 4, 16, 64}, depths{0, 1, 2, 3, 5, 8};
    uint32_t sppReference = 32, lightReference = 256, depthReference = 16;
    uint32_t samplingSize = 128;
    std::vector<std::string> knobs;
};

Suite makeSuite(const std::string& name) {
    Suite s;
    s.name = name;
    const std::vector<acc::Placement> four = {{"scale 1e-4", 1e-4, {0, 0, 0}},
                                              {"scale 1", 1.0, {0, 0, 0}},
                                              {"scale 1e4", 1e4, {0, 0, 0}},
                                              {"translated 1e5", 1.0, {1e5, 1e5, 1e5}}};
    s.placements = four;
    s.placements.push_back({"tilted, scale 1", 1.0, {0, 0, 0}, true});
    s.placements.push_back({"tilted, scale 1e4", 1e4, {0, 0, 0}, true});
    s.placements.push_back({"tilted, translated 1e5", 1.0, {1e5, 1e5, 1e5}, true});
    s.offsets = {"robust", "fixed:1e-2", "fixed:1e-3", "fixed:1e-4", "fixed:1e-5", "fixed:1e-6", "none"};
    s.adaptiveEnlargement = {{1e-4, 4.0}, {1e-4, 0.0}, {0.0, 4.0}, {0.0, 0.0}};
    s.flakeDetails = {1, 2, 3, 4, 5};
    s.speedScenes = {"sphereflake", "random"};  // random: evenly filled, where the lattice density matters
    s.knobs = {"triangle-test", "enlargement-uniform", "enlargement-adaptive", "shadow-offset", "sphereflake-detail",
               "spp", "light-samples", "max-depth", "lambda", "max-per-voxel", "expand", "lattice-lambda", "schedule",
               "shared-cache"};
    if (name == "tiny") {
        s.frames = 2;
        s.closedSize = 64;
        s.refScenes = {};
        s.speedScenes = {"random:2000"};
        s.shadowW = s.shadowH = 64;
        s.placements = {four[1], four[2]};
        s.shadowCornell = false;
        s.offsets = {"robust", "none"};
        s.speedScenes = {"sphereflake", "random"};  // random: evenly filled, where the lattice density matters
    s.knobs = {"triangle-test", "shadow-offset"};
    } else if (name == "full") {
        s.frames = 9;
        s.closedSize = 257;
        s.allViews = true;
        s.sceneSize = 257;
        s.refScenes = {"cornell:point", "sphereflake:1", "random:2000", "teapot-stadium:2000"};
        s.traversalSize = 129;
        s.shadowW = 192;
        s.shadowH = 144;
        s.placements = {{"scale 1e-4", 1e-4, {0, 0, 0}}, {"scale 1e-2", 1e-2, {0, 0, 0}}, {"scale 1", 1.0, {0, 0, 0}},
                        {"scale 1e2", 1e2, {0, 0, 0}},   {"scale 1e4", 1e4, {0, 0, 0}},   {"scale 1e5", 1e5, {0, 0, 0}},
                        {"translated 1e5", 1.0, {1e5, 1e5, 1e5}}};
        for (const acc::Placement& p : std::vector<acc::Placement>(s.placements)) {
            acc::Placement t = p;
            t.name = "tilted, " + p.name;
            t.tilted = true;
            s.placements.push_back(t);
        }
        s.offsets = {"robust", "fixed:1e-2", "fixed:1e-3", "fixed:1e-4", "fixed:1e-5", "fixed:1e-6", "fixed:1e-7", "none"};
        s.adaptiveEnlargement = {{1e-3, 4.0}, {1e-4, 4.0}, {1e-4, 0.0}, {1e-6, 0.0}, {0.0, 4.0}, {0.0, 1.0}, {0.0, 0.0}};
        s.flakeDepth = 3;
        s.flakeDetails = {1, 2, 3, 4, 5, 6};
        s.flakeSize = 512;
        s.speedScenes = {"sphereflake", "teapot-stadium", "random", "cornell:point"};
        s.speedSize = 512;
        s.lambdas = {1, 2, 4, 8, 16, 32};
        s.ks = {2, 3, 4, 6, 8, 12, 16};
        s.expands = {0, 2, 4, 8, 16, 32, 64};
        s.latticeLambdas = {1, 2, 4, 8, 16, 32};
        s.spps = {1, 2, 4, 8, 16, 32};
        s.lightSamples = {1, 2, 4, 9, 16, 36, 64};
        s.sppReference = 128;
        s.lightReference = 1024;
        s.samplingSize = 256;
    }
    return s;
}

std::string fmtNum(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// ---------------------------------------------------------------------------------------------
// A built grid and its renderer.
struct Built {
    std::unique_ptr<UniformGrid> ug;
    std::unique_ptr<AdaptiveGrid> ag;
    std::unique_ptr<Renderer> r;
    uint64_t bytes = 0;
    double buildMs = 0;
};

Built buildGrid(const vk::Context& ctx, const Scene& s, GridKind kind, const GridBuildOptions& uo,
                const AdaptiveBuildOptions& ao) {
    Built b;
    if (kind == GridKind::Adaptive) {
        b.ag = std::make_unique<AdaptiveGrid>(buildAdaptiveGrid(s, ao));
        b.r = std::make_unique<Renderer>(ctx, s, *b.ag);
        const AdaptiveStats& st = b.ag->stats;
        b.bytes = st.bytesVoxels + st.bytesRefs + st.bytesTree + st.bytesMap;
        b.buildMs = st.buildMs;
    } else {
        b.ug = std::make_unique<UniformGrid>(buildUniformGrid(s, uo));
        b.r = std::make_unique<Renderer>(ctx, s, *b.ug);
        b.bytes = b.ug->stats.bytes;
        b.buildMs = b.ug->stats.buildMs;
    }
    return b;
}

// Timed frames with the options as given, then (where asked) one untimed frame keeping hits.
struct Frame {
    FrameTimes times;
    std::vector<uint32_t> color, prim;
    std::vector<float> t;
};

Frame measure(Renderer& r, const Camera& cam, TraceOptions o, int frames, bool hits) {
    Frame f;
    o.dumpHits = false;
    r.setOptions(o);
    f.times = timeFrames(r, cam, frames);
    if (hits) {
        o.dumpHits = true;
        r.setOptions(o);
        r.render(cam);
        f.prim = r.readHitPrim();
        f.t = r.readHitT();
    }
    f.color = r.readColor();
    return f;
}

// ---------------------------------------------------------------------------------------------
// A knob's document: points in order, each with its cases; totals filled in by finish().
struct Knob {
    json doc;
    std::string unit;  // of the error metrics
    Knob(const std::string& name, const std::string& title, const std::string& kind, const std::string& setup,
         const std::string& errorUnit)
        : unit(errorUnit) {
        doc = {{"name", name}, {"title", title}, {"kind", kind}, {"setup", setup}, {"points", json::array()}};
    }
    json& point(const std::string& key) {
        for (json& p : doc["points"])
            if (p["key"] == key) return p;
        throw Error("accuracy: no point " + key);
    }
    void addPoint(const std::string& key, const std::string& value, bool isDefault, json extra = json::object()) {
        json p = {{"key", key}, {"value", value}, {"default", isDefault}, {"cases", json::array()}};
        p.update(extra);
        doc["points"].push_back(p);
    }
    // Sums the cases' times, bytes and metrics into each point; `primary` is the knob's error.
    void finish(const std::vector<std::string>& metrics, const std::string& primary) {
        json index = json::object();
        size_t i = 0;
        for (json& p : doc["points"]) {
            index[p["key"].get<std::string>()] = i++;
            double med = 0, p95 = 0, cpu = 0;
            uint64_t bytes = 0;
            bool failed = false;
            json sums = json::object();
            for (const std::string& m : metrics) sums[m] = 0.0;
            for (const json& c : p["cases"]) {
                if (c.contains("failed")) {
                    failed = true;
                    continue;
                }
                med += c.value("time_ms_median", 0.0);  // CPU-walk ray cases have no frame time
                p95 += c.value("time_ms_p95", 0.0);
                cpu += c.value("cpu_ms_median", 0.0);
                bytes += c.value("grid_bytes", uint64_t(0));
                for (const std::string& m : metrics)
                    if (c.contains("errors") && c["errors"].contains(m)) sums[m] = sums[m].get<double>() + c["errors"][m].get<double>();
            }
            p["time_ms_median"] = med;
            p["time_ms_p95"] = p95;
            p["cpu_ms_median"] = cpu;
            if (bytes) p["grid_bytes"] = bytes;
            if (failed) p["failed_cases"] = true;
            if (!metrics.empty()) {
                p["errors"] = sums;
                p["error"] = {{"metric", primary}, {"value", sums[primary]}};
            }
        }
        doc["point_index"] = index;
        doc["metrics"] = metrics;
        if (!primary.empty()) doc["metric"] = {{"name", primary}, {"unit", unit}};
    }
};

json caseTimes(const std::string& name, const View& v, const FrameTimes& t) {
    return {{"case", name},
            {"width", v.width},
            {"height", v.height},
            {"tris", v.scene.triangles.size()},
            {"time_ms_median", t.median},
            {"time_ms_p95", t.p95},
            {"cpu_ms_median", t.cpuMedian},
            {"frame_ms", t.ms}};
}

View sceneView(const std::string& scene, uint32_t w, uint32_t h) {
    View v;
    v.name = scene;
    v.scene = makeProceduralScene(scene);
    v.cam = Camera::defaultFor(v.scene.worldBounds(), w, h);
    v.cam.eye = acc::floatRounded(v.cam.eye);
    v.width = w;
    v.height = h;
    return v;
}

// The project's scene files (assets/scenes): beside the sources the binary was built from, else
// under the working folder (a copy of the repository elsewhere).
std::string scenesDir() {
    for (const std::string& d : {std::string(GT_SCENES_DIR), std::string("assets/scenes")})
        if (std::filesystem::exists(d + "/cornell.json")) return d;
    throw Error("accuracy: the scene files of the sampling knobs (assets/scenes) are neither in " +
                std::string(GT_SCENES_DIR) + " nor under the working folder; run from the repository or leave out "
                "--knobs spp,light-samples,max-depth");
}

class Sweep {
public:
    Sweep(const vk::Context& ctx, const Suite& s, const AccuracyProgress& progress) : ctx_(ctx), s_(s), progress_(progress) {
        uo_ = defaultUniformBuild(ctx);
        ao_ = defaultAdaptiveBuild(ctx);
    }

    json run(const std::string& knob) {
        if (knob == "triangle-test") return triangleTest();
        if (knob == "enlargement-uniform") return enlargement(false);
        if (knob == "enlargement-adaptive") return enlargement(true);
        if (knob == "shadow-offset") return shadowOffset();
        if (knob == "sphereflake-detail") return flakeDetail();
        if (knob == "spp" || knob == "light-samples" || knob == "max-depth") return sampling(knob);
        return speedKnob(knob);
    }

private:
    void say(const std::string& knob, size_t caseNo, size_t cases, const View& v, const std::string& value,
             const FrameTimes& t, const std::string& err) {
        char buf[512];
        std::snprintf(buf, sizeof buf, "[%s] case %zu/%zu '%s' %ux%u, %s: %.3f ms (p95 %.3f)%s%s", knob.c_str(), caseNo,
                      cases, v.name.c_str(), v.width, v.height, value.c_str(), t.median, t.p95, err.empty() ? "" : ", ",
                      err.c_str());
        progress_(buf);
    }
    void sayFailed(const std::string& knob, const View& v, const std::string& value, const std::string& why) {
        progress_("[" + knob + "] '" + v.name + "', " + value + ": failed: " + why);
    }

    // Triangle test: the real kernel (watertight) and the baseline kernel with either test, all
    // on the same uniform grid, primary rays.
    json triangleTest() {
        const std::string name = "triangle-test";
        Knob k(name, "Triangle test",  "accuracy",
               "primary rays on one uniform grid per case (the device's build); the baseline kernel "
               "(shaders/baseline.comp, textbook walk, reference indirection) with Moller-Trumbore or the watertight "
               "test, and the real kernel (watertight) beside them",
               "pixels");
        struct P {
            std::string key, value;
            bool baseline, woop;
        };
        std::vector<P> points = {{"watertight", "watertight (Woop-Benthin-Wald), real kernel", false, true},
                                 {"baseline-watertight", "watertight, baseline kernel", true, true},
                                 {"baseline-mt", "Moller-Trumbore, baseline kernel", true, false}};
        if (s_.name == "tiny") points.erase(points.begin() + 1);
        for (const P& p : points) k.addPoint(p.key, p.value, !p.baseline);
        std::vector<View> views = acc::closedMeshViews(s_.closedSize, s_.allViews);
        const size_t closed = views.size();
        for (const std::string& sc : s_.refScenes) views.push_back(sceneView(sc, s_.sceneSize, s_.sceneSize));
        for (size_t c = 0; c < views.size(); ++c) {
            const View& v = views[c];
            const bool isClosed = c < closed;
            Built b = buildGrid(ctx_, v.scene, GridKind::Uniform, uo_, ao_);
            const std::vector<RefHit> ref = renderBruteForce(v.scene, v.cam, v.width, v.height);
            for (const P& p : points) {
                TraceOptions o = defaultTraceOptions(ctx_, GridKind::Uniform, false);
                o.width = v.width;
                o.height = v.height;
                o.baseline = p.baseline;
                o.baselineWoop = p.woop;
                if (p.baseline) o.inlineTriangles = false;
                const Frame f = measure(*b.r, v.cam, o, s_.frames, true);
                const acc::HitAgreement a = acc::compareHits(v.scene, v.cam, v.width, v.height, ref, f.prim, f.t);
                const size_t slips = isClosed ? acc::countSlips(f.prim) : 0;
                json cj = caseTimes(v.name, v, f.times);
                cj["closed_mesh"] = isClosed;
                cj["grid_bytes"] = b.bytes;
                cj["errors"] = {{"wrong pixels", a.wrong}, {"slips", slips}, {"missed", a.missed}, {"grazes", a.grazes},
                                {"ties", a.ties + a.nearTies}};
                k.point(p.key)["cases"].push_back(cj);
                say(name, c + 1, views.size(), v, p.value, f.times,
                    "wrong " + std::to_string(a.wrong) + (isClosed ? " (slips " + std::to_string(slips) + ")" : ""));
            }
        }
        k.finish({"wrong pixels", "slips", "missed", "grazes", "ties"}, "wrong pixels");
        k.doc["metric"]["description"] =
            "pixels whose primary hit disagrees with the double brute force (another triangle not at the same depth, "
            "or a miss; grazes confirmed by a nudged reference ray excluded); slips: misses on the closed-mesh cameras, "
            "where every pixel must hit";
        return k.doc;
    }

    // Insertion enlargement of grid cells (uniform) or voxels (adaptive): hard traversal cases.
    json enlargement(bool adaptive) {
        const std::string name = adaptive ? "enlargement-adaptive" : "enlargement-uniform";
        Knob k(name, adaptive ? "Voxel enlargement at insertion (adaptive grid)" : "Cell enlargement at insertion (uniform grid)",
               "accuracy",
               adaptive ? "primary rays, adaptive grid (the device's build) with AdaptiveBuildOptions::cellEnlargement "
                          "(fraction of a sub-voxel) and enlargementUlps (float ulps of the largest coordinate)"
                        : "primary rays, uniform grid (the device's build) with GridBuildOptions::cellEnlargement "
                          "(fraction of a cell per side) and enlargementUlps (float ulps of the largest coordinate)",
               "pixels");
        const GridKind kind = adaptive ? GridKind::Adaptive : GridKind::Uniform;
        // Both grids enlarge by max(fraction of a cell, ulps of the largest coordinate).
        const std::vector<std::pair<double, double>> values = s_.adaptiveEnlargement;
        auto key = [&](const std::pair<double, double>& v) { return enlargementKey(v.first, v.second); };
        auto label = [&](const std::pair<double, double>& v) {
            if (v.first == 0 && v.second == 0) return std::string(adaptive ? "0 (exact voxel boxes)" : "0 (exact cell boxes)");
            return fmtNum(v.first) + (adaptive ? " of a sub-voxel, " : " of a cell, ") + fmtNum(v.second) + " ulps";
        };
        for (const auto& v : values) {
            const bool def = adaptive ? v.first == ao_.cellEnlargement && v.second == ao_.enlargementUlps
                                      : v.first == uo_.cellEnlargement && v.second == uo_.enlargementUlps;
            k.addPoint(key(v), label(v), def, {{"enlargement", v.first}, {"ulps", v.second}});
        }
        std::vector<View> views = acc::traversalViews(adaptive, uo_, ao_, s_.traversalSize, s_.allViews);
        for (const std::string& sc : s_.refScenes) views.push_back(sceneView(sc, s_.sceneSize, s_.sceneSize));
        for (size_t c = 0; c < views.size(); ++c) {
            const View& v = views[c];
            const std::vector<RefHit> ref = renderBruteForce(v.scene, v.cam, v.width, v.height);
            for (const auto& val : values) {
                GridBuildOptions uo = uo_;
                AdaptiveBuildOptions ao = ao_;
                uo.cellEnlargement = val.first;
                uo.enlargementUlps = val.second;
                ao.cellEnlargement = val.first;
                ao.enlargementUlps = val.second;
                Built b = buildGrid(ctx_, v.scene, kind, uo, ao);
                TraceOptions o = defaultTraceOptions(ctx_, kind, false);
                o.width = v.width;
                o.height = v.height;
                const Frame f = measure(*b.r, v.cam, o, s_.frames, true);
                const acc::HitAgreement a = acc::compareHits(v.scene, v.cam, v.width, v.height, ref, f.prim, f.t);
                json cj = caseTimes(v.name, v, f.times);
                cj["grid_bytes"] = b.bytes;
                cj["build_ms"] = b.buildMs;
                cj["errors"] = {{"wrong", a.wrong},   {"wrong pixels", a.wrong}, {"wrong rays", 0},
                                {"missed", a.missed}, {"grazes", a.grazes},      {"ties", a.ties + a.nearTies}};
                k.point(key(val))["cases"].push_back(cj);
                say(name, c + 1, views.size(), v, label(val), f.times,
                    "wrong " + std::to_string(a.wrong) + " (missed " + std::to_string(a.missed) + ")");
            }
        }
        // Rays no camera can make, through the CPU walk (the shader's algorithm and float arithmetic).
        const std::vector<acc::RayCase> rayCases = acc::traversalRays(adaptive, uo_, ao_, s_.allViews);
        for (size_t c = 0; c < rayCases.size(); ++c) {
            const acc::RayCase& rc = rayCases[c];
            for (const auto& val : values) {
                GridBuildOptions uo = uo_;
                AdaptiveBuildOptions ao = ao_;
                uo.cellEnlargement = val.first;
                uo.enlargementUlps = val.second;
                ao.cellEnlargement = val.first;
                ao.enlargementUlps = val.second;
                acc::RayCounts counts;
                uint64_t bytes = 0;
                auto judge = [&](const CpuHit& h, size_t i) {
                    bool refHit = false;
                    const acc::RayVerdict v = acc::classifyRay(rc.scene, rc.origins[i], rc.dirs[i], h.prim, h.t, refHit);
                    acc::countRay(counts, v, refHit, h.hit());
                };
                if (adaptive) {
                    const AdaptiveGrid g = buildAdaptiveGrid(rc.scene, ao);
                    bytes = g.stats.bytesVoxels + g.stats.bytesRefs + g.stats.bytesTree + g.stats.bytesMap;
                    for (size_t i = 0; i < rc.origins.size(); ++i) judge(traceAdaptiveCpu(rc.scene, g, rc.origins[i], rc.dirs[i]), i);
                } else {
                    const UniformGrid g = buildUniformGrid(rc.scene, uo);
                    const Occupancy occ = buildOccupancy(g, 0, 2);
                    bytes = g.stats.bytes;
                    for (size_t i = 0; i < rc.origins.size(); ++i)
                        judge(traceUniformCpu(rc.scene, g, occ, rc.origins[i], rc.dirs[i]), i);
                }
                json cj = {{"case", rc.name},
                           {"cpu_walk", true},
                           {"rays", counts.rays},
                           {"reference_hits", counts.referenceHits},
                           {"tris", rc.scene.triangles.size()},
                           {"grid_bytes", bytes}};
                cj["errors"] = {{"wrong", counts.wrong},    {"wrong pixels", 0},           {"wrong rays", counts.wrong},
                                {"missed", counts.missed}, {"grazes", counts.grazes}, {"ties", counts.ties}};
                k.point(key(val))["cases"].push_back(cj);
                progress_("[" + name + "] ray case " + std::to_string(c + 1) + "/" + std::to_string(rayCases.size()) + " '" +
                          rc.name + "', " + std::to_string(counts.rays) + " rays, " + label(val) + ": wrong " +
                          std::to_string(counts.wrong) + " (missed " + std::to_string(counts.missed) + "), grazes " +
                          std::to_string(counts.grazes));
            }
        }
        k.finish({"wrong", "wrong pixels", "wrong rays", "missed", "grazes", "ties"}, "wrong");
        k.doc["metric"]["description"] =
            "primary hits that disagree with the double brute force (a missed hit or a farther triangle; grazes "
            "confirmed by a nudged reference ray excluded): GPU pixels of the camera cases plus CPU-walk rays of the "
            "ray cases (no frame time); missed: the reference hits, the traced ray misses";
        return k.doc;
    }

    // Shadow-ray origin: robust offset, fixed epsilons along the normal, none; acne and leaks.
    json shadowOffset() {
        const std::string name = "shadow-offset";
        Knob k(name, "Shadow-ray origin", "accuracy",
               "primary + shadow rays on the device's default grid; every mode skips the triangle the shadow ray "
               "leaves; fixed: the hit point moved along the normal by a fraction of the scene box diagonal",
               "pixels");
        struct P {
            std::string key, value;
            TraceOptions::ShadowOffset mode;
            float eps;
        };
        std::vector<P> points;
        for (const std::string& o : s_.offsets) {
            if (o == "robust") points.push_back({o, "robust (Wachter-Binder, 4 ulps)", TraceOptions::ShadowOffset::Robust, 0});
            else if (o == "none") points.push_back({o, "none (the hit point)", TraceOptions::ShadowOffset::None, 0});
            else {
                const double e = std::stod(o.substr(6));
                points.push_back({o, "fixed " + fmtNum(e) + " of the diagonal", TraceOptions::ShadowOffset::Fixed, float(e)});
            }
        }
        for (const P& p : points) k.addPoint(p.key, p.value, p.key == "robust");
        std::vector<View> views;
        for (const acc::Placement& pl : s_.placements) views.push_back(acc::shadowView(pl, s_.shadowW, s_.shadowH));
        if (s_.shadowCornell) {
            View v = sceneView("cornell:point", s_.shadowW, s_.shadowH);
            v.name = "cornell (mm)";
            views.push_back(std::move(v));
        }
        for (size_t c = 0; c < views.size(); ++c) {
            const View& v = views[c];
            const GridKind kind = defaultGrid(ctx_, v.scene);
            Built b = buildGrid(ctx_, v.scene, kind, uo_, ao_);
            const std::vector<acc::RefShade> ref = acc::referenceShading(v.scene, v.cam, v.width, v.height);
            TraceOptions flatO = defaultTraceOptions(ctx_, kind, false);
            flatO.width = v.width;
            flatO.height = v.height;
            b.r->setOptions(flatO);
            b.r->render(v.cam);
            const std::vector<uint32_t> flat = b.r->readColor();
            for (const P& p : points) {
                TraceOptions o = defaultTraceOptions(ctx_, kind, true);
                o.width = v.width;
                o.height = v.height;
                o.shadowOffset = p.mode;
                o.offsetEpsilon = p.eps;
                const Frame f = measure(*b.r, v.cam, o, s_.frames, true);
                const acc::ShadowErrors e = acc::countShadowErrors(ref, f.color, flat, f.prim);
                json cj = caseTimes(v.name, v, f.times);
                cj["grid"] = gridKindName(kind);
                cj["grid_bytes"] = b.bytes;
                cj["pixels_counted"] = e.counted;
                cj["reference_shadowed"] = e.referenceShadowed;
                cj["errors"] = {{"acne + leaks", e.acne + e.leaks}, {"acne", e.acne}, {"leaks", e.leaks}};
                k.point(p.key)["cases"].push_back(cj);
                say(name, c + 1, views.size(), v, p.value, f.times,
                    "acne " + std::to_string(e.acne) + ", leaks " + std::to_string(e.leaks) + " of " +
                        std::to_string(e.counted) + " pixels (" + std::to_string(e.referenceShadowed) + " shadowed)");
            }
        }
        k.finish({"acne + leaks", "acne", "leaks"}, "acne + leaks");
        k.doc["metric"]["description"] =
            "acne: pixels shaded as shadowed where the double reference sees the light; leaks: lit where it is "
            "shadowed; over pixels away from shadow and silhouette boundaries whose primary hit is the reference's";
        return k.doc;
    }

    // Sampling: samples per pixel and light samples on the area-lit Cornell box, bounces in the
    // Cornell box with a mirror and a glass sphere (assets/scenes); each value's image against a
    // converged one of the same scene, camera and seed (many more samples, or many more bounces).
    json sampling(const std::string& name) {
        struct Spec {
            std::string title, file, what;
            std::vector<uint32_t> values;
            uint32_t reference, def;
        };
        const Spec spec = name == "spp"             ? Spec{"Samples per pixel (--spp)", "cornell.json", "spp", s_.spps,
                                                           s_.sppReference, 1}
                          : name == "light-samples" ? Spec{"Light samples per hit (--light-samples)", "cornell.json",
                                                           "light samples", s_.lightSamples, s_.lightReference,
                                                           kDefaultLightSamples}
                                                    : Spec{"Bounces (--max-depth)", "cornell-mirror-glass.json", "depth",
                                                           s_.depths, s_.depthReference, kDefaultMaxDepth};
        Knob k(name, spec.title, "accuracy",
               "assets/scenes/" + spec.file + " at its camera, " + std::to_string(s_.samplingSize) + "x" +
                   std::to_string(s_.samplingSize) + ", the device's default grid and options, seed 0; error against the " +
                   spec.what + " " + std::to_string(spec.reference) + " image",
               "RGB 0..255");
        const SceneFile f = loadSceneFile(scenesDir() + "/" + spec.file);
        View v;
        v.name = spec.file;
        v.scene = f.scene;
        v.cam = f.camera ? *f.camera : Camera::defaultFor(v.scene.worldBounds(), s_.samplingSize, s_.samplingSize);
        v.width = v.height = s_.samplingSize;
        const GridKind kind = defaultGrid(ctx_, v.scene);
        Built b = buildGrid(ctx_, v.scene, kind, uo_, ao_);
        auto options = [&](uint32_t value) {
            TraceOptions o = defaultTraceOptions(ctx_, kind, true);
            o.width = v.width;
            o.height = v.height;
            if (name == "spp") o.spp = value;
            else if (name == "light-samples") o.lightSamples = value;
            else o.maxDepth = int(value);
            return o;
        };
        // The converged image: one untimed frame.
        TraceOptions ro = options(spec.reference);
        b.r->setOptions(ro);
        b.r->render(v.cam);
        const std::vector<uint32_t> reference = b.r->readColor();
        for (uint32_t value : spec.values)
            k.addPoint(std::to_string(value), spec.what + " " + std::to_string(value), value == spec.def, {{"value_n", value}});
        for (size_t c = 0; c < spec.values.size(); ++c) {
            const uint32_t value = spec.values[c];
            const Frame fr = measure(*b.r, v.cam, options(value), s_.frames, false);
            const acc::ImageError e = acc::compareImages(fr.color, reference);
            json cj = caseTimes(spec.file, v, fr.times);
            cj["grid"] = gridKindName(kind);
            cj["grid_bytes"] = b.bytes;
            cj["errors"] = {{"rmse", e.rmse}, {"differing pixels", e.differing}};
            cj["psnr_db"] = std::isfinite(e.psnr) ? json(e.psnr) : json(nullptr);
            json& p = k.point(std::to_string(value));
            p["cases"].push_back(cj);
            p["psnr_db"] = cj["psnr_db"];
            char buf[64];
            std::snprintf(buf, sizeof buf, "RMSE %.3f", e.rmse);
            say(name, c + 1, spec.values.size(), v, spec.what + " " + std::to_string(value), fr.times, buf);
        }
        k.finish({"rmse", "differing pixels"}, "rmse");
        k.doc["metric"]["description"] = "root mean square RGB difference (0..255) against the " + spec.what + " " +
                                         std::to_string(spec.reference) + " image; PSNR in psnr_db";
        return k.doc;
    }

    // Geometry: sphereflake tessellation; RMSE against the finest level.
    json flakeDetail() {
        const std::string name = "sphereflake-detail";
        Knob k(name, "Sphereflake tessellation", "accuracy",
               "sphereflake:" + std::to_string(s_.flakeDepth) +
                   ":L (root icosphere level L, each smaller sphere one level less), default camera, primary + shadow "
                   "rays, the device's default grid; error against the image of the finest level",
               "RGB 0..255");
        std::vector<int> levels = s_.flakeDetails;
        std::sort(levels.rbegin(), levels.rend());  // the finest first: it is the reference
        const int finest = levels.front();
        for (int l : s_.flakeDetails)
            k.addPoint(std::to_string(l), "level " + std::to_string(l) + (l == finest ? " (reference)" : ""), l == 4,
                       {{"level", l}, {"reference", l == finest}});
        std::vector<uint32_t> refImage;
        Camera cam;
        for (size_t c = 0; c < levels.size(); ++c) {
            const int l = levels[c];
            View v = sceneView("sphereflake:" + std::to_string(s_.flakeDepth) + ":" + std::to_string(l), s_.flakeSize,
                               s_.flakeSize);
            // One camera for every level: the default view of the finest.
            if (c == 0) cam = v.cam;
            v.cam = cam;
            const GridKind kind = defaultGrid(ctx_, v.scene);
            Built b = buildGrid(ctx_, v.scene, kind, uo_, ao_);
            TraceOptions o = defaultTraceOptions(ctx_, kind, true);
            o.width = v.width;
            o.height = v.height;
            const Frame f = measure(*b.r, v.cam, o, s_.frames, false);
            if (refImage.empty()) refImage = f.color;
            const acc::ImageError e = acc::compareImages(f.color, refImage);
            json cj = caseTimes("sphereflake:" + std::to_string(s_.flakeDepth) + ":L", v, f.times);
            cj["scene"] = v.name;
            cj["grid"] = gridKindName(kind);
            cj["grid_bytes"] = b.bytes;
            cj["build_ms"] = b.buildMs;
            cj["errors"] = {{"rmse", e.rmse}, {"differing pixels", e.differing}};
            cj["psnr_db"] = std::isfinite(e.psnr) ? json(e.psnr) : json(nullptr);
            json& p = k.point(std::to_string(l));
            p["cases"].push_back(cj);
            p["tris"] = v.scene.triangles.size();
            p["psnr_db"] = cj["psnr_db"];
            char buf[96];
            std::snprintf(buf, sizeof buf, "%zu triangles, RMSE %.3f", v.scene.triangles.size(), e.rmse);
            say(name, c + 1, levels.size(), v, "level " + std::to_string(l), f.times, buf);
        }
        k.finish({"rmse", "differing pixels"}, "rmse");
        k.doc["metric"]["description"] =
            "root mean square RGB difference (0..255) against the finest level's image; PSNR in psnr_db";
        return k.doc;
    }

    // Speed-only knobs: the same hits whatever the value; time and grid bytes.
    json speedKnob(const std::string& name) {
        struct P {
            std::string key, value;
            bool def;
            GridKind kind;
            GridBuildOptions uo;
            AdaptiveBuildOptions ao;
            std::function<void(TraceOptions&)> change = [](TraceOptions&) {};
        };
        std::vector<P> points;
        std::string title, setup;
        const TraceOptions defU = defaultTraceOptions(ctx_, GridKind::Uniform, true);
        if (name == "lambda") {
            title = "Uniform grid density lambda (cells ~ lambda x triangles)";
            setup = "uniform grid, primary + shadow rays";
            for (double l : s_.lambdas) {
                P p{fmtNum(l), "lambda " + fmtNum(l), l == uo_.lambda, GridKind::Uniform, uo_, ao_};
                p.uo.lambda = l;
                points.push_back(p);
            }
        } else if (name == "max-per-voxel") {
            title = "Adaptive grid K (at most K triangles per voxel)";
            setup = "adaptive grid, primary + shadow rays";
            for (uint32_t v : s_.ks) {
                P p{std::to_string(v), "K " + std::to_string(v), v == ao_.maxPerVoxel, GridKind::Adaptive, uo_, ao_};
                p.ao.maxPerVoxel = v;
                points.push_back(p);
            }
        } else if (name == "expand") {
            title = "Adaptive voxel expansion rounds";
            setup = "adaptive grid, primary + shadow rays";
            for (uint32_t v : s_.expands) {
                P p{std::to_string(v), "expand " + std::to_string(v), v == ao_.expandLayers, GridKind::Adaptive, uo_, ao_};
                p.ao.expandLayers = v;
                points.push_back(p);
            }
        } else if (name == "lattice-lambda") {
            title = "Adaptive lattice density (at least lambda x triangles sub-voxels)";
            setup = "adaptive grid, primary + shadow rays";
            for (double l : s_.latticeLambdas) {
                P p{fmtNum(l), "lattice lambda " + fmtNum(l), l == ao_.latticeLambda, GridKind::Adaptive, uo_, ao_};
                p.ao.latticeLambda = l;
                points.push_back(p);
            }
        } else if (name == "schedule") {
            title = "Tile schedule";
            setup = "uniform grid, primary + shadow rays";
            for (bool persistent : {true, false}) {
                P p{persistent ? "persistent" : "tile", persistent ? "persistent interleaved workgroups" : "one workgroup per tile",
                    defU.persistent == persistent, GridKind::Uniform, uo_, ao_};
                p.change = [persistent](TraceOptions& o) { o.persistent = persistent; };
                points.push_back(p);
            }
        } else if (name == "shared-cache") {
            title = "Shared-memory cache of the lookup data";
            setup = "uniform grid, primary + shadow rays (the cache holds the occupancy bits)";
            for (bool on : {false, true}) {
                P p{on ? "on" : "off", on ? "occupancy bits in shared memory" : "global memory", defU.sharedCache == on,
                    GridKind::Uniform, uo_, ao_};
                p.change = [on](TraceOptions& o) {
                    o.sharedCache = on;
                    if (on) o.emptyRadii = false;  // the cache holds bits, not radii
                };
                points.push_back(p);
            }
        } else {
            throw Error("accuracy: unknown knob '" + name + "'");
        }
        Knob k(name, title, "speed", setup + "; the same hits at every value", "");
        for (const P& p : points) k.addPoint(p.key, p.value, p.def);
        for (size_t c = 0; c < s_.speedScenes.size(); ++c) {
            const View v = sceneView(s_.speedScenes[c], s_.speedSize, s_.speedSize);
            std::optional<Built> shared;  // schedule and shared-cache run on one grid
            for (const P& p : points) {
                try {
                    const bool reuse = name == "schedule" || name == "shared-cache";
                    if (!reuse || !shared) shared = buildGrid(ctx_, v.scene, p.kind, p.uo, p.ao);
                    Built& b = *shared;
                    TraceOptions o = defaultTraceOptions(ctx_, p.kind, true);
                    o.width = v.width;
                    o.height = v.height;
                    p.change(o);
                    const Frame f = measure(*b.r, v.cam, o, s_.frames, false);
                    json cj = caseTimes(v.name, v, f.times);
                    cj["grid_bytes"] = b.bytes;
                    cj["build_ms"] = b.buildMs;
                    if (b.r->scheduleFellBack()) cj["schedule_fell_back"] = true;
                    k.point(p.key)["cases"].push_back(cj);
                    char buf[96];
                    std::snprintf(buf, sizeof buf, "grid %.2f MiB, build %.0f ms", double(b.bytes) / 1048576.0, b.buildMs);
                    say(name, c + 1, s_.speedScenes.size(), v, p.value, f.times, buf);
                } catch (const Error& e) {
                    k.point(p.key)["cases"].push_back({{"case", v.name}, {"failed", e.what()}});
                    sayFailed(name, v, p.value, e.what());
                }
            }
        }
        k.finish({}, "");
        return k.doc;
    }

    const vk::Context& ctx_;
    const Suite& s_;
    AccuracyProgress progress_;
    GridBuildOptions uo_;
    AdaptiveBuildOptions ao_;
};

std::string utcNow() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
    return buf;
}

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

std::vector<std::string> accuracyKnobs(const std::string& suite) { return makeSuite(suite).knobs; }

json runAccuracySweep(const vk::Context& ctx, const std::string& suiteName, const std::string& knobs,
                      const AccuracyProgress& progress) {
    const Suite suite = makeSuite(suiteName);
    std::vector<std::string> run = suite.knobs;
    if (!knobs.empty()) {
        run = splitList(knobs);
        for (const std::string& k : run)
            if (std::find(suite.knobs.begin(), suite.knobs.end(), k) == suite.knobs.end()) {
                std::string known;
                for (const std::string& n : suite.knobs) known += (known.empty() ? "" : ", ") + n;
                throw Error("--knobs: unknown knob '" + k + "' (the " + suiteName + " suite has: " + known + ")");
            }
    }
    json doc = {{"format", "gridtrace-accuracy/1"},
                {"suite", suiteName},
                {"device", ctx.deviceName()},
                {"driver", ctx.driver()},
                {"cpu_driver", ctx.isCpu()},
                {"date", utcNow()},
                {"frames", suite.frames},
                {"time_rule",
                 "time_ms_median / time_ms_p95 of a point: the sum over the knob's cases of each case's median / p95 of "
                 "its timed frames (GPU timestamps around the dispatch, after >= 0.3 s of warm-up); errors: sums over the "
                 "cases"},
                {"knob_order", json::array()},
                {"knobs", json::object()}};
    Sweep sweep(ctx, suite, progress);
    const auto start = std::chrono::steady_clock::now();
    for (const std::string& k : run) {
        progress("[" + k + "] sweeping");
        doc["knobs"][k] = sweep.run(k);
        doc["knob_order"].push_back(k);
    }
    doc["sweep_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return doc;
}

std::string accuracyMarkdown(const json& doc) {
    std::ostringstream md;
    md << "# gridtrace accuracy (" << doc["suite"].get<std::string>() << " suite)\n\n";
    md << "Device: " << doc["device"].get<std::string>() << " (" << doc["driver"].get<std::string>() << "), "
       << doc["date"].get<std::string>() << ", " << doc["frames"].get<int>() << " timed frames per case.\n";
    md << "Time: " << doc["time_rule"].get<std::string>() << ". The default of each knob is in bold.\n";
    auto num = [](double v) {
        char buf[32];
        if (v == std::floor(v) && std::abs(v) < 1e15) std::snprintf(buf, sizeof buf, "%.0f", v);
        else std::snprintf(buf, sizeof buf, "%.3g", v);
        return std::string(buf);
    };
    for (const json& name : doc["knob_order"]) {
        const json& k = doc["knobs"][name.get<std::string>()];
        const bool accuracy = k["kind"] == "accuracy";
        md << "\n## " << k["title"].get<std::string>() << " (`" << name.get<std::string>() << "`)\n\n";
        md << k["setup"].get<std::string>() << ".";
        if (accuracy) md << " Error: " << k["metric"].value("description", std::string()) << ".";
        md << "\n\n| value | time median ms | time p95 ms |";
        std::vector<std::string> metrics = k.value("metrics", std::vector<std::string>());
        for (const std::string& m : metrics) md << " " << m << " |";
        md << " grid MiB |\n|---|---:|---:|";
        for (size_t i = 0; i < metrics.size(); ++i) md << "---:|";
        md << "---:|\n";
        for (const json& p : k["points"]) {
            const bool def = p["default"].get<bool>();
            const std::string v = p["value"].get<std::string>();
            md << "| " << (def ? "**" + v + "** (default)" : v) << (p.contains("failed_cases") ? " (some cases failed)" : "");
            char buf[64];
            std::snprintf(buf, sizeof buf, " | %.3f | %.3f |", p["time_ms_median"].get<double>(), p["time_ms_p95"].get<double>());
            md << buf;
            for (const std::string& m : metrics) md << " " << num(p["errors"][m].get<double>()) << " |";
            if (p.contains("grid_bytes")) {
                std::snprintf(buf, sizeof buf, " %.3f |", double(p["grid_bytes"].get<uint64_t>()) / 1048576.0);
                md << buf;
            } else {
                md << " |";
            }
            md << "\n";
        }
        md << "\nCases:";
        const json& first = k["points"][0]["cases"];
        for (size_t i = 0; i < first.size(); ++i) {
            const json& c = first[i];
            md << (i ? "; " : " ") << c["case"].get<std::string>();
            if (c.contains("width")) md << " " << c["width"].get<uint32_t>() << "x" << c["height"].get<uint32_t>();
            if (c.contains("rays")) md << " (" << c["rays"].get<uint64_t>() << " rays)";
        }
        md << ".\n";
    }
    return md.str();
}

namespace {

// Plots by app/accuracy_plot.py (embedded), with the first python3 that has matplotlib.
bool writePlots(const std::string& dir) {
    const std::filesystem::path script = std::filesystem::path(dir) / ".accuracy_plot.py";
    writeFileAtomic(script.string(), kEmbeddedText, sizeof(kEmbeddedText) - 1);
    auto quote = [](const std::string& s) {
        std::string q = "'";
        for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    };
    bool done = false;
    for (const char* py : {"python3", "/usr/bin/python3"}) {
        const std::string check = std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1";
        if (std::system(check.c_str()) != 0) continue;
        const std::string cmd = std::string(py) + " " + quote(script.string()) + " " + quote(dir + "/accuracy.json");
        done = std::system(cmd.c_str()) == 0;
        if (!done) std::fprintf(stderr, "warning: %s failed; plots may be missing\n", cmd.c_str());
        break;
    }
    std::error_code ec;
    std::filesystem::remove(script, ec);
    return done;
}

}  // namespace

int runAccuracy(const AccuracyArgs& a) {
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (!std::filesystem::is_directory(a.out)) throw Error("--out " + a.out + ": cannot create the folder");
    checkOutputPath("--out", a.out + "/accuracy.json");
    vk::ContextOptions co;
    co.validation = a.validation;
    co.device = a.device;
    vk::Context ctx(co);
    std::printf("accuracy sweep, %s suite, on %s\n", a.suite.c_str(), ctx.deviceName().c_str());
    std::fflush(stdout);
    const json doc = runAccuracySweep(ctx, a.suite, a.knobs, [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    });
    const std::string text = doc.dump(1) + "\n";
    writeFileAtomic(a.out + "/accuracy.json", text.data(), text.size());
    const std::string md = accuracyMarkdown(doc);
    writeFileAtomic(a.out + "/accuracy.md", md.data(), md.size());
    std::printf("wrote %s/accuracy.json, %s/accuracy.md\n", a.out.c_str(), a.out.c_str());
    if (a.noPlots) std::printf("plots skipped (--no-plots)\n");
    else if (writePlots(a.out)) std::printf("wrote plots %s/*.png\n", a.out.c_str());
    else std::printf("plots skipped: no python3 with matplotlib (Debian: python3-matplotlib)\n");
    if (ctx.validationEnabled() && ctx.validationErrors() > 0) {
        std::fprintf(stderr, "error: %u Vulkan validation errors\n", ctx.validationErrors());
        return 3;
    }
    return 0;
}

}  // namespace gt::app
