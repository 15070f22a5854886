#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "baseline.comp.spv.h"
#include "trace.comp.spv.h"
#include "vk/check.h"

namespace gt {

namespace {


// Shared-memory budget of the lookup cache: small enough that several workgroups fit per
// compute unit of a GPU, capped by the device's limit less room for the compiler's own use.
constexpr uint32_t kSharedCacheBytes = 16384;
// Uniform grid: occupancy blocks of 2^2 cells per axis (empty-space skipping), coarser only
// where the shared-memory cache needs it to fit.
constexpr uint32_t kOccupancyShift = 2;
// Uniform grid: empty cells check their block only where at least this fraction of the blocks
// is empty; below it the check costs more than the crossings save (llvmpipe, procedural Cornell
// box: no empty block, the check 12-15 % of the frame's CPU time; docs/benchmarks.md).
constexpr double kMinEmptyBlockFraction = 0.05;
// Adaptive grid with the tree lookup and no shared-memory cache: at most this many coarse
// start nodes in global memory.
constexpr uint32_t kMaxStartNodes = 1u << 20;

}  // namespace

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid& grid)
    : Renderer(ctx, scene, &grid, nullptr) {}

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const AdaptiveGrid& grid)
    : Renderer(ctx, scene, nullptr, &grid) {}

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid* uniform, const AdaptiveGrid* adaptive)
    : ctx_(ctx), uniform_(uniform), adaptive_(adaptive), timer_(ctx) {
    const std::vector<glm::vec4> tri = uploadTriangles(scene);
    uploadGrid();
    uploadInlineTriangles(tri);
    light_ = scene.lightPosition();
    sceneDiagonal_ = scene.bounds().empty() ? 0.0f : scene.bounds().diagonal();
    // llvmpipe ends all loops of an invocation after 65535 iterations in total; guard below it.
    if (ctx.deviceName().find("llvmpipe") != std::string::npos) loopGuard_ = 65535 - 2048;
    frameUbo_ = vk::createBuffer(ctx, sizeof(gpu::FrameParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                 vk::MemoryUse::Upload, "frame parameters");
    counters_ = vk::createStorageBuffer(ctx, nullptr, sizeof(gpu::TraceCounters), "counters");
    createLayouts();
    module_ = vk::createShaderModule(ctx, gt_spv_trace_comp, sizeof(gt_spv_trace_comp));
    baselineModule_ = vk::createShaderModule(ctx, gt_spv_baseline_comp, sizeof(gt_spv_baseline_comp));
    createCommandObjects();
}

// Triangles as three vec4 each, v0.w carrying the material id bits, and the materials.
// Returns the triangle array (the inline copies are made from it).
std::vector<glm::vec4> Renderer::uploadTriangles(const Scene& scene) {
    numTriangles_ = uint32_t(scene.triangles.size());
    std::vector<glm::vec4> tri(3 * size_t(numTriangles_));
    for (uint32_t i = 0; i < numTriangles_; ++i) {
        const glm::uvec3 t = scene.triangles[i];
        uint32_t mat = i < scene.materialIds.size() ? scene.materialIds[i] : 0;
        if (mat >= scene.materials.size()) mat = 0;
        float matBits;
        std::memcpy(&matBits, &mat, 4);
        tri[3 * i + 0] = glm::vec4(scene.vertices[t.x], matBits);
        tri[3 * i + 1] = glm::vec4(scene.vertices[t.y], 0.0f);
        tri[3 * i + 2] = glm::vec4(scene.vertices[t.z], 0.0f);
    }
    triangles_ = vk::createStorageBuffer(ctx_, tri.data(), tri.size() * sizeof(glm::vec4), "triangles");
    std::vector<gpu::Material> mats;
    for (const Material& m : scene.materials) mats.push_back({glm::vec4(m.albedo, 1.0f)});
    if (mats.empty()) mats.push_back({glm::vec4(0.8f)});
    materials_ = vk::createStorageBuffer(ctx_, mats.data(), mats.size() * sizeof(gpu::Material), "materials");
    return tri;
}

// The grid's arrays; the other grid's bindings get 16-byte placeholders.
void Renderer::uploadGrid() {
    if (uniform_) {
        cellStart_ = vk::createStorageBuffer(ctx_, uniform_->cellStart.data(), uniform_->cellStart.size() * 4, "grid cells");
        refs_ = vk::createStorageBuffer(ctx_, uniform_->refs.data(), uniform_->refs.size() * 4, "grid references");
        voxels_ = vk::createStorageBuffer(ctx_, nullptr, 16, "voxels (unused)");
        tree_ = vk::createStorageBuffer(ctx_, nullptr, 16, "tree (unused)");
        voxelMap_ = vk::createStorageBuffer(ctx_, nullptr, 16, "voxel map (unused)");
        return;
    }
    static_assert(sizeof(AdaptiveNode) == 8);
    static_assert(kAdaptiveMaxLatticePerAxis <= 0x10000, "voxel boxes are packed in 16-bit fields");
    cellStart_ = vk::createStorageBuffer(ctx_, nullptr, 16, "grid cells (unused)");
    refs_ = vk::createStorageBuffer(ctx_, adaptive_->refs.data(), adaptive_->refs.size() * 4, "voxel references");
    std::vector<gpu::AdaptiveVoxel> packed;
    packed.reserve(adaptive_->voxels.size() + 1);
    // The GPU layout keeps only the start of each reference range, so the ranges must follow
    // each other in voxel order (the build appends them so).
    uint32_t next = 0;
    for (const AdaptiveVoxel& v : adaptive_->voxels) {
        if (v.refStart != next) throw Error("adaptive grid: voxel references are not stored in voxel order");
        next += v.refCount;
        // The walk box: the voxel's own, or grown over neighbours whose triangles it lists.
        packed.push_back({gpu::packLatticePair(v.walkLo.x, v.walkLo.y), gpu::packLatticePair(v.walkLo.z, v.walkHi.x - 1),
                          gpu::packLatticePair(v.walkHi.y - 1, v.walkHi.z - 1), v.refStart});
    }
    if (next != adaptive_->refs.size()) throw Error("adaptive grid: references not covered by the voxels");
    packed.push_back({0u, 0u, 0u, next});  // sentinel: the end of the last range
    voxels_ = vk::createStorageBuffer(ctx_, packed.data(), packed.size() * sizeof(gpu::AdaptiveVoxel), "voxels");
    tree_ = vk::createStorageBuffer(ctx_, adaptive_->tree.data(), adaptive_->tree.size() * sizeof(AdaptiveNode), "split tree");
    voxelMap_ = vk::createStorageBuffer(ctx_, adaptive_->voxelMap.data(), adaptive_->voxelMap.size() * 4, "voxel map");
}

// Inline copies of each reference's triangle (v0.w = triangle index), where they fit the
// device's storage-buffer range and a 512 MiB budget; else the reference indirection only.
void Renderer::uploadInlineTriangles(const std::vector<glm::vec4>& tri) {
    const std::vector<uint32_t>& r = uniform_ ? uniform_->refs : adaptive_->refs;
    const uint64_t bytes = uint64_t(r.size()) * 3 * sizeof(glm::vec4);
    refTrisAvailable_ = bytes <= std::min<uint64_t>(ctx_.limits().maxStorageBufferRange, 512ull << 20);
    std::vector<glm::vec4> inl;
    if (refTrisAvailable_) {
        inl.resize(size_t(r.size()) * 3);
        for (size_t k = 0; k < r.size(); ++k) {
            const uint32_t t = r[k];
            float bits;
            std::memcpy(&bits, &t, 4);
            inl[3 * k] = glm::vec4(glm::vec3(tri[3 * t]), bits);
            inl[3 * k + 1] = tri[3 * t + 1];
            inl[3 * k + 2] = tri[3 * t + 2];
        }
    }
    refTris_ = vk::createStorageBuffer(ctx_, inl.data(), inl.size() * sizeof(glm::vec4), "inline triangles");
}

// One descriptor set: binding 0 the frame's uniform buffer, the rest storage buffers.
void Renderer::createLayouts() {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t b = 0; b < gpu::kBindingCount; ++b)
        bindings.push_back({b, b == gpu::kBindingFrame ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                            1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    VkDescriptorSetLayoutCreateInfo lci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    lci.bindingCount = uint32_t(bindings.size());
    lci.pBindings = bindings.data();
    VkDescriptorSetLayout sl;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx_.device(), &lci, nullptr, &sl));
    setLayout_ = vk::UniqueDescriptorSetLayout(ctx_.device(), sl);
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    plci.setLayoutCount = 1;
    plci.pSetLayouts = setLayout_.ptr();
    VkPipelineLayout pl;
    VK_CHECK(vkCreatePipelineLayout(ctx_.device(), &plci, nullptr, &pl));
    pipelineLayout_ = vk::UniquePipelineLayout(ctx_.device(), pl);
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, gpu::kBindingCount - 1}};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpci.maxSets = 1;
    dpci.poolSizeCount = 2;
    dpci.pPoolSizes = sizes;
    VkDescriptorPool dp;
    VK_CHECK(vkCreateDescriptorPool(ctx_.device(), &dpci, nullptr, &dp));
    descriptorPool_ = vk::UniqueDescriptorPool(ctx_.device(), dp);
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dsai.descriptorPool = dp;
    dsai.descriptorSetCount = 1;
    dsai.pSetLayouts = setLayout_.ptr();
    VK_CHECK(vkAllocateDescriptorSets(ctx_.device(), &dsai, &set_));
}

