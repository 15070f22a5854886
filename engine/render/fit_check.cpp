#include "render/fit_check.h"

#include <algorithm>
#include <cstdio>

#include "scene/effects.h"
#include "shared/layout.h"
#include "util/error.h"

namespace gt {

namespace {

constexpr uint64_t kTriangleBytes = 3 * 16;  // three vec4 a triangle
constexpr uint64_t kNormalBytes = 3 * 4;     // three packed corner normals a triangle
constexpr uint64_t kMax32 = 0xFFFFFFFFull;   // offsets and indices the shaders hold in 32 bits

std::string mib(uint64_t bytes) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / 1048576.0);
    return buf;
}

// The scene's own buffers (the same for either grid).
void sceneBuffers(const Scene& scene, std::vector<BufferNeed>& out) {
    const uint64_t n = scene.triangleCount();
    out.push_back({"triangles", n * kTriangleBytes, 3 * n, false, true, false, gpu::kTriChunkSlots});
    if (sceneEffects(scene).smoothNormals) out.push_back({"corner normals", n * kNormalBytes, 3 * n, false, false, false});
}

// Why `need` does not fit, or "" when it does.
std::string misfit(const vk::Context& ctx, const BufferNeed& need) {
    const vk::Context::BufferLimits& lim = ctx.bufferLimits();
    const uint64_t range = need.chunked ? chunkedRefCapacity(lim.storageRange, need.slots) : lim.storageRange;
    if (need.elements > kMax32)
        return std::to_string(need.elements) + " entries, past the 32-bit offsets the shaders use (" +
               std::to_string(kMax32) + ")";
    if (need.bytes > range)
        return need.chunked ? "more than " + std::to_string(1 + need.slots) + " chunks of maxStorageBufferRange (" +
                                  mib(range) + " in all)"
                            : "more than maxStorageBufferRange (" + mib(range) + ")";
    if (need.bytes > lim.allocation) return "more than maxMemoryAllocationSize (" + mib(lim.allocation) + ")";
    return "";
}

// The first misfit of a set of buffers, as the message's middle ("" when all fit).
std::string firstMisfit(const vk::Context& ctx, const std::vector<BufferNeed>& needs, bool skipBounds) {
    uint64_t total = 0;
    for (const BufferNeed& n : needs) {
        total += n.bytes;
        if (skipBounds && n.bound) continue;
        if (const std::string why = misfit(ctx, n); !why.empty())
            return "the " + n.name + " buffer needs " + mib(n.bytes) + (n.estimated ? " (estimated)" : n.bound ? " (at most)" : "") +
                   ", " + why;
    }
    if (total > ctx.bufferLimits().deviceLocalHeap)
        return "its buffers need " + mib(total) + " together, more than the largest device-local heap (" +
               mib(ctx.bufferLimits().deviceLocalHeap) + ")";
    return "";
}

}  // namespace

uint64_t chunkedRefCapacity(uint64_t maxRangeBytes, uint32_t slots) {
    uint64_t chunk = 4;
    while (chunk * 2 <= maxRangeBytes) chunk *= 2;
    return chunk * (1 + slots);
}

std::vector<BufferNeed> predictBuffers(const Scene& scene, GridKind grid, const GridBuildOptions& uniform,
                                       const AdaptiveBuildOptions& adaptive) {
    std::vector<BufferNeed> out;
    sceneBuffers(scene, out);
    const uint64_t n = scene.triangleCount();
    if (grid == GridKind::Uniform) {
        const UniformGridEstimate e = estimateUniformGrid(scene, uniform);
        out.push_back({"grid cells", (e.cells + 1) * 4, e.cells + 1, false, true, false, gpu::kCellChunkSlots});
        out.push_back({"grid references", e.refs * 4, e.refs, true, true, false});
        return out;
    }
    // Adaptive: the references at most the build's budget, and no more than a uniform grid as
    // fine as the lattice lists (its voxels are that lattice's cells merged).
    GridBuildOptions fine = uniform;
    fine.lambda = adaptive.latticeLambda;
    const uint64_t refs = std::min(adaptiveBudgets(n, adaptive).refs, estimateUniformGrid(scene, fine).refs);
    const uint64_t voxels = adaptiveBudgets(n, adaptive).voxels;
    out.push_back({"voxel references", refs * 4, refs, true, true, false});
    BufferNeed v{"voxels", (voxels + 1) * 16, voxels + 1, false, false, true};
    BufferNeed t{"split tree", 2 * voxels * 8, 2 * voxels, false, false, true};
    BufferNeed m{"voxel map", adaptive.maxMapSubVoxels * 4, adaptive.maxMapSubVoxels, false, false, true};
    out.insert(out.end(), {v, t, m});
    return out;
}

std::vector<BufferNeed> gridBuffers(const Scene& scene, const UniformGrid& grid) {
    std::vector<BufferNeed> out;
    sceneBuffers(scene, out);
    out.push_back({"grid cells", grid.cellStart.size() * 4ull, grid.cellStart.size(), false, true, false, gpu::kCellChunkSlots});
    out.push_back({"grid references", grid.refs.size() * 4ull, grid.refs.size(), false, true, false});
    return out;
}

std::vector<BufferNeed> gridBuffers(const Scene& scene, const AdaptiveGrid& grid) {
    std::vector<BufferNeed> out;
    sceneBuffers(scene, out);
    out.push_back({"voxel references", grid.refs.size() * 4ull, grid.refs.size(), false, true, false});
    out.push_back({"voxels", (grid.voxels.size() + 1) * 16ull, grid.voxels.size() + 1, false, false, false});
    out.push_back({"split tree", grid.tree.size() * 8ull, grid.tree.size(), false, false, false});
    out.push_back({"voxel map", grid.voxelMap.size() * 4ull, grid.voxelMap.size(), false, false, false});
    return out;
}

void checkBuffersFit(const vk::Context& ctx, const std::string& sceneName, const std::vector<BufferNeed>& needs,
                     const std::string& hint) {
    const std::string why = firstMisfit(ctx, needs, false);
    if (why.empty()) return;
    throw Error("scene '" + sceneName + "' does not fit " + ctx.deviceName() + ": " + why +
                (hint.empty() ? "; use a smaller scene" : "; " + hint));
}

void checkSceneFits(const vk::Context& ctx, const Scene& scene, GridKind grid, const GridBuildOptions& uniform,
                    const AdaptiveBuildOptions& adaptive) {
    const std::vector<BufferNeed> needs = predictBuffers(scene, grid, uniform, adaptive);
    const std::string why = firstMisfit(ctx, needs, true);
    if (why.empty()) return;
    // What would fit: the uniform grid at the largest lambda (halving) whose estimate fits.
    std::string hint;
    double lambda = grid == GridKind::Uniform ? uniform.lambda : adaptive.latticeLambda;
    for (int i = 0; i < 8 && hint.empty(); ++i) {
        lambda /= 2;
        GridBuildOptions u = uniform;
        u.lambda = lambda;
        const std::vector<BufferNeed> smaller = predictBuffers(scene, GridKind::Uniform, u, adaptive);
        char buf[96];
        std::snprintf(buf, sizeof buf, "--grid uniform --lambda %g would fit (estimated)", lambda);
        if (firstMisfit(ctx, smaller, true).empty()) hint = buf;
    }
    throw Error("scene '" + scene.name + "' does not fit " + ctx.deviceName() + " (checked before the build): " + why +
                (hint.empty() ? "; nothing smaller was found to fit: use a smaller scene" : "; " + hint));
}

}  // namespace gt
