#pragma once
// Helpers shared by the CLI commands: scene lookup, flag parsing, timed frames.
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/renderer.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace CLI {
class App;
class Validator;
}

namespace gt::app {

// A procedural scene name (with optional ":params"), a scene file (.json) or an OBJ file.
// A scene file's camera, if it has one, goes to *camera when camera is not null.
Scene loadScene(const std::string& name, std::optional<Camera>* camera = nullptr);
// "x,y,z"; errors name the flag.
glm::dvec3 parseVec3(const std::string& flag, const std::string& s);
// "WxH" with both in [1, 16384]; errors name the flag.
void parseSize(const std::string& flag, const std::string& s, uint32_t& w, uint32_t& h);
std::string noSpaces(std::string s);

// CLI11 check for a number flag: a finite number in the interval [lo, hi], either end open
// when loOpen/hiOpen (NaN and infinities are refused: CLI::Range lets NaN through). The
// message gives the interval: "--fov: must be in (0, 180), got 200".
CLI::Validator numberIn(double lo, double hi, bool loOpen, bool hiOpen);
// An output file flag: refuses, before any work is done, a path that is a directory or whose
// folder does not exist or is not writable ("" = no output, accepted).
void checkOutputPath(const std::string& flag, const std::string& path);

// Tile schedule measured fastest on each kind of device (README "Benchmarks"): on a CPU driver
// (llvmpipe) persistent interleaved workgroups for the uniform grid when shadow rays are
// traced, one workgroup per tile for primary rays alone and for the adaptive grid (whose walk
// llvmpipe runs slower inside the persistent loop); one workgroup per tile on a GPU.
bool defaultPersistent(const vk::Context& ctx, bool shadows, bool adaptive);
// Shared-memory cache: measured neutral on the H200 (one workgroup per tile reloads it per
// tile) and slower on llvmpipe, so off by default on both; --shared-cache on enables it.
bool defaultSharedCache(const vk::Context& ctx);
// Uniform-grid density: lambda 8 was fastest on the H200 (Sponza, bunny); 4 on llvmpipe.
double defaultLambda(const vk::Context& ctx);
// Adaptive grid refinement below K (AdaptiveBuildOptions::refineStepCost): kRefineCost on every
// device (measured: llvmpipe with shadows 5-30 % faster; H100 primary +4 % geometric mean over
// the GPU suite, Sponza at hagrid's camera 5,634 -> 6,511 Mrays/s).
inline constexpr double kRefineCost = 0.5;
// The grid `render --grid auto` builds: the adaptive grid on GPUs (H100, GPU suite with voxel
// expansion: faster in 13 of 15 cases, Sponza at hagrid's camera 1.59x; the uniform grid keeps
// the Cornell box at hagrid's camera, 1.14x, and random triangles, even), the uniform grid on CPU
// drivers (llvmpipe: mixed, the uniform grid ahead on the Cornell boxes and random triangles).
bool defaultAdaptiveGrid(const vk::Context& ctx);
// Adaptive voxel expansion (AdaptiveBuildOptions::expandLayers) where --expand is not given.
uint32_t defaultExpandLayers(const vk::Context& ctx);
double defaultRefineCost(const vk::Context& ctx);
// Mailbox size (TraceOptions::mailbox) and eager cell loads (TraceOptions::eagerCells): off on
// both kinds of device (the mailbox costs 8-13 % on llvmpipe and 10-15 % on the H100, where it
// takes the shader from 56 to 64-72 registers; eager loads measured neutral on the H100).
uint32_t defaultMailbox(const vk::Context& ctx);
bool defaultEagerCells(const vk::Context& ctx);
// Empty-space radii per occupancy block (TraceOptions::emptyRadii): on GPUs (H100 primary: +1 %
// geometric mean over the GPU suite, bunny at hagrid's camera +12 %), off on CPU drivers (mixed).
bool defaultEmptyRadii(const vk::Context& ctx);

// Walk-shape switches, each measured on and off (README "Benchmarks"); "auto" = the device's
// default. The same flags on `render` and `bench` (addWalkShapeFlags).
struct WalkShapeFlags {
    std::string lateBary = "auto";    // on | off: barycentrics once after the walk
    std::string voxelLinks = "auto";  // on | off: adaptive grid crosses single-neighbour faces without a lookup
    void apply(const vk::Context& ctx, TraceOptions& o) const;
    std::string describe(const TraceOptions& o) const;
};
void addWalkShapeFlags(CLI::App* app, WalkShapeFlags& f);

// Uniform-grid loop shape (TraceOptions::flatLoop): the lean loop (2) on GPUs (H100, GPU suite:
// +4.9 % geometric mean primary, +3.7 % with shadows, 0.98-1.15x; Sponza at hagrid's camera
// +9 %), the nested masked walk (0) on CPU drivers (lean 5 % slower on llvmpipe). The adaptive
// grid's walk is nested either way.
int defaultLoop(const vk::Context& ctx);
// "auto" | "nested" | "flat" | "lean" -> TraceOptions::flatLoop.
int parseLoop(const vk::Context& ctx, const std::string& loop);

// Adaptive grids get a per-sub-voxel map up to this many sub-voxels (32 MiB): map lookups
// beat tree descents on the H200 and spare llvmpipe's loop budget.
inline constexpr uint64_t kMapSubVoxels = uint64_t(1) << 23;

struct FrameTimes {
    std::vector<double> ms;  // each timed frame, in order
    double median = 0;
};
// Warm-up frames (>= 2 and >= 0.3 s), then `frames` timed frames (GPU timestamps).
FrameTimes timeFrames(Renderer& renderer, const Camera& cam, int frames);

}  // namespace gt::app
