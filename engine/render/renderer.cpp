#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "baseline.comp.spv.h"
#include "render/trace_layout.h"
#include "trace.comp.spv.h"
#include "vk/check.h"

namespace gt {

namespace {

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return a > 1 ? (v + a - 1) / a * a : v; }

}  // namespace

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid& grid)
    : Renderer(ctx, std::make_unique<GpuScene>(ctx, scene), &grid, nullptr) {}

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const AdaptiveGrid& grid)
    : Renderer(ctx, std::make_unique<GpuScene>(ctx, scene), nullptr, &grid) {}

Renderer::Renderer(const vk::Context& ctx, std::unique_ptr<GpuScene> ownScene, const UniformGrid* uniform,
                   const AdaptiveGrid* adaptive)
    : ctx_(ctx), ownScene_(std::move(ownScene)), timer_(ctx, kFrameSlots) {
    ownGrid_ = uniform ? std::make_unique<GpuGrid>(ctx, *ownScene_, *uniform)
                       : std::make_unique<GpuGrid>(ctx, *ownScene_, *adaptive);
    scene_ = ownScene_.get();
    grid_ = ownGrid_.get();
    init();
}

Renderer::Renderer(const vk::Context& ctx, const GpuScene& scene, GpuGrid& grid)
    : ctx_(ctx), scene_(&scene), grid_(&grid), timer_(ctx, kFrameSlots) {
    init();
}

Renderer::~Renderer() = default;

// What does not depend on the options: per-slot buffers, set layouts, the frame set, shader
// modules, the headless command buffer and fence.
void Renderer::init() {
    // llvmpipe ends all loops of an invocation after 65535 iterations in total; guard below it.
    if (ctx_.deviceName().find("llvmpipe") != std::string::npos) loopGuard_ = 65535 - 2048;

    // Per frame slot: frame parameters (uniform, host-written) and counters (device, with a host copy).
    const VkPhysicalDeviceLimits& lim = ctx_.limits();
    uboStride_ = alignUp(sizeof(gpu::FrameParams), lim.minUniformBufferOffsetAlignment);
    counterStride_ = alignUp(sizeof(gpu::TraceCounters), lim.minStorageBufferOffsetAlignment);
    frameUbo_ = vk::createBuffer(ctx_, uboStride_ * kFrameSlots, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                 vk::MemoryUse::Upload, "frame parameters");
    counters_ = vk::createStorageBuffer(ctx_, nullptr, counterStride_ * kFrameSlots, "counters");
    countersHost_ = vk::createBuffer(ctx_, sizeof(gpu::TraceCounters) * kFrameSlots, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                     vk::MemoryUse::Readback, "counters readback");
    std::memset(countersHost_.mapped, 0, sizeof(gpu::TraceCounters) * kFrameSlots);

    // Two sets (shared/layout.h): the frame's, allocated here, and the grid's, which each
    // GpuGrid allocates per lookup variant from an identically defined layout.
    frameLayout_ = createTraceSetLayout(ctx_, gpu::kSetFrame);
    gridLayout_ = createTraceSetLayout(ctx_, gpu::kSetGrid);
    VkDescriptorSetLayout layouts[2] = {frameLayout_.get(), gridLayout_.get()};
    static_assert(gpu::kSetFrame == 0 && gpu::kSetGrid == 1);
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    plci.setLayoutCount = 2;
    plci.pSetLayouts = layouts;
    VkPipelineLayout pl;
    VK_CHECK(vkCreatePipelineLayout(ctx_.device(), &plci, nullptr, &pl));
    pipelineLayout_ = vk::UniquePipelineLayout(ctx_.device(), pl);
    framePool_ = createTracePool(ctx_, gpu::kSetFrame, 1);
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dsai.descriptorPool = framePool_.get();
    dsai.descriptorSetCount = 1;
    dsai.pSetLayouts = frameLayout_.ptr();
    VK_CHECK(vkAllocateDescriptorSets(ctx_.device(), &dsai, &frameSet_));

    module_ = vk::createShaderModule(ctx_, gt_spv_trace_comp, sizeof(gt_spv_trace_comp));
    baselineModule_ = vk::createShaderModule(ctx_, gt_spv_baseline_comp, sizeof(gt_spv_baseline_comp));

    // render(): our own command pool, one command buffer, one fence.
    cmdPool_ = vk::createCommandPool(ctx_);
    vk::allocateCommandBuffers(ctx_, cmdPool_.get(), 1, &cmd_);
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence f;
    VK_CHECK(vkCreateFence(ctx_.device(), &fci, nullptr, &f));
    fence_ = vk::UniqueFence(ctx_.device(), f);
}