// Our own command pool, one command buffer re-recorded on option changes, one fence.
void Renderer::createCommandObjects() {
    VkCommandPoolCreateInfo cpci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cpci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpci.queueFamilyIndex = ctx_.queueFamily();
    VkCommandPool cp;
    VK_CHECK(vkCreateCommandPool(ctx_.device(), &cpci, nullptr, &cp));
    cmdPool_ = vk::UniqueCommandPool(ctx_.device(), cp);
    VkCommandBufferAllocateInfo cbai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cbai.commandPool = cp;
    cbai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cbai.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(ctx_.device(), &cbai, &cmd_));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence f;
    VK_CHECK(vkCreateFence(ctx_.device(), &fci, nullptr, &f));
    fence_ = vk::UniqueFence(ctx_.device(), f);
}

void Renderer::setOptions(const TraceOptions& options) {
    TraceOptions o = options;
    if (o.baseline) {
        // The yardstick kernel: uniform grid, one workgroup per tile, no cache, primary rays.
        if (!uniform_) throw Error("the baseline tracer walks the uniform grid only");
        o.persistent = false;
        o.sharedCache = false;
        o.shadows = false;
    }
    if (built_ && o == opt_) return;
    opt_ = o;
    scheduleFellBack_ = false;
    rebuild();
}

