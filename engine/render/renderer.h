#pragma once
// The renderer: the trace pipeline variants and a frame's outputs, over a scene on the GPU and
// the grid a frame binds (GpuScene, GpuGrid; both grids can stay resident and a frame binds
// one). It is a component, in three steps:
//   prepare(options)        the pipeline variant (cached by its specialization constants, so
//                           toggling back is free), the grid's lookup data, the outputs;
//   record(cmd, cam, slot)  writes a frame into a command buffer the caller owns, with the
//                           slot's frame parameters, counters and timestamp pair;
//   collect(slot)           once that submission has completed (a few frames later, no stall):
//                           its GPU time and loop-guard report.
// render() is the headless helper over them (record, submit, wait, collect) that the CLI and
// the tests use. Per frame nothing is allocated and no pipeline or descriptor set is created.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/gpu_grid.h"
#include "render/gpu_scene.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "shared/layout.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/image.h"
#include "vk/pipeline.h"

namespace gt {

// What a frame traces and how. The defaults are the plain configuration; which of these a
// device runs fastest is decided in one place, gt::defaultTraceOptions (render/device_policy.h).
struct TraceOptions {
    uint32_t width = 512, height = 512;  // the output image (a recorded frame may use its top-left part)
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
    bool texelLoads = false;     // the walks and the shading read the grid's arrays and the triangles
                                 // through texel views (where each fits one view and none is bound in
                                 // chunks; else storage buffers, reported as a fallback)
    bool traceOnly = false;      // the camera ray only: t and triangle kept (as dumpHits), no shading, no
                                 // other ray (the work hagrid's kernel and a ray query time)
    bool baseline = false;       // run the yardstick kernel (shaders/baseline.comp) instead: a textbook
                                 // uniform-grid tracer, primary rays, one workgroup per tile
    bool baselineWoop = false;   // baseline kernel: the watertight test instead of Moller-Trumbore
    bool dumpHits = false;       // keep per-pixel t and triangle index
    bool countStats = false;     // count rays, cells visited, triangles tested
    bool tileOwners = false;     // record which workgroup shaded each tile (readTileOwners)
    uint32_t debugView = gpu::kViewShaded;  // what a pixel shows (gpu::kView*)
    float heatScale = 32.0f;     // heat maps: the count shown at the ramp's top
    float depthRange = 0.0f;     // depth view: the distance shown black (0 = the far side of the grid box)
    float ambient = 0.12f;
    // Where a shadow ray starts (every mode skips the triangle it leaves): the robust offset
    // (Wächter & Binder, shading.glsl offsetRay), a fixed distance along the normal of
    // offsetEpsilon times the scene's box diagonal, or the hit point itself. The accuracy sweep
    // measures each; the renderer uses the robust offset.
    enum class ShadowOffset { Robust, Fixed, None };
    ShadowOffset shadowOffset = ShadowOffset::Robust;
    float offsetEpsilon = 1e-4f;  // ShadowOffset::Fixed: fraction of the scene box diagonal
    // Effects (kFx* bits, shared/layout.h) allowed on: the renderer compiles in those of them the
    // scene calls for (GpuScene::effects()), never more. Default: all the scene calls for.
    uint32_t effects = gpu::kFxAll;
    int maxDepth = -1;           // bounces; -1: the scene's (0 without mirrors and glass)
    // Shadow-ray samples per hit on each area light (soft shadows); 0: the scene's default
    // (kDefaultLightSamples where it calls for soft shadows, else 1). A point or directional light
    // always casts one.
    uint32_t lightSamples = 0;
    // Camera rays per pixel, stratified and jittered within the pixel (multi-sample where > 1);
    // 1: one ray through the pixel centre, and no jitter code compiled in.
    uint32_t spp = 1;
    // Benchmark only: kFx* bits compiled in although the scene does not call for them, to price
    // the code of an effect a scene does not use (gridtrace bench --suite effects). 0 otherwise.
    uint32_t forceEffects = 0;
    // The random seed of the frame's samples (fixed: the same options render the same image).
    uint32_t seed = 0;
    // Progressive refinement (the window while the view rests): a frame recorded with
    // `accumulated` = n > 0 joins the running mean of the n frames before it (kBindingAccum) and
    // shows the mean; its samples are drawn with seed + n, so each frame adds new ones. Frame 0
    // restarts the mean. A per-pixel linear-colour buffer (16 bytes a pixel) is kept for it.
    bool accumulate = false;
    bool operator==(const TraceOptions&) const = default;
};

class Renderer {
public:
    // Frame slots: each has its own frame parameters, counters and timestamp pair, so that a
    // window can keep up to kFrameSlots - 1 frames in flight; render() uses kHeadlessSlot.
    static constexpr uint32_t kFrameSlots = 4;
    static constexpr uint32_t kHeadlessSlot = kFrameSlots - 1;

