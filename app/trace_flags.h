#pragma once
// Grid and trace flags, and the one function that turns them into build and trace options on
// top of the device's defaults (render/device_policy.h). `render`, `bench` and the window use it.
#include <string>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/device_policy.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace CLI {
class App;
}

namespace gt::app {

// Flags left at their "unset" value take the device's default.
struct TraceFlags {
    // Grid choice and build parameters (addBuildFlags).
    std::string grid = "auto";      // auto | uniform | adaptive
    double lambda = 0;              // uniform grid density; 0 = device default
    bool bboxInsertion = false;
    int maxPerVoxel = -1;           // adaptive K; -1 = device default
    double latticeLambda = 0;       // 0 = default
    double latticeFineness = 0;     // adaptive sub-voxels across a small triangle; 0 = default
    std::string lookup = "auto";    // auto | tree | map
    int expand = -1;                // adaptive voxel expansion rounds; -1 = device default
    double refineCost = -1;         // -1 = device default
    double mergeCost = -1;          // adaptive voxel merging step cost; -1 = device default (0 = off)
    double maxBuildMb = 0;          // 0 = no limit beyond the build's own bounds
    // How frames are traced (addTraceFlags).
    std::string schedule = "auto";  // auto | persistent | tile
    std::string groups;             // persistent workgroups WxH ('' = from the device)
    std::string sharedCache = "auto", emptyRadii = "auto", texelLoads = "auto";
    bool noShadows = false;
    bool traceOnly = false;         // camera rays only: t and triangle, no shading
    std::string effects = "all";    // --effects: which of the scene's effects stay on
    int maxDepth = -1;              // --max-depth: bounces; -1 = the scene's
    int lightSamples = 0;           // --light-samples: per hit on an area light; 0 = the scene's default
    int spp = 1;                    // --spp: camera rays per pixel
    int seed = 0;                   // --seed: the frames' random seed
    bool baseline = false;
    std::string triangleTest = "mt";  // baseline kernel: mt | watertight
};
void addBuildFlags(CLI::App* app, TraceFlags& f);
void addTraceFlags(CLI::App* app, TraceFlags& f);
// Checks combinations and values (before any work is done).
void checkTraceFlags(const TraceFlags& f);

// What a command builds and traces.
struct TraceConfig {
    GridKind grid = GridKind::Uniform;
    GridBuildOptions uniform;
    AdaptiveBuildOptions adaptive;
    TraceOptions trace;
    std::string describeGrid() const;  // "adaptive (K 6, lattice lambda 8, expansion 16, ...)"
};
// The device's defaults for this scene, with every flag the user gave applied on top.
TraceConfig resolveConfig(const TraceFlags& f, const vk::Context& ctx, const Scene& scene, uint32_t width,
                          uint32_t height);

}  // namespace gt::app