void Renderer::rebuild() {
    if (opt_.width == 0 || opt_.height == 0) throw Error("image size must be at least 1x1");
    buildLookupData();
    chooseSchedule();
    const VkDeviceSize pixels = VkDeviceSize(opt_.width) * opt_.height;
    const VkDeviceSize tiles = VkDeviceSize((opt_.width + 7) / 8) * ((opt_.height + 7) / 8);
    color_ = vk::createStorageBuffer(ctx_, nullptr, pixels * 4, "color image");
    hitT_ = vk::createStorageBuffer(ctx_, nullptr, opt_.dumpHits ? pixels * 4 : 16, "hit distances");
    hitPrim_ = vk::createStorageBuffer(ctx_, nullptr, opt_.dumpHits ? pixels * 4 : 16, "hit triangles");
    tileOwners_ = vk::createStorageBuffer(ctx_, nullptr, opt_.tileOwners ? tiles * 4 : 16, "tile owners");
    writeDescriptors();
    createPipeline();
    recordCommands();
    built_ = true;
}

// The lookup data the walk reads, sized for the shared-memory budget when it is cached there.
// Uniform grid: occupancy bits of blocks of 2^shift cells (shift >= kOccupancyShift), with empty
// radii where asked for and not cached. Adaptive grid: with the tree lookup, for each coarse cell
// of 2^shift sub-voxels per axis the deepest split-tree node whose box contains it, where
// descents start; the map lookup reads none, so nothing is built or cached for it.
void Renderer::buildLookupData() {
    const uint32_t limit = ctx_.limits().maxComputeSharedMemorySize;
    const uint32_t budgetWords = std::max(1u, std::min(kSharedCacheBytes, limit > 1024 ? limit - 1024 : limit) / 4);
    const bool treeLookup = adaptive_ && (opt_.treeLookup || !adaptive_->hasMap());
    sharedCacheInUse_ = opt_.sharedCache && (uniform_ || treeLookup);
    occ_ = {};
    if (uniform_) {
        occ_ = buildOccupancy(*uniform_, sharedCacheInUse_ ? budgetWords : 0u, kOccupancyShift);
        const uint64_t blocks = uint64_t(occ_.blocks.x) * occ_.blocks.y * occ_.blocks.z;
        uint64_t occupied = 0;
        for (uint64_t i = 0; i < blocks; ++i) occupied += gpu::occupancyBit(occ_.words[gpu::occupancyWord(uint32_t(i))], uint32_t(i));
        emptyBlockFraction_ = blocks ? double(blocks - occupied) / double(blocks) : 0.0;
        skipEmpty_ = emptyBlockFraction_ >= kMinEmptyBlockFraction;
        if (opt_.emptyRadii && !sharedCacheInUse_ && skipEmpty_) addEmptyRadii(occ_);
    } else if (treeLookup) {
        buildStartNodes(sharedCacheInUse_ ? budgetWords : kMaxStartNodes);
    } else {
        occ_.words = {0u};
    }
    sharedWords_ = sharedCacheInUse_ ? std::max<uint32_t>(1, uint32_t(occ_.words.size())) : 1;
    if (sharedCacheInUse_ && sharedWords_ * 4 > limit)
        throw Error("shared-memory cache needs " + std::to_string(sharedWords_ * 4) +
                    " bytes, more than maxComputeSharedMemorySize (" + std::to_string(limit) + ")");
    const std::vector<uint32_t>& lookup = occ_.radii.empty() ? occ_.words : occ_.radii;
    occupancy_ = vk::createStorageBuffer(ctx_, lookup.data(), lookup.size() * 4, "grid lookup data");
}