    // Headless use: uploads the scene and this one grid and owns them (the CPU grid must outlive
    // the renderer).
    Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid& grid);
    Renderer(const vk::Context& ctx, const Scene& scene, const AdaptiveGrid& grid);
    // Over a resident scene and grid owned by the caller, who must keep them alive (and
    // unchanged) while frames that bind them are in flight.
    Renderer(const vk::Context& ctx, const GpuScene& scene, GpuGrid& grid);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // The grid the next recorded frame binds; when the renderer is prepared its pipeline
    // variant and lookup data for the grid are selected at once (built on first use).
    void setGrid(GpuGrid& grid);
    GpuGrid& grid() const { return *grid_; }
    // Compiles (or finds) the pipeline variant and lookup data the options in force need on
    // another grid, without binding it, so that a later setGrid(grid) costs nothing.
    void prepareFor(GpuGrid& grid);
    const GpuScene& scene() const { return *scene_; }
    const vk::Context& context() const { return ctx_; }

    // Applies options: the pipeline variant (from the cache or compiled), the grid's lookup
    // data and the schedule; outputs are reallocated only when their size or kind changes, and
    // then only after waiting for the device to be idle (frames in flight may still write them).
    void prepare(const TraceOptions& options);
    void setOptions(const TraceOptions& options) { prepare(options); }
    const TraceOptions& options() const { return opt_; }  // as in force (the fallback below changes them)

    // Records one frame into cmd (outside a render pass): zeroes the slot's counters, writes the
    // slot's frame parameters (the slot's previous frame must have completed), timestamps around
    // the dispatch, and leaves the colour image in TRANSFER_SRC_OPTIMAL layout with the shader's
    // writes available to transfer reads (blit or copy). extent: the top-left part of the output to
    // trace (0 = all of it), at most the prepared size; the camera's aspect follows it.
    // accumulated (TraceOptions::accumulate): frames already in the running mean; the caller
    // restarts it (0) whenever the camera, the options, the grid or the extent changes.
    void record(VkCommandBuffer cmd, const Camera& camera, uint32_t slot, VkExtent2D extent = {0, 0},
                uint32_t accumulated = 0);
    struct FrameResult {
        double gpuMs = 0;          // the dispatch's GPU time (NaN where the device has no timestamps)
        uint32_t loopLimited = 0;  // pixels past llvmpipe's loop limit (see render())
        bool fellBack = false;     // this frame made the persistent schedule fall back (see render())
        VkExtent2D extent{0, 0};   // what the frame traced
    };
    // Reads the slot's results once its submission has completed (its fence signalled).
    FrameResult collect(uint32_t slot);
    // The size the slot's last recorded frame traced.
    VkExtent2D recordedExtent(uint32_t slot) const { return recorded_[slot]; }

    // Renders one frame headless (record, submit, wait) and returns its GPU time in
    // milliseconds (timestamp queries). On llvmpipe, pixels past its loop-iteration limit are
    // detected: a persistent schedule then falls back to one workgroup per tile
    // (scheduleFellBack() reports it, and options() shows the schedule in force) and renders
    // again; if pixels still fail, gt::Error names the limit.
    double render(const Camera& camera, uint32_t accumulated = 0);
    bool loopGuarded() const { return loopGuard_ != 0; }
    bool scheduleFellBack() const { return scheduleFellBack_; }

    // Outputs of the last headless frame (render()).
    std::vector<uint32_t> readColor() const;     // RGBA8 per pixel, row 0 = top
    std::vector<float> readHitT() const;         // needs dumpHits
    std::vector<uint32_t> readHitPrim() const;   // needs dumpHits
    gpu::TraceCounters readCounters() const;     // needs countStats
    gpu::TraceCounters counters(uint32_t slot) const;  // the slot's last collected frame
    // Per tile (row-major, tilesX x tilesY) the workgroup that shaded it, as (x, y); needs tileOwners.
    std::vector<glm::uvec2> readTileOwners() const;
    // The colour output: RGBA8 (R in the low byte), of the prepared size, in
    // VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL between frames.
    const vk::Image& colorImage() const { return color_; }