void Renderer::setGrid(GpuGrid& grid) {
    grid_ = &grid;
    if (prepared_) apply();
}

void Renderer::prepareFor(GpuGrid& grid) {
    if (!prepared_ || &grid == grid_) return;
    GpuGrid* shown = grid_;
    grid_ = &grid;
    try {
        apply();
    } catch (...) {
        grid_ = shown;
        apply();
        throw;
    }
    grid_ = shown;
    apply();
}

void Renderer::prepare(const TraceOptions& options) {
    TraceOptions o = options;
    if (o.baseline) {
        // The yardstick kernel: uniform grid, one workgroup per tile, no cache.
        o.persistent = false;
        o.sharedCache = false;
    }
    if (o.traceOnly) {
        // The camera ray's t and triangle are the frame's output.
        o.shadows = false;
        o.dumpHits = true;
    }
    if (prepared_ && o == requested_) return;
    requested_ = o;
    opt_ = o;
    scheduleFellBack_ = false;
    // llvmpipe's loop budget is per invocation: a persistent invocation shades many tiles, and a
    // pixel of many light or camera samples can spend more than the guard's margin (2048
    // iterations) between two checks, so tiles would end unshaded without a report. One
    // workgroup per tile then.
    if (loopGuard_ && opt_.persistent && effects().softShadows && lightSamples() > 1) opt_.persistent = false;
    if (loopGuard_ && opt_.persistent && effects().multiSample) opt_.persistent = false;
    if (opt_.persistent != o.persistent) scheduleFellBack_ = true;
    apply();
}

// The options in force (opt_) on the current grid: lookup data, schedule, outputs, pipeline.
void Renderer::apply() {
    if (opt_.baseline && grid_->kind() != GridKind::Uniform)
        throw Error("the baseline tracer walks the uniform grid only");
    if (opt_.width == 0 || opt_.height == 0) throw Error("image size must be at least 1x1");
    if (opt_.debugView >= gpu::kViewCount) throw Error("unknown debug view " + std::to_string(opt_.debugView));
    lookup_ = &grid_->lookup(opt_.sharedCache, opt_.emptyRadii, opt_.treeLookup);
    // The baseline kernel reads triangles through the references only.
    inlineTris_ = opt_.inlineTriangles && !opt_.baseline && grid_->inlineTrianglesAvailable();
    gridSet_ = grid_->descriptorSet(*lookup_, inlineTris_);
    // The texel views where every array fits one (the baseline kernel reads storage buffers).
    texelLoads_ = opt_.texelLoads && !opt_.baseline && grid_->texelLoadsAvailable(*lookup_, inlineTris_) &&
                  sceneFitsTexelViews();
    scheduleFor({opt_.width, opt_.height}, groupsX_, groupsY_);
    ensureOutputs();
    selectPipeline();
    // What a failed headless frame names (out of memory, device lost, a hang).
    dispatchWhat_ = "trace dispatch (" + std::to_string(opt_.width) + "x" + std::to_string(opt_.height) + " pixels, grid " +
                    std::to_string(grid_->bytes() >> 20) + " MiB)";
    prepared_ = true;
}

