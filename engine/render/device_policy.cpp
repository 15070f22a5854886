#include "render/device_policy.h"

namespace gt {

GridKind defaultGrid(const vk::Context& ctx, const Scene& scene) {
    (void)scene;
    // GPUs: the adaptive grid with voxel expansion was faster in 13 of the GPU suite's 15 cases on
    // the H100 (docs/benchmarks.md). CPU drivers: see docs/benchmarks.md "Defaults against the floor".
    (void)ctx;
    return GridKind::Adaptive;
}

GridBuildOptions defaultUniformBuild(const vk::Context& ctx) {
    GridBuildOptions o;
    // About lambda·N cells: 8 was fastest on the H100/H200 (Sponza, bunny), 4 on llvmpipe
    // (docs/benchmarks.md, lambda sweeps).
    o.lambda = ctx.isCpu() ? 4.0 : 8.0;
    return o;
}

AdaptiveBuildOptions defaultAdaptiveBuild(const vk::Context&) {
    AdaptiveBuildOptions o;
    // K = 6: fewer triangle tests per ray than 8 for a few more voxel steps; 3-5 lost on the H100
    // GPU suite (docs/tried-and-removed.md).
    o.maxPerVoxel = 6;
    // Refinement below K at a step priced as half a triangle test: llvmpipe with shadows 5-30 %
    // faster, H100 primary +4 % geometric mean over the GPU suite (docs/benchmarks.md).
    o.refineStepCost = 0.5;
    // Voxel expansion, 16 rounds: same hits, every GPU-suite case faster or even on the H100
    // (Sponza at hagrid's camera 6,420 -> 8,383 Mrays/s; docs/benchmarks.md).
    o.expandLayers = 16;
    // The per-sub-voxel map up to 2^23 sub-voxels (32 MiB): map lookups beat tree descents on
    // the H200 (bunny +6 %) and spare llvmpipe's loop budget.
    o.maxMapSubVoxels = uint64_t(1) << 23;
    return o;
}

TraceOptions defaultTraceOptions(const vk::Context& ctx, GridKind grid, bool shadows) {
    TraceOptions o;
    o.shadows = shadows;
    // Schedule: on a CPU driver, persistent interleaved workgroups for the uniform grid with
    // shadow rays (geometric mean of interleaved A/B runs), one workgroup per tile otherwise
    // (primary rays, and the adaptive walk, which llvmpipe runs slower inside the persistent
    // loop); on the H100 one workgroup per tile (Sponza 5,110 vs 3,281 Mrays/s persistent).
    o.persistent = ctx.isCpu() && shadows && grid == GridKind::Uniform;
    // Shared-memory cache off: neutral on the H100/H200, slower on llvmpipe (docs/benchmarks.md).
    o.sharedCache = false;
    // Empty radii: on GPUs (H100: +1 % geometric mean over the GPU suite, bunny +12 %), off on
    // CPU drivers (mixed).
    o.emptyRadii = !ctx.isCpu();
    // Adaptive lookup: the per-sub-voxel map where the build made one (H200: bunny +6 % over
    // the tree descent).
    o.treeLookup = false;
    o.inlineTriangles = true;
    return o;
}

TraceOptions methodTraceOptions(const vk::Context& ctx, GridKind grid, bool shadows) {
    TraceOptions o = defaultTraceOptions(ctx, grid, shadows);
    o.persistent = true;
    o.sharedCache = true;
    o.emptyRadii = false;                         // the cache holds occupancy bits
    o.treeLookup = grid == GridKind::Adaptive;    // the adaptive walk reads cached start nodes
    return o;
}

}  // namespace gt