// Adaptive tree lookup: the coarsest level of at most maxWords coarse cells, each holding the
// deepest split-tree node whose box contains it.
void Renderer::buildStartNodes(uint32_t maxWords) {
    const AdaptiveGrid& g = *adaptive_;
    auto blocksFor = [&](uint32_t s) { return (g.lattice + glm::uvec3((1u << s) - 1)) >> s; };
    while (uint64_t(blocksFor(occ_.shift).x) * blocksFor(occ_.shift).y * blocksFor(occ_.shift).z > maxWords) ++occ_.shift;
    occ_.blocks = blocksFor(occ_.shift);
    occ_.words.resize(size_t(occ_.blocks.x) * occ_.blocks.y * occ_.blocks.z);
    for (uint32_t z = 0; z < occ_.blocks.z; ++z)
        for (uint32_t y = 0; y < occ_.blocks.y; ++y)
            for (uint32_t x = 0; x < occ_.blocks.x; ++x) {
                const glm::uvec3 lo = glm::uvec3(x, y, z) << occ_.shift;
                const glm::uvec3 hi = glm::min((glm::uvec3(x, y, z) + 1u) << occ_.shift, g.lattice);
                uint32_t node = 0;
                for (;;) {
                    const AdaptiveNode& n = g.tree[node];
                    const uint32_t axis = n.axisPlane & 3u, plane = n.axisPlane >> 2;
                    if (axis == 3u) break;
                    if (hi[axis] <= plane) node = node + 1;
                    else if (lo[axis] >= plane) node = n.right;
                    else break;
                }
                occ_.words[x + occ_.blocks.x * (y + occ_.blocks.y * z)] = node;
            }
}