// Workgroups for an image of this size: persistent ones (a few per compute unit, laid out in
// the tiles' aspect ratio, or as asked), else one per tile.
void Renderer::scheduleFor(VkExtent2D extent, uint32_t& gx, uint32_t& gy) const {
    const uint32_t tilesX = (extent.width + gpu::kTileSize - 1) / gpu::kTileSize;
    const uint32_t tilesY = (extent.height + gpu::kTileSize - 1) / gpu::kTileSize;
    if (opt_.persistent) {
        if (opt_.groupsX && opt_.groupsY) {
            gx = opt_.groupsX;
            gy = opt_.groupsY;
        } else {
            const uint32_t units = ctx_.computeUnits() ? ctx_.computeUnits() : 16;
            const uint32_t total = units * 16;
            const double aspect = double(tilesX) / double(tilesY);
            gx = std::max(1u, uint32_t(std::lround(std::sqrt(total * aspect))));
            gy = std::max(1u, (total + gx - 1) / gx);
        }
        gx = std::min(gx, tilesX);
        gy = std::min(gy, tilesY);
    } else {
        gx = tilesX;
        gy = tilesY;
    }
    const auto& maxCount = ctx_.limits().maxComputeWorkGroupCount;
    if (gx > maxCount[0] || gy > maxCount[1])
        throw Error("image needs " + std::to_string(gx) + "x" + std::to_string(gy) +
                    " workgroups, more than maxComputeWorkGroupCount (" + std::to_string(maxCount[0]) + "x" +
                    std::to_string(maxCount[1]) + "); use persistent workgroups");
}

// The colour image and the optional per-pixel and per-tile outputs, and the frame set that
// binds them: made again only when their size or kind changes.
void Renderer::ensureOutputs() {
    const OutputKey key{opt_.width, opt_.height, opt_.dumpHits, opt_.tileOwners, opt_.accumulate};
    if (color_.image && key == outputKey_) return;
    if (color_.image) VK_CHECK(vkDeviceWaitIdle(ctx_.device()));  // frames in flight may still use them
    const VkDeviceSize pixels = VkDeviceSize(opt_.width) * opt_.height;
    const VkDeviceSize tiles = VkDeviceSize((opt_.width + 7) / 8) * ((opt_.height + 7) / 8);
    // RGBA8 for blits and copies, written through an r32ui view (packColor's bits, exactly).
    // Between frames it rests in TRANSFER_SRC_OPTIMAL (record() moves it to GENERAL and back).
    color_ = vk::createImage(ctx_, opt_.width, opt_.height, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R32_UINT,
                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, "color");
    hitT_ = vk::createStorageBuffer(ctx_, nullptr, opt_.dumpHits ? pixels * 4 : 16, "hit distances");
    hitPrim_ = vk::createStorageBuffer(ctx_, nullptr, opt_.dumpHits ? pixels * 4 : 16, "hit triangles");
    tileOwners_ = vk::createStorageBuffer(ctx_, nullptr, opt_.tileOwners ? tiles * 4 : 16, "tile owners");
    accum_ = vk::createStorageBuffer(ctx_, nullptr, opt_.accumulate ? pixels * sizeof(glm::vec4) : 16, "accumulated colour");
    outputKey_ = key;
    writeFrameSet();
}

// What each buffer binding of the frame set binds.
void Renderer::frameBuffers(const vk::Buffer* bufs[gpu::kBindingCount]) const {
    bufs[gpu::kBindingFrame] = &frameUbo_;
    bufs[gpu::kBindingTriangles] = &scene_->triangles();
    bufs[gpu::kBindingMaterials] = &scene_->materials();
    bufs[gpu::kBindingHitT] = &hitT_;
    bufs[gpu::kBindingHitPrim] = &hitPrim_;
    bufs[gpu::kBindingCounters] = &counters_;
    bufs[gpu::kBindingTileOwners] = &tileOwners_;
    bufs[gpu::kBindingNormals] = &scene_->cornerNormals();
    bufs[gpu::kBindingTexCoords] = &scene_->texCoords();
    bufs[gpu::kBindingTexels] = &scene_->texels();
    bufs[gpu::kBindingLightTris] = &scene_->lightTriangles();
    bufs[gpu::kBindingAccum] = &accum_;
}

// The scene's arrays the frame set also binds as texel views fit one each, and the triangles
// are bound whole.
bool Renderer::sceneFitsTexelViews() const {
    if (scene_->triChunkShift() != 0) return false;
    const vk::Buffer* bufs[gpu::kBindingCount] = {};
    frameBuffers(bufs);
    return texelViewsFit(ctx_, bufs);
}

