#include "render/device_policy.h"

#include <algorithm>
#include <vector>

namespace gt {

namespace {

// Where the grid choice flips: scenes whose empty space is below this fraction (an evenly
// filled box of triangles, a closed room) get the uniform grid.
constexpr double kEvenlyFilledBelow = 0.05;

// The fraction of the scene box that no triangle's bounding box touches, on a coarse lattice of
// blocks of 4^3 cells of the uniform grid at lambda 4 (the uniform walk's occupancy blocks):
// a cheap, conservative estimate of the empty space the uniform grid's empty-block skipping and
// the adaptive grid's large voxels can exploit. O(triangles + blocks).
double emptyBlockEstimate(const Scene& scene) {
    const Bounds box = scene.bounds();
    if (box.empty() || scene.triangles.empty()) return 0.0;
    const glm::uvec3 cells = gridResolution(box, scene.triangles.size(), 4.0, 1024);
    const glm::uvec3 blocks = glm::max((cells + 3u) / 4u, glm::uvec3(1));
    const glm::vec3 ext = glm::max(box.extent(), glm::vec3(1e-30f));
    const glm::vec3 scale = glm::vec3(blocks) / ext;
    std::vector<uint8_t> hit(size_t(blocks.x) * blocks.y * blocks.z, 0);
    for (const glm::uvec3& t : scene.triangles) {
        const glm::vec3 a = scene.vertices[t.x], b = scene.vertices[t.y], c = scene.vertices[t.z];
        const glm::vec3 lo = glm::min(glm::min(a, b), c) - box.lo, hi = glm::max(glm::max(a, b), c) - box.lo;
        const glm::uvec3 l = glm::min(glm::uvec3(glm::max(lo * scale, glm::vec3(0))), blocks - 1u);
        const glm::uvec3 h = glm::min(glm::uvec3(glm::max(hi * scale, glm::vec3(0))), blocks - 1u);
        for (uint32_t z = l.z; z <= h.z; ++z)
            for (uint32_t y = l.y; y <= h.y; ++y)
                for (uint32_t x = l.x; x <= h.x; ++x) hit[x + size_t(blocks.x) * (y + size_t(blocks.y) * z)] = 1;
    }
    const size_t touched = size_t(std::count(hit.begin(), hit.end(), uint8_t(1)));
    return 1.0 - double(touched) / double(hit.size());
}

}  // namespace

GridKind defaultGrid(const vk::Context& ctx, const Scene& scene) {
    (void)ctx;
    // The adaptive grid where the scene has empty space to exploit: with voxel expansion it was
    // faster in 13 of the H100 GPU suite's 15 cases and on llvmpipe on the meshes (bunny,
    // sphereflake, Sponza, teapot in a stadium, where the uniform grid exceeds llvmpipe's loop
    // limit). Evenly filled scenes (the Cornell boxes, random triangles) walk the uniform grid as
    // fast or faster on both (H100: Cornell at hagrid's camera 1.14x, random even; llvmpipe: the
    // uniform grid ahead by 4-17 %), and build it in a fraction of the time. docs/benchmarks.md.
    return emptyBlockEstimate(scene) < kEvenlyFilledBelow ? GridKind::Uniform : GridKind::Adaptive;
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
    // Voxel merging off: beside expansion it changes frames by a few per cent either way (H200
    // geometric means 0.998 primary, 1.001 with shadows; lavapipe 0.95-1.02x, the teapot with
    // shadows 1.16-1.38x) and makes builds 10-60 % longer (docs/benchmarks.md, "Voxel merging").
    o.mergeStepCost = 0.0;
    // Lattice fineness 0.5 (sub-voxels across a 10 %-quantile triangle): coarser lattices shrink
    // Sponza's map (20.8 -> 6.1 MiB at 0.33) but slow its frames on both devices (H200 2-45 %,
    // lavapipe 12 %; docs/benchmarks.md).
    o.subVoxelsPerTriangle = 0.5;
    // The per-sub-voxel map up to 2^23 sub-voxels (32 MiB): map lookups beat tree descents on
    // the H200 (bunny +6 %) and spare llvmpipe's loop budget.
    o.maxMapSubVoxels = uint64_t(1) << 23;
    return o;
}

TraceOptions defaultTraceOptions(const vk::Context& ctx, GridKind grid, bool shadows, bool sampled) {
    TraceOptions o;
    o.shadows = shadows;
    // Schedule: on a CPU driver, persistent interleaved workgroups for the uniform grid with
    // shadow rays (geometric mean of interleaved A/B runs), one workgroup per tile otherwise
    // (primary rays, and the adaptive walk, which llvmpipe runs slower inside the persistent
    // loop); on the H100 one workgroup per tile (Sponza 5,110 vs 3,281 Mrays/s persistent).
    // Frames of many samples a pixel also take one workgroup per tile on a CPU driver: llvmpipe
    // bounds the loop iterations of an invocation, and a persistent one shading many tiles of
    // such pixels would pass it (the renderer would fall back after a wasted frame).
    o.persistent = ctx.isCpu() && shadows && grid == GridKind::Uniform && !sampled;
    // Shared-memory cache off: neutral on the H100/H200, slower on llvmpipe (docs/benchmarks.md).
    o.sharedCache = false;
    // Empty radii: on GPUs (H100: +1 % geometric mean over the GPU suite, bunny +12 %), off on
    // CPU drivers (mixed).
    o.emptyRadii = !ctx.isCpu();
    // Adaptive lookup: the per-sub-voxel map where the build made one (H200: bunny +6 % over
    // the tree descent).
    o.treeLookup = false;
    // Inline triangle copies (48 bytes a reference, read in the walk's inner loop without the
    // reference indirection): on llvmpipe 11 % less CPU time a frame (geometric mean over the
    // lavapipe suite); on GPUs the copies' extra bytes cost more than the indirection saves:
    // without them 0.87x the time with primary rays and 0.91x with shadows on the H100
    // (geometric means over the GPU suite; 2-3 % slower only in the primary frames of Sponza and
    // the Cornell box at hagrid's camera), 0.88x / 0.85x on the H200, and Sponza's bound data
    // 46.9 -> 28.2 MiB (docs/benchmarks.md, runs 21 and 22).
    o.inlineTriangles = ctx.isCpu();
    // Texel views on CPU drivers: llvmpipe loads a storage buffer at per-lane offsets one lane at
    // a time, each with its own bounds check and branch, and fetches a texel buffer's texels for
    // all lanes at once: over the lavapipe suite 0.75-0.77x the frame time with shadows, 0.81-0.87x
    // primary with Mesa 22.3, 0.83x and 0.94x with Mesa 25.0, whose storage loads are faster
    // (geometric means; docs/benchmarks.md, "Texel loads"). Off on GPUs: on the H100 they cost
    // 1.04-1.10x over the GPU suite, winning only at Sponza's and the Cornell box's hagrid camera.
    o.texelLoads = ctx.isCpu();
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