// Persistent workgroups: a few per compute unit, laid out in the tiles' aspect ratio, or as asked.
void Renderer::chooseSchedule() {
    const uint32_t tilesX = (opt_.width + gpu::kTileSize - 1) / gpu::kTileSize;
    const uint32_t tilesY = (opt_.height + gpu::kTileSize - 1) / gpu::kTileSize;
    if (opt_.persistent) {
        if (opt_.groupsX && opt_.groupsY) {
            groupsX_ = opt_.groupsX;
            groupsY_ = opt_.groupsY;
        } else {
            const uint32_t units = ctx_.computeUnits() ? ctx_.computeUnits() : 16;
            const uint32_t total = units * 16;
            const double aspect = double(tilesX) / double(tilesY);
            groupsX_ = std::max(1u, uint32_t(std::lround(std::sqrt(total * aspect))));
            groupsY_ = std::max(1u, (total + groupsX_ - 1) / groupsX_);
        }
        groupsX_ = std::min(groupsX_, tilesX);
        groupsY_ = std::min(groupsY_, tilesY);
    } else {
        groupsX_ = tilesX;
        groupsY_ = tilesY;
    }
    const auto& maxCount = ctx_.limits().maxComputeWorkGroupCount;
    if (groupsX_ > maxCount[0] || groupsY_ > maxCount[1])
        throw Error("image needs " + std::to_string(groupsX_) + "x" + std::to_string(groupsY_) +
                    " workgroups, more than maxComputeWorkGroupCount (" + std::to_string(maxCount[0]) + "x" +
                    std::to_string(maxCount[1]) + "); use persistent workgroups");
}

void Renderer::writeDescriptors() {
    const vk::Buffer* bufs[gpu::kBindingCount] = {};
    bufs[gpu::kBindingFrame] = &frameUbo_;
    bufs[gpu::kBindingTriangles] = &triangles_;
    bufs[gpu::kBindingCellStart] = &cellStart_;
    bufs[gpu::kBindingRefs] = &refs_;
    bufs[gpu::kBindingOccupancy] = &occupancy_;
    bufs[gpu::kBindingMaterials] = &materials_;
    bufs[gpu::kBindingColor] = &color_;
    bufs[gpu::kBindingHitT] = &hitT_;
    bufs[gpu::kBindingHitPrim] = &hitPrim_;
    bufs[gpu::kBindingCounters] = &counters_;
    bufs[gpu::kBindingVoxels] = &voxels_;
    bufs[gpu::kBindingTree] = &tree_;
    bufs[gpu::kBindingVoxelMap] = &voxelMap_;
    bufs[gpu::kBindingRefTris] = &refTris_;
    bufs[gpu::kBindingTileOwners] = &tileOwners_;
    VkDescriptorBufferInfo infos[gpu::kBindingCount];
    VkWriteDescriptorSet writes[gpu::kBindingCount];
    for (uint32_t b = 0; b < gpu::kBindingCount; ++b) {
        infos[b] = {bufs[b]->get(), 0, VK_WHOLE_SIZE};
        writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[b].dstSet = set_;
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = b == gpu::kBindingFrame ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[b].pBufferInfo = &infos[b];
    }
    vkUpdateDescriptorSets(ctx_.device(), gpu::kBindingCount, writes, 0, nullptr);
}