void Renderer::writeFrameSet() {
    const vk::Buffer* bufs[gpu::kBindingCount] = {};
    frameBuffers(bufs);
    VkDescriptorBufferInfo infos[gpu::kBindingCount];
    VkDescriptorImageInfo image{VK_NULL_HANDLE, color_.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    VkWriteDescriptorSet writes[gpu::kBindingCount];
    uint32_t n = 0;
    for (const gpu::BindingDecl& b : gpu::kBindings) {
        if (b.set != gpu::kSetFrame) continue;
        VkWriteDescriptorSet& w = writes[n];
        w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = frameSet_;
        w.dstBinding = b.binding;
        w.descriptorCount = 1;
        w.descriptorType = traceDescriptorType(b.type);
        if (b.type == gpu::BindingType::StorageImage) {
            w.pImageInfo = &image;
        } else if (b.type == gpu::BindingType::UniformTexel) {
            // A texel view of the scene buffer its storage binding names (kTexelBindings), made
            // once: the scene does not change.
            const gpu::TexelBindingDecl& t = *gpu::texelBinding(b.binding);
            if (!frameViews_[b.binding]) frameViews_[b.binding] = createTexelView(ctx_, *bufs[t.source], t);
            w.pTexelBufferView = frameViews_[b.binding].ptr();
        } else {
            // Dynamic bindings see one slot's part; the offset picks the slot. The triangles'
            // first chunk where they are bound in chunks.
            const VkDeviceSize range = b.binding == gpu::kBindingFrame       ? sizeof(gpu::FrameParams)
                                       : b.binding == gpu::kBindingCounters  ? sizeof(gpu::TraceCounters)
                                       : b.binding == gpu::kBindingTriangles ? triangleChunkRange(0)
                                                                             : VK_WHOLE_SIZE;
            infos[n] = {bufs[b.binding]->get(), 0, range};
            w.pBufferInfo = &infos[n];
        }
        ++n;
    }
    vkUpdateDescriptorSets(ctx_.device(), n, writes, 0, nullptr);

    writeChunkSlots(ctx_, frameSet_, gpu::kBindingTriChunks, gpu::kTriChunkSlots, scene_->triangles(),
                    sizeof(glm::vec4), scene_->triChunkShift());
}

VkDeviceSize Renderer::triangleChunkRange(uint32_t c) const {
    return chunkRange(scene_->triangles().size, sizeof(glm::vec4), scene_->triChunkShift(), c);
}

// The pipeline variant for the options in force (specialization constants, shared/layout.h),
// compiled on first use and kept.
void Renderer::selectPipeline() {
    vk::SpecConstants spec;
    spec.set(gpu::kSpecShadows, opt_.shadows);
    spec.set(gpu::kSpecSharedCache, lookup_->sharedCache);
    spec.set(gpu::kSpecPersistent, opt_.persistent);
    spec.set(gpu::kSpecDumpHits, opt_.dumpHits);
    spec.set(gpu::kSpecCountStats, opt_.countStats);
    spec.set(gpu::kSpecSharedWords, lookup_->sharedWords);
    spec.set(gpu::kSpecLoopGuard, loopGuard_);
    spec.set(gpu::kSpecGridKind, grid_->kind() == GridKind::Uniform ? gpu::kGridUniform : gpu::kGridAdaptive);
    spec.set(gpu::kSpecTreeLookup, lookup_->treeLookup);
    spec.set(gpu::kSpecTraceOnly, opt_.traceOnly && !opt_.baseline);
    spec.set(gpu::kSpecInlineTris, inlineTris_);
    spec.set(gpu::kSpecTexelLoads, texelLoads_);
    spec.set(gpu::kSpecRefChunkShift, grid_->refChunkShift());
    spec.set(gpu::kSpecTriChunkShift, scene_->triChunkShift());
    spec.set(gpu::kSpecCellChunkShift, grid_->cellChunkShift());
    spec.set(gpu::kSpecEmptyRadii, !lookup_->occ.radii.empty());
    spec.set(gpu::kSpecBaselineWoop, opt_.baselineWoop);
    spec.set(gpu::kSpecTileOwners, opt_.tileOwners);
    spec.set(gpu::kSpecAccumulate, opt_.accumulate && !opt_.traceOnly);
    spec.set(gpu::kSpecSkipEmpty, lookup_->skipEmpty);
    spec.set(gpu::kSpecDebugView, opt_.baseline ? gpu::kViewShaded : opt_.debugView);
    const EffectSet fx = effects();
    spec.set(gpu::kSpecEffects, opt_.baseline ? 0u : fx.bits());
    spec.set(gpu::kSpecMaxDepth, opt_.baseline ? 0u : fx.maxDepth);
    spec.set(gpu::kSpecLightSamples, opt_.baseline ? 1u : lightSamples());
    spec.set(gpu::kSpecLightCount, opt_.baseline ? 0u : lightCount());
    spec.set(gpu::kSpecSpp, opt_.baseline || !fx.multiSample ? 1u : std::min<uint32_t>(opt_.spp, gpu::kMaxSpp));
    spec.set(gpu::kSpecOffsetMode, opt_.shadowOffset == TraceOptions::ShadowOffset::Fixed  ? gpu::kOffsetFixed
                                   : opt_.shadowOffset == TraceOptions::ShadowOffset::None ? gpu::kOffsetNone
                                                                                           : gpu::kOffsetRobust);
    std::vector<uint32_t> key = spec.key();
    key.insert(key.begin(), opt_.baseline ? 1u : 0u);
    auto it = pipelines_.find(key);
    if (it == pipelines_.end())
        it = pipelines_
                 .emplace(std::move(key), vk::createComputePipeline(ctx_, pipelineLayout_.get(),
                                                                    opt_.baseline ? baselineModule_.get() : module_.get(), spec))
                 .first;
    pipeline_ = it->second.get();
}

// Light i of a frame: its kind bits and vectors, a point moved into the local frame in double (a
// direction and an area light's edges are the same in both). Without soft shadows an area light
// shines as a point at its centre.
void Renderer::packLight(const Light& l, bool softShadows, uint32_t i, gpu::FrameParams& fp) const {
    uint32_t kind = l.directional ? gpu::kLightDirectional : gpu::kLightPoint;
    glm::dvec3 v = l.directional ? glm::normalize(l.direction) : l.centre() - scene_->origin();
    if (softShadows && l.area == AreaShape::Sphere) {
        kind = gpu::kLightSphere;
        fp.lightEdgeU[i] = glm::vec4(0.0f, 0.0f, 0.0f, float(l.radius));
    } else if (softShadows && l.area == AreaShape::Rect) {
        kind = gpu::kLightRect;
        v = l.position - scene_->origin();
        fp.lightEdgeU[i] = glm::vec4(glm::vec3(l.edgeU), 0.0f);
        fp.lightEdgeV[i] = glm::vec4(glm::vec3(l.edgeV), 0.0f);
    }
    fp.lights[i] = glm::vec4(glm::vec3(v), float(l.intensity));
    fp.lightInfo.y |= kind << (2u * i);
}

gpu::FrameParams Renderer::frameParams(const Camera& camera, VkExtent2D extent, uint32_t gx, uint32_t gy,
                                       uint32_t accumulated) const {
    const Camera::Basis b = camera.basis(extent.width, extent.height);
    const Bounds& box = grid_->box();
    const glm::uvec3 res = grid_->res();
    const Occupancy& occ = lookup_->occ;
    gpu::FrameParams fp{};
    // Camera and grid, in the coordinates the grid was built in.
    const glm::dvec3 eye = camera.eye - scene_->origin();  // the local frame, moved in double
    fp.eye = glm::vec4(glm::vec3(eye), 0.0f);
    fp.forward = glm::vec4(glm::vec3(b.f), 1.0f / float(std::min(accumulated, gpu::kAccumulateFrames - 1u) + 1u));
    fp.right = glm::vec4(glm::vec3(b.r), 0.0f);
    fp.up = glm::vec4(glm::vec3(b.u), 0.0f);
    fp.gridMin = glm::vec4(box.lo, 0.0f);
    fp.gridMax = glm::vec4(box.hi, 0.0f);
    fp.cellSize = glm::vec4(grid_->cellSize(), 0.0f);
    fp.invCellSize = glm::vec4(glm::vec3(res) / (box.hi - box.lo), 0.0f);
    fp.gridRes = glm::uvec4(res, grid_->cellCount());
    // The lights, points moved into the local frame in double (directions are the same in both):
    // the scene's, or the one that follows the camera with the sky term (Scene::frameLights).
    // (No copy of the scene's list: this runs every frame.)
    const bool follows = scene_->lightFollowsCamera();
    Light cameraLit;
    if (follows) cameraLit.position = cameraLight(camera);
    const Light* lights = follows ? &cameraLit : scene_->lights().data();
    fp.light = glm::vec4(glm::vec3((follows ? cameraLit.position : scene_->light()) - scene_->origin()), 1.0f);
    fp.lightInfo = glm::uvec4(lightCount(), 0u,
                              glm::floatBitsToUint(follows ? float(kDefaultSky) : 0.0f), 0u);
    const EffectSet fx = effects();
    for (uint32_t i = 0; i < fp.lightInfo.x; ++i) packLight(lights[i], fx.softShadows, i, fp);
    // Emissive triangles are sampled where soft shadows and emission are both on.
    const uint32_t spp = fx.multiSample ? std::min<uint32_t>(opt_.spp, gpu::kMaxSpp) : 1u;
    fp.sampling = glm::uvec4(fx.softShadows && fx.emission ? scene_->lightTriangleCount() : 0u, opt_.seed + accumulated,
                             gpu::squareSide(lightSamples()), gpu::squareSide(spp));
    // Shading and the debug views' scales (the depth view's far distance: the grid box's far side).
    float depthRange = opt_.depthRange;
    if (!(depthRange > 0.0f)) {
        const glm::dvec3 centre = glm::dvec3(box.lo + box.hi) * 0.5;
        depthRange = float(glm::length(eye - centre) + 0.5 * glm::length(glm::dvec3(box.hi - box.lo)));
    }
    const float diagonal = scene_->bounds().empty() ? 0.0f : scene_->bounds().diagonal();
    fp.shading = glm::vec4(opt_.ambient, opt_.offsetEpsilon * diagonal, std::max(1.0f, opt_.heatScale),
                           std::max(1e-30f, depthRange));
    // Image and schedule.
    fp.image = glm::uvec4(extent.width, extent.height, (extent.width + 7) / 8, (extent.height + 7) / 8);
    fp.schedule = glm::uvec4(gx, gy, scene_->triangleCount(), uint32_t(occ.words.size()));
    fp.occupancy = glm::uvec4(occ.blocks, occ.shift);
    return fp;
}

void Renderer::record(VkCommandBuffer cmd, const Camera& camera, uint32_t slot, VkExtent2D extent,
                      uint32_t accumulated) {
    if (!prepared_) prepare(requested_);
    if (slot >= kFrameSlots) throw Error("frame slot " + std::to_string(slot) + " out of range");
    if (extent.width == 0 || extent.height == 0) extent = {opt_.width, opt_.height};
    extent = {std::min(extent.width, opt_.width), std::min(extent.height, opt_.height)};
    uint32_t gx, gy;
    scheduleFor(extent, gx, gy);
    const gpu::FrameParams fp = frameParams(camera, extent, gx, gy, accumulated);
    std::memcpy(static_cast<char*>(frameUbo_.mapped) + slot * uboStride_, &fp, sizeof(fp));
    recorded_[slot] = extent;

    // After the previous frames' reads and writes of the outputs (the window's blit, copies):
    // the colour image to GENERAL for the shader, the slot's counters from zero, tile owners
    // from an id no workgroup has.
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    ib.srcAccessMask = 0;  // after transfer reads only: an execution dependency
    ib.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    ib.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    ib.newLayout = VK_IMAGE_LAYOUT_GENERAL;
    ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    ib.image = color_.get();
    ib.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0, nullptr, 1,
                         &ib);
    vkCmdFillBuffer(cmd, counters_.get(), slot * counterStride_, sizeof(gpu::TraceCounters), 0);
    if (opt_.tileOwners) vkCmdFillBuffer(cmd, tileOwners_.get(), 0, VK_WHOLE_SIZE, 0xFFFFFFFFu);
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);

    // The dispatch between the slot's timestamps.
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    const VkDescriptorSet sets[2] = {frameSet_, gridSet_};
    const uint32_t offsets[2] = {uint32_t(slot * uboStride_), uint32_t(slot * counterStride_)};  // binding order
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout_.get(), 0, 2, sets, 2, offsets);
    timer_.begin(cmd, slot);
    // An execution dependency from the first timestamp to the dispatch (no memory access: it
    // should cost next to nothing on a GPU, not measured there yet), because on lavapipe a
    // barrier flushes llvmpipe's deferred work, which is where a timestamp binned into
    // the rasterizer's scene (once a render pass has bound a framebuffer, as the window's does)
    // gets its time; without it both timestamps would be taken after the dispatch.
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 0,
                         nullptr, 0, nullptr);
    vkCmdDispatch(cmd, gx, gy, 1);
    timer_.end(cmd, slot);

    // The outputs to transfer reads (the colour image back to TRANSFER_SRC_OPTIMAL for blits and
    // copies) and the host; the counters to the host copy.
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    ib.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    ib.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    ib.oldLayout = VK_IMAGE_LAYOUT_GENERAL;
    ib.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         0, 1, &mb, 0, nullptr, 1, &ib);
    const VkBufferCopy copy{slot * counterStride_, slot * sizeof(gpu::TraceCounters), sizeof(gpu::TraceCounters)};
    vkCmdCopyBuffer(cmd, counters_.get(), countersHost_.get(), 1, &copy);
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

