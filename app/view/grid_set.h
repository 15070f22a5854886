#pragma once
// Both grids of the window: built once (the first before the window shows it, the second on a
// worker thread meanwhile), both kept on the GPU so switching costs nothing, and rebuilt with
// new parameters on a worker thread while the old grid keeps rendering. A finished build is
// uploaded on the main thread; a grid that frames may still read is replaced only after the
// device is idle.
#include <chrono>
#include <future>
#include <memory>
#include <string>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/gpu_grid.h"
#include "render/gpu_scene.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace gt::app {

struct GridBuildParams {
    GridBuildOptions uniform;
    AdaptiveBuildOptions adaptive;
};

class GridSet {
public:
    GridSet(const vk::Context& ctx, const Scene& scene, const GpuScene& gpuScene, const GridBuildParams& params);
    ~GridSet();  // waits for builds still running

    // One grid: the CPU build (kept: lookup variants are made from it), its GPU copy, its numbers.
    struct Entry {
        std::unique_ptr<UniformGrid> uniform;
        std::unique_ptr<AdaptiveGrid> adaptive;
        std::unique_ptr<GpuGrid> gpu;
        double buildMs = 0;
        uint64_t cells = 0, refs = 0, bytes = 0;  // cells (uniform) or voxels (adaptive), references, GPU bytes
        std::string params;                        // what it was built with
        std::string summary;                       // the build's statistics, multi-line
    };
    // Builds kind now, on this thread, and uploads it (the grid shown first).
    void buildNow(GridKind kind);
    // Starts building kind with its current parameters on a worker thread (a running build of
    // the same kind is let finish first: its result is dropped).
    void startBuild(GridKind kind);
    // Main thread, once per frame: uploads finished builds. Returns the kinds replaced or added
    // (bit 1 << int(kind)); the caller rebinds the renderer when the grid it shows changed.
    unsigned poll();

    GpuGrid* gpu(GridKind k) { return slot(k).gpu.get(); }
    const Entry& entry(GridKind k) const { return entries_[int(k)]; }
    bool building(GridKind k) const { return jobs_[int(k)].running.valid(); }
    double buildSeconds(GridKind k) const;  // how long the running build has taken so far
    const std::string& error(GridKind k) const { return errors_[int(k)]; }  // the last failed build's
    GridBuildParams& params() { return params_; }

private:
    struct Built {
        std::unique_ptr<UniformGrid> uniform;
        std::unique_ptr<AdaptiveGrid> adaptive;
        std::string params;
    };
    struct Job {
        std::future<Built> running;
        std::chrono::steady_clock::time_point start;
        bool again = false;  // parameters changed while it ran: build once more when it ends
    };
    Entry& slot(GridKind k) { return entries_[int(k)]; }
    Built build(GridKind kind, const GridBuildParams& params) const;
    void upload(GridKind kind, Built built);
    std::string describe(GridKind kind, const GridBuildParams& p) const;

    const vk::Context& ctx_;
    const Scene& scene_;
    const GpuScene& gpuScene_;
    GridBuildParams params_;
    Entry entries_[2];
    Job jobs_[2];
    std::string errors_[2];
};

}  // namespace gt::app