// The pipeline variant for these options (specialization constants, shared/layout.h).
void Renderer::createPipeline() {
    vk::SpecConstants spec;
    spec.set(gpu::kSpecShadows, opt_.shadows);
    spec.set(gpu::kSpecSharedCache, sharedCacheInUse_);
    spec.set(gpu::kSpecPersistent, opt_.persistent);
    spec.set(gpu::kSpecDumpHits, opt_.dumpHits);
    spec.set(gpu::kSpecCountStats, opt_.countStats);
    spec.set(gpu::kSpecSharedWords, sharedWords_);
    spec.set(gpu::kSpecLoopGuard, loopGuard_);
    spec.set(gpu::kSpecGridKind, uniform_ ? gpu::kGridUniform : gpu::kGridAdaptive);
    spec.set(gpu::kSpecTreeLookup, adaptive_ && (opt_.treeLookup || !adaptive_->hasMap()));
    spec.set(gpu::kSpecInlineTris, opt_.inlineTriangles && refTrisAvailable_);
    spec.set(gpu::kSpecEmptyRadii, !occ_.radii.empty());
    spec.set(gpu::kSpecBaselineWoop, opt_.baselineWoop);
    spec.set(gpu::kSpecTileOwners, opt_.tileOwners);
    spec.set(gpu::kSpecSkipEmpty, skipEmpty_);
    spec.set(gpu::kSpecOffsetMode, opt_.shadowOffset == TraceOptions::ShadowOffset::Fixed  ? gpu::kOffsetFixed
                                   : opt_.shadowOffset == TraceOptions::ShadowOffset::None ? gpu::kOffsetNone
                                                                                           : gpu::kOffsetRobust);
    pipeline_ = vk::createComputePipeline(ctx_, pipelineLayout_.get(), opt_.baseline ? baselineModule_.get() : module_.get(), spec);
}

// The frame's command buffer: [zero counters], timestamp, dispatch, timestamp, host barrier.
void Renderer::recordCommands() {
    VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
    if (opt_.countStats || loopGuard_ || opt_.tileOwners) {
        // Counters from zero; tile owners from an id no workgroup has.
        vkCmdFillBuffer(cmd_, counters_.get(), 0, VK_WHOLE_SIZE, 0);
        if (opt_.tileOwners) vkCmdFillBuffer(cmd_, tileOwners_.get(), 0, VK_WHOLE_SIZE, 0xFFFFFFFFu);
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
        vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0,
                             nullptr, 0, nullptr);
    }
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout_.get(), 0, 1, &set_, 0, nullptr);
    timer_.begin(cmd_);
    vkCmdDispatch(cmd_, groupsX_, groupsY_, 1);
    timer_.end(cmd_);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
    VK_CHECK(vkEndCommandBuffer(cmd_));
}

double Renderer::render(const Camera& camera) {
    if (!built_) rebuild();
    double ms = submitFrame(camera);
    if (!loopGuard_) return ms;
    uint32_t limited = readCounters().loopLimited;
    if (limited && opt_.persistent) {
        // Fewer tiles per invocation: each pixel's walk then gets the loop budget to itself.
        opt_.persistent = false;
        scheduleFellBack_ = true;
        rebuild();
        ms = submitFrame(camera);
        limited = readCounters().loopLimited;
    }
    if (limited)
        throw Error(std::to_string(limited) + " pixels need more loop iterations than llvmpipe allows one invocation "
                    "(65535 in total, Mesa's LP_MAX_TGSI_LOOP_ITERATIONS); their results would be wrong. Use a "
                    "finer grid (--lambda) or the adaptive grid");
    return ms;
}

