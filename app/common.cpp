#include "common.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "util/error.h"

namespace gt::app {

namespace {

// "*.json" (any case) names a scene file; everything else with a '.' or '/' an OBJ file.
bool isSceneFileName(const std::string& name) {
    std::string ext = std::filesystem::path(name).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](char c) { return char(std::tolower(uint8_t(c))); });
    return ext == ".json";
}

}  // namespace

Scene loadScene(const std::string& name, std::optional<Camera>* camera) {
    if (isProceduralScene(name)) return makeProceduralScene(name);
    if (isSceneFileName(name)) {
        SceneFile file = loadSceneFile(name);
        if (camera) *camera = file.camera;
        return std::move(file.scene);
    }
    if (std::filesystem::exists(name) || name.find('/') != std::string::npos || name.find('.') != std::string::npos)
        return loadObj(name);
    std::string names;
    for (const std::string& n : proceduralSceneNames()) names += " " + n;
    throw Error("--scene " + name + ": not a file and not a procedural scene (procedural:" + names + ")");
}

glm::dvec3 parseVec3(const std::string& flag, const std::string& s) {
    glm::dvec3 v;
    char c1 = 0, c2 = 0, extra = 0;
    std::istringstream in(s);
    if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || (in >> extra))
        throw Error(flag + " " + s + ": expected three comma-separated numbers, e.g. 0,1,2.5");
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw Error(flag + " " + s + ": coordinates must be finite");
    return v;
}

void parseSize(const std::string& flag, const std::string& s, uint32_t& w, uint32_t& h) {
    long long a = 0, b = 0;
    char x = 0, extra = 0;
    std::istringstream in(s);
    if (!(in >> a >> x >> b) || (x != 'x' && x != 'X') || (in >> extra))
        throw Error(flag + " " + s + ": expected WIDTHxHEIGHT, e.g. 512x512");
    if (a < 1 || b < 1 || a > 16384 || b > 16384)
        throw Error(flag + " " + s + ": width and height must be in [1, 16384]");
    w = uint32_t(a);
    h = uint32_t(b);
}

std::string noSpaces(std::string s) {
    std::replace(s.begin(), s.end(), ' ', '_');
    return s;
}

CLI::Validator numberIn(double lo, double hi, bool loOpen, bool hiOpen) {
    auto fmt = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return std::string(buf);
    };
    const std::string range = std::string(loOpen ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hiOpen ? ")" : "]");
    auto check = [=](const std::string& s) -> std::string {
        // The whole string must be one number, as CLI11's own conversion reads it.
        const char* begin = s.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (s.empty() || end != begin + s.size()) return "must be a number in " + range + ", got '" + s + "'";
        const bool inside = std::isfinite(v) && (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
        if (!inside) return "must be in " + range + ", got " + s;
        return "";
    };
    return CLI::Validator(check, "in " + range);
}

void checkOutputPath(const std::string& flag, const std::string& path) {
    namespace fs = std::filesystem;
    if (path.empty()) return;
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw Error(flag + " " + path + ": is a directory, not a file");
    const fs::path parent = fs::path(path).parent_path();
    const std::string folder = parent.empty() ? "." : parent.string();
    if (!fs::is_directory(folder, ec)) throw Error(flag + " " + path + ": folder " + folder + " does not exist");
    if (::access(folder.c_str(), W_OK) != 0) throw Error(flag + " " + path + ": folder " + folder + " is not writable");
}

bool defaultPersistent(const vk::Context& ctx, bool shadows, bool adaptive) {
    return ctx.isCpu() && shadows && !adaptive;
}
bool defaultSharedCache(const vk::Context&) { return false; }
double defaultLambda(const vk::Context& ctx) { return ctx.isCpu() ? 4.0 : 8.0; }

double defaultRefineCost(const vk::Context&) { return kRefineCost; }
bool defaultAdaptiveGrid(const vk::Context& ctx) { return !ctx.isCpu(); }
uint32_t defaultExpandLayers(const vk::Context&) { return AdaptiveBuildOptions{}.expandLayers; }
uint32_t defaultMailbox(const vk::Context&) { return 0; }
bool defaultEagerCells(const vk::Context&) { return false; }
bool defaultEmptyRadii(const vk::Context& ctx) { return !ctx.isCpu(); }
int defaultLoop(const vk::Context& ctx) { return ctx.isCpu() ? 0 : 2; }
int parseLoop(const vk::Context& ctx, const std::string& loop) {
    return loop == "auto" ? defaultLoop(ctx) : loop == "flat" ? 1 : loop == "lean" ? 2 : 0;
}

// All off by default (H200, 2026-12-16, Sponza at hagrid's camera, primary rays): late
// barycentrics take the shader from 56 to 48 registers but measured -1 % (adaptive) / +1 %
// (uniform); voxel links -5 % (the link load every voxel costs more than the map lookups it
// saves on 47 % of the steps).
void WalkShapeFlags::apply(const vk::Context&, TraceOptions& o) const {
    o.lateBary = lateBary == "on";
    o.voxelLinks = voxelLinks == "on";
}

std::string WalkShapeFlags::describe(const TraceOptions& o) const {
    return std::string("late barycentrics ") + (o.lateBary ? "on" : "off") + ", voxel links " + (o.voxelLinks ? "on" : "off");
}

void addWalkShapeFlags(CLI::App* app, WalkShapeFlags& f) {
    app->add_option("--late-bary", f.lateBary, "barycentrics of the hit computed once after the walk: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    app->add_option("--voxel-links", f.voxelLinks,
                    "adaptive grid: a step across a face with a single neighbour voxel follows the face's link "
                    "instead of looking the voxel up: auto|on|off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
}

FrameTimes timeFrames(Renderer& renderer, const Camera& cam, int frames) {
    // Warm-up: at least 2 frames and 0.3 s of rendering, so a GPU has left its idle clocks
    // (a discrete GPU measured cold runs several times slower) and caches are filled.
    FrameTimes t;
    const auto start = std::chrono::steady_clock::now();
    const char* fixed = std::getenv("GT_WARMUP_FRAMES");  // a fixed count, for CPU-time experiments
    const int warmups = fixed ? std::atoi(fixed) : 200;
    for (int i = 0; i < warmups; ++i) {
        renderer.render(cam);
        if (!fixed && i >= 1 && std::chrono::steady_clock::now() - start > std::chrono::milliseconds(300)) break;
    }
    for (int i = 0; i < frames; ++i) t.ms.push_back(renderer.render(cam));
    std::vector<double> sorted = t.ms;
    std::sort(sorted.begin(), sorted.end());
    t.median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
    return t;
}

}  // namespace gt::app
