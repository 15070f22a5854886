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

// What a frame traces and how. The defaults are the plain configuration; which of these a
// device runs fastest is decided in one place, gt::defaultTraceOptions (render/device_policy.h).
struct TraceOptions {
    uint32_t width = 512, height = 512;
    bool shadows = true;         // one shadow ray per lit primary hit
    bool persistent = false;     // fixed set of workgroups dealt the tiles interleaved; false: one per tile
    uint32_t groupsX = 0, groupsY = 0;  // persistent workgroups; 0 = chosen from the device
    bool sharedCache = false;    // the grid's lookup data in shared memory (uniform grid: occupancy bits;
                                 // adaptive grid with the tree lookup: descent start nodes; the map
                                 // lookup reads none, so there it has no effect)
    bool emptyRadii = false;     // uniform grid: cross the cube of empty blocks around a block in one step
                                 // (not with the shared-memory cache, which holds bits)
    bool treeLookup = false;     // adaptive grid: descend the split tree, else the per-sub-voxel map where
                                 // the build made one
    bool inlineTriangles = true; // each reference carries a copy of its triangle (where it fits)
    bool baseline = false;       // run the yardstick kernel (shaders/baseline.comp) instead: a textbook
                                 // uniform-grid tracer, primary rays, one workgroup per tile
    bool baselineWoop = false;   // baseline kernel: the watertight test instead of Moller-Trumbore
    bool dumpHits = false;       // keep per-pixel t and triangle index
    bool countStats = false;     // count rays, cells visited, triangles tested
    bool tileOwners = false;     // record which workgroup shaded each tile (readTileOwners)
    float ambient = 0.12f;
    // Where a shadow ray starts (every mode skips the triangle it leaves): the robust offset
    // (Wächter & Binder, shading.glsl offsetRay), a fixed distance along the normal of
    // offsetEpsilon times the scene's box diagonal, or the hit point itself. The accuracy sweep
    // measures each; the renderer uses the robust offset.
    enum class ShadowOffset { Robust, Fixed, None };
    ShadowOffset shadowOffset = ShadowOffset::Robust;
    float offsetEpsilon = 1e-4f;  // ShadowOffset::Fixed: fraction of the scene box diagonal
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
    // then falls back to one workgroup per tile (scheduleFellBack() reports it, and options()
    // shows the schedule in force) and renders again; if pixels still fail, gt::Error names
    // the limit.
    double render(const Camera& camera);
    bool loopGuarded() const { return loopGuard_ != 0; }
    bool scheduleFellBack() const { return scheduleFellBack_; }

    std::vector<uint32_t> readColor() const;     // RGBA8 per pixel, row 0 = top
    std::vector<float> readHitT() const;         // needs dumpHits
    std::vector<uint32_t> readHitPrim() const;   // needs dumpHits
    gpu::TraceCounters readCounters() const;     // needs countStats
    // Per tile (row-major, tilesX x tilesY) the workgroup that shaded it, as (x, y); needs tileOwners.
    std::vector<glm::uvec2> readTileOwners() const;

    // The schedule in force: workgroups, shared-memory cache size, lookup data.
    uint32_t groupsX() const { return groupsX_; }
    uint32_t groupsY() const { return groupsY_; }
    bool sharedCacheInUse() const { return sharedCacheInUse_; }
    uint32_t sharedWords() const { return sharedWords_; }
    uint32_t occupancyShift() const { return occ_.shift; }
    bool emptyRadiiInUse() const { return !occ_.radii.empty(); }
    bool emptySkippingInUse() const { return uniform_ && skipEmpty_; }
    std::string describe() const;
    // The driver compiler's statistics of the trace pipeline (registers, ...), where offered.
    std::string pipelineStats() const { return vk::pipelineStatistics(ctx_, pipeline_.get()); }

private:
    Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid* uniform, const AdaptiveGrid* adaptive);
    // Construction, in order: scene and grid buffers, descriptor and pipeline layouts, command objects.
    std::vector<glm::vec4> uploadTriangles(const Scene& scene);
    void uploadGrid();
    void uploadInlineTriangles(const std::vector<glm::vec4>& triangles);
    void createLayouts();
    void createCommandObjects();
    // Per option change, in order: lookup data and schedule, outputs, descriptors, pipeline, commands.
    void rebuild();
    void buildLookupData();
    void buildStartNodes(uint32_t maxWords);
    void chooseSchedule();
    void writeDescriptors();
    void createPipeline();
    void recordCommands();
    double submitFrame(const Camera& camera);

    const vk::Context& ctx_;
    const UniformGrid* uniform_ = nullptr;    // exactly one of the two grids is set
    const AdaptiveGrid* adaptive_ = nullptr;
    uint32_t numTriangles_ = 0;
    glm::vec3 light_{0};
    float sceneDiagonal_ = 0;  // the scene box's diagonal (the fixed shadow-ray offset's unit)
    TraceOptions opt_;
    bool built_ = false;

    Occupancy occ_;                        // uniform: occupancy bits; adaptive: coarse start nodes
                                           // in occ_.words, blocks/shift as for occupancy
    uint32_t groupsX_ = 1, groupsY_ = 1, sharedWords_ = 1;
    bool sharedCacheInUse_ = false;
    double emptyBlockFraction_ = 0;        // uniform grid: blocks without triangles
    bool skipEmpty_ = true;                // uniform grid: empty cells check their block (kSpecSkipEmpty)
    uint32_t loopGuard_ = 0;
    bool scheduleFellBack_ = false;

    vk::Buffer frameUbo_, triangles_, cellStart_, refs_, occupancy_, materials_, voxels_, tree_, voxelMap_, refTris_;
    bool refTrisAvailable_ = false;
    vk::Buffer color_, hitT_, hitPrim_, counters_, tileOwners_;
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
