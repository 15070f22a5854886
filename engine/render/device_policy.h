#pragma once
// Device policy: the one place where gridtrace decides, per device, which grid it builds and
// how it traces when the user does not say. Each default carries its reason and where it was
// measured (docs/benchmarks.md, docs/tried-and-removed.md). The CLI (render, bench) resolves its
// flags on top of these; nothing else in the program picks a device default.
#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/gpu_grid.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace gt {

// The grid `--grid auto` builds for this scene on this device.
GridKind defaultGrid(const vk::Context& ctx, const Scene& scene);
// Build parameters of each grid on this device.
GridBuildOptions defaultUniformBuild(const vk::Context& ctx);
AdaptiveBuildOptions defaultAdaptiveBuild(const vk::Context& ctx);
// Trace options for a grid kind, with or without shadow rays, on this device (image size 512²).
// `sampled`: the frame draws several samples a pixel (soft shadows of more than one sample,
// multi-sampling).
TraceOptions defaultTraceOptions(const vk::Context& ctx, GridKind grid, bool shadows, bool sampled = false);
// The method as the paper describes it: interleaved persistent workgroups that cache the grid's
// lookup data in shared memory (the adaptive grid then uses the tree lookup, whose start nodes
// are what it caches). A named configuration for the benchmark, not a default.
TraceOptions methodTraceOptions(const vk::Context& ctx, GridKind grid, bool shadows);

}  // namespace gt