    // The schedule in force: workgroups, shared-memory cache size, lookup data.
    uint32_t groupsX() const { return groupsX_; }
    uint32_t groupsY() const { return groupsY_; }
    bool sharedCacheInUse() const { return lookup_ && lookup_->sharedCache; }
    uint32_t sharedWords() const { return lookup_ ? lookup_->sharedWords : 1; }
    uint32_t occupancyShift() const { return lookup_ ? lookup_->occ.shift : 0; }
    bool emptyRadiiInUse() const { return lookup_ && !lookup_->occ.radii.empty(); }
    bool emptySkippingInUse() const { return lookup_ && lookup_->skipEmpty; }
    bool inlineTrianglesInUse() const { return lookup_ && inlineTris_; }
    // The texel views as in force, and whether they were asked for but the arrays do not fit them.
    bool texelLoadsInUse() const { return lookup_ && texelLoads_; }
    bool texelLoadsFellBack() const { return lookup_ && opt_.texelLoads && !opt_.baseline && !texelLoads_; }
    std::string describe() const;
    // What the current frame binds and reads, per structure (name, bytes): the scene's triangles,
    // materials and normals (where read) and the grid's arrays and lookup data.
    std::vector<std::pair<const char*, uint64_t>> boundBytes() const;
    // Inline triangle copies: asked for but left out because they do not fit the device
    // (GpuGrid::inlineTrianglesAvailable); the summary line reports it as a fallback.
    bool inlineTrianglesFellBack() const {
        return opt_.inlineTriangles && !opt_.baseline && grid_ && !grid_->inlineTrianglesAvailable();
    }
    // The effect set the pipeline in force compiles in (the scene's, less what the options switched off).
    EffectSet effects() const;
    // Light samples per hit on an area light in force (TraceOptions::lightSamples resolved; 1
    // without soft shadows).
    uint32_t lightSamples() const;
    // The lights each frame shades with (kSpecLightCount): the scene's, or the one that follows
    // the camera; at most gpu::kMaxLights.
    uint32_t lightCount() const;
    // The driver compiler's statistics of the trace pipeline (registers, ...), where offered.
    std::string pipelineStats() const { return vk::pipelineStatistics(ctx_, pipeline_); }
    // Pipeline variants compiled so far (each kept for a later switch back).
    size_t pipelineVariants() const { return pipelines_.size(); }

private:
    Renderer(const vk::Context& ctx, std::unique_ptr<GpuScene> ownScene, const UniformGrid* uniform,
             const AdaptiveGrid* adaptive);
    void init();
    void apply();
    void ensureOutputs();
    void writeFrameSet();
    void frameBuffers(const vk::Buffer* bufs[gpu::kBindingCount]) const;
    bool sceneFitsTexelViews() const;
    VkDeviceSize triangleChunkRange(uint32_t c) const;  // bytes chunk c of the triangles binds
    void selectPipeline();
    void scheduleFor(VkExtent2D extent, uint32_t& gx, uint32_t& gy) const;
    // The one place a frame's parameters are filled (camera, grid, light, image, schedule).
    gpu::FrameParams frameParams(const Camera& camera, VkExtent2D extent, uint32_t gx, uint32_t gy,
                                 uint32_t accumulated) const;
    void packLight(const Light& l, bool softShadows, uint32_t i, gpu::FrameParams& fp) const;
    double submitHeadless(const Camera& camera, uint32_t accumulated, FrameResult& result);

    const vk::Context& ctx_;
    std::unique_ptr<GpuScene> ownScene_;  // headless constructors: the renderer's own copies
    std::unique_ptr<GpuGrid> ownGrid_;
    const GpuScene* scene_ = nullptr;
    GpuGrid* grid_ = nullptr;
    TraceOptions requested_, opt_;
    bool prepared_ = false;
    const GpuGrid::Lookup* lookup_ = nullptr;
    bool inlineTris_ = false;                 // the frame reads the inline triangle copies
    bool texelLoads_ = false;                 // the frame reads through texel views (kSpecTexelLoads)
    VkDescriptorSet gridSet_ = VK_NULL_HANDLE;  // lookup_'s set for inlineTris_

    uint32_t groupsX_ = 1, groupsY_ = 1;
    uint32_t loopGuard_ = 0;
    bool scheduleFellBack_ = false;

    // Per frame slot: frame parameters and counters at dynamic offsets, a host copy of the
    // counters, a timestamp pair.
    VkDeviceSize uboStride_ = 0, counterStride_ = 0;
    vk::Buffer frameUbo_, counters_, countersHost_;
    VkExtent2D recorded_[kFrameSlots] = {};
    // Outputs (reallocated when their size or kind changes).
    struct OutputKey {
        uint32_t width = 0, height = 0;
        bool dumpHits = false, tileOwners = false, accumulate = false;
        bool operator==(const OutputKey&) const = default;
    } outputKey_;
    vk::Image color_;
    vk::Buffer hitT_, hitPrim_, tileOwners_, accum_;

    vk::UniqueDescriptorSetLayout frameLayout_, gridLayout_;
    vk::UniquePipelineLayout pipelineLayout_;
    vk::UniqueDescriptorPool framePool_;
    VkDescriptorSet frameSet_ = VK_NULL_HANDLE;
    vk::UniqueBufferView frameViews_[gpu::kBindingCount];  // the frame set's texel views, by binding
    vk::UniqueShaderModule module_, baselineModule_;
    std::map<std::vector<uint32_t>, vk::UniquePipeline> pipelines_;  // by module and specialization
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    vk::GpuTimer timer_;
    std::string dispatchWhat_;  // the headless frame's description in error messages (apply())
    // render(): its own command buffer and fence.
    vk::UniqueCommandPool cmdPool_;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    vk::UniqueFence fence_;
};

}  // namespace gt