Renderer::FrameResult Renderer::collect(uint32_t slot) {
    FrameResult r;
    r.extent = recorded_[slot];
    r.gpuMs = timer_.milliseconds(slot);
    r.loopLimited = counters(slot).loopLimited;
    if (loopGuard_ && r.loopLimited && opt_.persistent) {
        // Fewer tiles per invocation: each pixel's walk then gets the loop budget to itself.
        opt_.persistent = false;
        scheduleFellBack_ = true;
        r.fellBack = true;
        apply();
    }
    return r;
}

double Renderer::submitHeadless(const Camera& camera, uint32_t accumulated, FrameResult& result) {
    VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
    record(cmd_, camera, kHeadlessSlot, {0, 0}, accumulated);
    VK_CHECK(vkEndCommandBuffer(cmd_));
    VK_CHECK(vkResetFences(ctx_.device(), 1, fence_.ptr()));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd_;
    ctx_.submit(si, fence_.get(), dispatchWhat_.c_str());
    ctx_.waitFence(fence_.get(), dispatchWhat_.c_str());
    result = collect(kHeadlessSlot);
    return result.gpuMs;
}

double Renderer::render(const Camera& camera, uint32_t accumulated) {
    if (!prepared_) prepare(requested_);
    FrameResult r;
    double ms = submitHeadless(camera, accumulated, r);
    if (r.fellBack) ms = submitHeadless(camera, accumulated, r);
    if (loopGuard_ && r.loopLimited)
        throw Error(std::to_string(r.loopLimited) + " pixels need more loop iterations than llvmpipe allows one "
                    "invocation (65535 in total, Mesa's LP_MAX_TGSI_LOOP_ITERATIONS); their results would be wrong. "
                    "Use a finer grid (--lambda) or the adaptive grid");
    return ms;
}

