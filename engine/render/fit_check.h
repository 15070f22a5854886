#pragma once
// Whether a scene's GPU buffers fit the device, checked twice: before the grid is built, from
// the scene (triangle count, exact) and a cheap estimate of the grid (uniform: its cells exactly
// and its references from a sample of triangles; adaptive: the smaller of the build's reference
// budget and the uniform estimate on its lattice), so that a scene the device cannot hold is
// refused in seconds rather than after a build of minutes; and after the build, with the exact
// sizes (an estimate can be wrong). Each buffer is held to the limits that bind it: one
// descriptor's range (maxStorageBufferRange; the references, the triangles and the cell starts
// are bound in chunks, so up to 1 + kRefChunkSlots, 1 + kTriChunkSlots and 1 + kCellChunkSlots
// ranges), one allocation (maxMemoryAllocationSize), 32-bit offsets, and all of them together
// to the largest device-local heap. The inline triangle copies are never
// refused: where they do not fit, the renderer leaves them out (GpuGrid::inlineTrianglesAvailable).
#include <cstdint>
#include <string>
#include <vector>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/gpu_grid.h"
#include "shared/layout.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace gt {

struct BufferNeed {
    std::string name;       // as the error names it, e.g. "grid references"
    uint64_t bytes = 0;
    uint64_t elements = 0;  // entries a 32-bit index reaches (0: not indexed past 2^32)
    bool estimated = false; // a prediction (the build decides), not the exact size
    bool chunked = false;   // bound in chunks (the references, the triangles, the cell starts), else one descriptor
    bool bound = false;     // an upper bound the build keeps to (checked before it only as part of the total)
    uint32_t slots = gpu::kRefChunkSlots;  // chunked: chunks past the first the shaders bind
};

// The buffers a build would need, before building (GridKind chooses which options apply).
std::vector<BufferNeed> predictBuffers(const Scene& scene, GridKind grid, const GridBuildOptions& uniform,
                                       const AdaptiveBuildOptions& adaptive);
// The buffers a built grid needs, exactly.
std::vector<BufferNeed> gridBuffers(const Scene& scene, const UniformGrid& grid);
std::vector<BufferNeed> gridBuffers(const Scene& scene, const AdaptiveGrid& grid);

// Throws gt::Error when a buffer passes a limit: the message names the scene, the buffer, its
// (predicted) size, the limit and the device, and what would fit. `hint` is what would fit
// ("" for none known).
void checkBuffersFit(const vk::Context& ctx, const std::string& sceneName, const std::vector<BufferNeed>& needs,
                     const std::string& hint);

// Before a build: predicts and checks, with a hint found by trying the uniform grid at smaller
// lambdas (estimates only: no build).
void checkSceneFits(const vk::Context& ctx, const Scene& scene, GridKind grid, const GridBuildOptions& uniform,
                    const AdaptiveBuildOptions& adaptive);

// Bytes of references the chunked bindings hold at most on a device of this range (chunks past
// the first: `slots`).
uint64_t chunkedRefCapacity(uint64_t maxRangeBytes, uint32_t slots = gpu::kRefChunkSlots);

}  // namespace gt