double Renderer::submitFrame(const Camera& camera) {
    // Frame parameters (the previous frame has completed: render() waits for its fence).
    const Camera::Basis b = camera.basis(opt_.width, opt_.height);
    gpu::FrameParams fp{};
    fp.eye = glm::vec4(glm::vec3(camera.eye), 0.0f);
    fp.forward = glm::vec4(glm::vec3(b.f), 0.0f);
    fp.right = glm::vec4(glm::vec3(b.r), 0.0f);
    fp.up = glm::vec4(glm::vec3(b.u), 0.0f);
    const Bounds& box = uniform_ ? uniform_->box : adaptive_->box;
    const glm::uvec3 res = uniform_ ? uniform_->res : adaptive_->lattice;
    fp.gridMin = glm::vec4(box.lo, 0.0f);
    fp.gridMax = glm::vec4(box.hi, 0.0f);
    fp.cellSize = glm::vec4(uniform_ ? uniform_->cellSize : adaptive_->subSize, 0.0f);
    fp.invCellSize = glm::vec4(glm::vec3(res) / (box.hi - box.lo), 0.0f);
    fp.gridRes = glm::uvec4(res, uniform_ ? uint32_t(uniform_->cellCount()) : uint32_t(adaptive_->voxels.size()));
    fp.light = glm::vec4(light_, 1.0f);
    fp.shading = glm::vec4(opt_.ambient, 0.0f, opt_.offsetEpsilon * sceneDiagonal_, 0.0f);
    fp.image = glm::uvec4(opt_.width, opt_.height, (opt_.width + 7) / 8, (opt_.height + 7) / 8);
    fp.schedule = glm::uvec4(groupsX_, groupsY_, numTriangles_, uint32_t(occ_.words.size()));
    fp.occupancy = glm::uvec4(occ_.blocks, occ_.shift);
    std::memcpy(frameUbo_.mapped, &fp, sizeof(fp));

    VK_CHECK(vkResetFences(ctx_.device(), 1, fence_.ptr()));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd_;
    VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, fence_.get()));
    ctx_.waitFence(fence_.get(), "trace dispatch");
    return timer_.milliseconds();
}

std::vector<uint32_t> Renderer::readColor() const {
    std::vector<uint32_t> px(size_t(opt_.width) * opt_.height);
    vk::readBuffer(ctx_, color_, px.data(), px.size() * 4);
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

gpu::TraceCounters Renderer::readCounters() const {
    gpu::TraceCounters c{};
    vk::readBuffer(ctx_, counters_, &c, sizeof(c));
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

std::string Renderer::describe() const {
    std::ostringstream s;
    s << "schedule: " << (opt_.persistent ? "persistent interleaved " : "one workgroup per tile ") << groupsX_ << "x"
      << groupsY_ << " workgroups of 8x8 over " << (opt_.width + 7) / 8 << "x" << (opt_.height + 7) / 8 << " tiles";
    if (scheduleFellBack_) s << " (fell back from persistent: llvmpipe's loop limit)";
    s << "; ";
    const bool treeLookup = adaptive_ && (opt_.treeLookup || !adaptive_->hasMap());
    if (uniform_) {
        char frac[32];
        std::snprintf(frac, sizeof frac, "%.1f %%", 100.0 * emptyBlockFraction_);
        s << "occupancy blocks of " << (1u << occ_.shift) << "^3 cells, " << frac << " empty; ";
        s << (skipEmpty_ ? (occ_.radii.empty() ? "empty blocks crossed in one step" : "empty blocks crossed by radii")
                         : "too few empty blocks to skip");
    }
    else if (treeLookup)
        s << "tree lookup from " << occ_.blocks.x << "x" << occ_.blocks.y << "x" << occ_.blocks.z << " coarse start nodes";
    else
        s << "map lookup";
    s << "; shared cache ";
    if (sharedCacheInUse_) s << "on (" << sharedWords_ * 4 << " bytes of " << (uniform_ ? "occupancy bits" : "start nodes") << ")";
    else if (opt_.sharedCache) s << "off (the map lookup reads no cacheable data)";
    else s << "off";
    return s.str();
}

}  // namespace gt