std::vector<uint32_t> Renderer::readColor() const {
    std::vector<uint32_t> px(size_t(opt_.width) * opt_.height);
    vk::readImage(ctx_, color_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, opt_.width, opt_.height, px.data());
    return px;
}

std::vector<float> Renderer::readHitT() const {
    if (!opt_.dumpHits) throw Error("hit distances were not kept (dumpHits off)");
    std::vector<float> t(size_t(opt_.width) * opt_.height);
    vk::readBuffer(ctx_, hitT_, t.data(), t.size() * 4);
    return t;
}

std::vector<uint32_t> Renderer::readHitPrim() const {
    if (!opt_.dumpHits) throw Error("hit triangles were not kept (dumpHits off)");
    std::vector<uint32_t> p(size_t(opt_.width) * opt_.height);
    vk::readBuffer(ctx_, hitPrim_, p.data(), p.size() * 4);
    return p;
}

gpu::TraceCounters Renderer::readCounters() const { return counters(kHeadlessSlot); }

gpu::TraceCounters Renderer::counters(uint32_t slot) const {
    gpu::TraceCounters c{};
    std::memcpy(&c, static_cast<const char*>(countersHost_.mapped) + slot * sizeof(gpu::TraceCounters), sizeof(c));
    return c;
}

std::vector<glm::uvec2> Renderer::readTileOwners() const {
    if (!opt_.tileOwners) throw Error("tile owners were not recorded (tileOwners off)");
    const size_t tiles = size_t((opt_.width + 7) / 8) * ((opt_.height + 7) / 8);
    std::vector<uint32_t> packed(tiles);
    vk::readBuffer(ctx_, tileOwners_, packed.data(), packed.size() * 4);
    std::vector<glm::uvec2> owners(tiles);
    for (size_t i = 0; i < tiles; ++i) owners[i] = {packed[i] & 0xFFFFu, packed[i] >> 16};
    return owners;
}

