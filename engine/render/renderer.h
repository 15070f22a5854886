#pragma once
// The renderer owns the GPU copy of a scene and its grid, the trace pipeline for the current
// options, and the output buffers. Per frame it only writes the frame parameters and submits a
// command buffer recorded once per option change: nothing is allocated or created per frame.
#include <cstdint>
#include <string>
#include <vector>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "shared/layout.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace gt {

struct TraceOptions {
    uint32_t width = 512, height = 512;
    bool shadows = true;
    bool sharedCache = true;     // occupancy bits in shared memory
    bool persistent = true;      // fixed set of workgroups, interleaved tiles; false: one per tile
    uint32_t groupsX = 0, groupsY = 0;  // persistent workgroups; 0 = chosen from the device
    uint32_t sharedBytes = 0;    // shared-memory budget for the cache; 0 = default, capped by the device
    uint32_t macroShift = 2;     // occupancy blocks of 2^shift cells per axis
    int blockSkip = -1;          // cross empty blocks in one step: 1 on, 0 off, -1 default (on: faster on lavapipe and the GPU)
    uint32_t refsPerIter = 0;    // triangle refs per loop iteration (1..4); 0 = default (1, measured)
    bool inlineTriangles = true; // each reference carries a copy of its triangle (where it fits)
    int flatLoop = -1;           // loop shape: 1 flat (if-if), 0 or -1 nested, 2 lean (uniform grid only:
                                 // textbook control flow over the same cells; the app's GPU default)
    uint32_t mailbox = 0;        // triangles a ray remembers as tested, 0 (off), 4 or 8
    bool eagerCells = false;     // uniform grid: load each cell's range together with its block's bit
    bool preciseShear = true;    // triangle test: sheared vertices unfused (false: the driver may fuse them)
    bool lateBary = false;       // barycentrics once for the hit after the walk (false: for every hit found)
    bool voxelLinks = false;     // adaptive grid: cross faces with a single neighbour without a lookup
    bool emptyRadii = false;     // uniform grid: cross the cube of empty blocks around a block in one step
                                 // (needs block skipping; not with the shared-memory cache, which holds bits)
    bool baseline = false;       // run the yardstick kernel (shaders/baseline.comp) instead: a textbook
                                 // uniform-grid tracer, primary rays, one workgroup per tile
    bool baselineWoop = false;   // baseline kernel: the watertight test instead of Moller-Trumbore
    bool dumpHits = false;       // keep per-pixel t and triangle index
    bool countStats = false;     // count rays, cells visited, triangles tested
    bool treeLookup = false;     // adaptive grid: descend the split tree, else the per-sub-voxel map where
                                 // the build made one (faster on the H200: bunny +6 %)
    float ambient = 0.12f;
    bool operator==(const TraceOptions&) const = default;
};

class Renderer {
public:
    Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid& grid);
    Renderer(const vk::Context& ctx, const Scene& scene, const AdaptiveGrid& grid);

    // Applies options: rebuilds the pipeline, command buffer and output buffers as needed.
    void setOptions(const TraceOptions& options);
    const TraceOptions& options() const { return opt_; }

    // Renders one frame and returns its GPU time in milliseconds (timestamp queries).
    // On llvmpipe, pixels past its loop-iteration limit are detected: a persistent schedule
    // then falls back to one workgroup per tile (with a warning on stderr) and renders again;
    // if pixels still fail, gt::Error names the limit.
    double render(const Camera& camera);
    bool loopGuarded() const { return loopGuard_ != 0; }

    std::vector<uint32_t> readColor() const;     // RGBA8 per pixel, row 0 = top
    std::vector<float> readHitT() const;         // needs dumpHits
    std::vector<uint32_t> readHitPrim() const;   // needs dumpHits
    gpu::TraceCounters readCounters() const;     // needs countStats

    // The schedule in force: workgroups, tiles, shared-memory cache level.
    uint32_t groupsX() const { return groupsX_; }
    uint32_t groupsY() const { return groupsY_; }
    uint32_t sharedWords() const { return sharedWords_; }
    uint32_t occupancyShift() const { return occ_.shift; }
    bool emptyRadiiInUse() const { return !occ_.radii.empty(); }
    std::string describe() const;
    // The driver compiler's statistics of the trace pipeline (registers, ...), where offered.
    std::string pipelineStats() const { return vk::pipelineStatistics(ctx_, pipeline_.get()); }

private:
    Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid* uniform, const AdaptiveGrid* adaptive);
    void rebuild();
    void buildLookupCache(uint32_t budgetWords);
    double submitFrame(const Camera& camera);

    const vk::Context& ctx_;
    const UniformGrid* uniform_ = nullptr;    // exactly one of the two grids is set
    const AdaptiveGrid* adaptive_ = nullptr;
    uint32_t numTriangles_ = 0;
    glm::dvec3 light_{0}, origin_{0};  // world light and the scene's local origin (scene.h)
    TraceOptions opt_;
    bool built_ = false;

    Occupancy occ_;                        // uniform: occupancy bits; adaptive: coarse start nodes
                                           // in occ_.words, blocks/shift as for occupancy
    uint32_t groupsX_ = 1, groupsY_ = 1, sharedWords_ = 1;
    uint32_t loopGuard_ = 0;

    vk::Buffer frameUbo_, triangles_, cellStart_, refs_, occupancy_, materials_, voxels_, tree_, voxelMap_, refTris_, voxelLinks_;
    bool refTrisAvailable_ = false;
    vk::Buffer color_, hitT_, hitPrim_, counters_;
    vk::UniqueDescriptorSetLayout setLayout_;
    vk::UniquePipelineLayout pipelineLayout_;
    vk::UniqueDescriptorPool descriptorPool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
    vk::UniqueShaderModule module_, baselineModule_;
    vk::UniquePipeline pipeline_;
    vk::UniqueCommandPool cmdPool_;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    vk::UniqueFence fence_;
    vk::GpuTimer timer_;
};

}  // namespace gt