EffectSet Renderer::effects() const {
    const EffectSet& scene = scene_->effects();
    const uint32_t depth = opt_.maxDepth < 0 ? scene.maxDepth : uint32_t(opt_.maxDepth);
    // Multi-sampling is called for by the options (spp > 1), not by the scene.
    const uint32_t called = scene.bits() | (opt_.spp > 1 ? gpu::kFxMultiSample : 0u) | opt_.forceEffects;
    EffectSet fx = EffectSet::fromBits(called & opt_.effects, opt_.shadows, std::min<uint32_t>(depth, 64));
    // Soft shadows sample the lights with shadow rays: nothing to sample without shadows.
    if (!opt_.shadows) fx.softShadows = false;
    return fx;
}

uint32_t Renderer::lightCount() const {
    const size_t count = scene_->lightFollowsCamera() ? 1 : scene_->lights().size();
    return uint32_t(std::min<size_t>(count, gpu::kMaxLights));
}

uint32_t Renderer::lightSamples() const {
    if (!effects().softShadows) return 1;
    const uint32_t n = opt_.lightSamples == 0 ? kDefaultLightSamples : opt_.lightSamples;
    return std::min<uint32_t>(n, gpu::kMaxLightSamples);
}

std::string Renderer::describe() const {
    std::ostringstream s;
    s << "schedule: " << (opt_.persistent ? "persistent interleaved " : "one workgroup per tile ") << groupsX_ << "x"
      << groupsY_ << " workgroups of 8x8 over " << (opt_.width + 7) / 8 << "x" << (opt_.height + 7) / 8 << " tiles";
    if (scheduleFellBack_) s << " (fell back from persistent: llvmpipe's loop limit)";
    s << "; ";
    if (!lookup_) return s.str() + "not prepared";
    const Occupancy& occ = lookup_->occ;
    const bool uniform = grid_->kind() == GridKind::Uniform;
    if (uniform) {
        char frac[32];
        std::snprintf(frac, sizeof frac, "%.1f %%", 100.0 * lookup_->emptyBlockFraction);
        s << "occupancy blocks of " << (1u << occ.shift) << "^3 cells, " << frac << " empty; ";
        s << (lookup_->skipEmpty ? (occ.radii.empty() ? "empty blocks crossed in one step" : "empty blocks crossed by radii")
                                 : "too few empty blocks to skip");
    } else if (lookup_->treeLookup)
        s << "tree lookup from " << occ.blocks.x << "x" << occ.blocks.y << "x" << occ.blocks.z << " coarse start nodes";
    else
        s << "map lookup";
    s << "; shared cache ";
    if (lookup_->sharedCache)
        s << "on (" << lookup_->sharedWords * 4 << " bytes of " << (uniform ? "occupancy bits" : "start nodes") << ")";
    else if (opt_.sharedCache) s << "off (the map lookup reads no cacheable data)";
    else s << "off";
    return s.str();
}

std::vector<std::pair<const char*, uint64_t>> Renderer::boundBytes() const {
    std::vector<std::pair<const char*, uint64_t>> out;
    out.emplace_back("triangles", scene_->triangles().size);
    out.emplace_back("materials", scene_->materials().size);
    if ((effects().bits() & gpu::kFxSmoothNormals) != 0u) out.emplace_back("normals", scene_->cornerNormals().size);
    if (!lookup_) return out;
    for (const auto& e : grid_->boundBytes(*lookup_, inlineTris_)) out.push_back(e);
    return out;
}

}  // namespace gt
