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

constexpr VkBufferUsageFlags kStorage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

// Default shared-memory budget for the occupancy cache. A CPU device gains nothing from
// shared memory being "closer"; a GPU keeps a small budget so several workgroups fit per SM.
uint32_t defaultSharedBytes(const vk::Context& ctx) { return ctx.isCpu() ? 16384 : 16384; }

}  // namespace

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid& grid)
    : Renderer(ctx, scene, &grid, nullptr) {}

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const AdaptiveGrid& grid)
    : Renderer(ctx, scene, nullptr, &grid) {}

Renderer::Renderer(const vk::Context& ctx, const Scene& scene, const UniformGrid* uniform, const AdaptiveGrid* adaptive)
    : ctx_(ctx), uniform_(uniform), adaptive_(adaptive), timer_(ctx) {
    // Triangles as three vec4 each; v0.w carries the material id bits.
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
    triangles_ = vk::createStorageBuffer(ctx, tri.data(), tri.size() * sizeof(glm::vec4), "triangles");
    std::vector<gpu::Material> mats;
    for (const Material& m : scene.materials) mats.push_back({glm::vec4(m.albedo, 1.0f)});
    if (mats.empty()) mats.push_back({glm::vec4(0.8f)});
    materials_ = vk::createStorageBuffer(ctx, mats.data(), mats.size() * sizeof(gpu::Material), "materials");
    // Grid arrays; the other grid's bindings get 16-byte placeholders.
    if (uniform_) {
        cellStart_ = vk::createStorageBuffer(ctx, uniform_->cellStart.data(), uniform_->cellStart.size() * 4, "grid cells");
        refs_ = vk::createStorageBuffer(ctx, uniform_->refs.data(), uniform_->refs.size() * 4, "grid references");
        voxels_ = vk::createStorageBuffer(ctx, nullptr, 16, "voxels (unused)");
        tree_ = vk::createStorageBuffer(ctx, nullptr, 16, "tree (unused)");
        voxelMap_ = vk::createStorageBuffer(ctx, nullptr, 16, "voxel map (unused)");
        voxelLinks_ = vk::createStorageBuffer(ctx, nullptr, 16, "voxel links (unused)");
    } else {
        static_assert(sizeof(AdaptiveNode) == 8);
        static_assert(kAdaptiveMaxLatticePerAxis <= 0x10000, "voxel boxes are packed in 16-bit fields");
        cellStart_ = vk::createStorageBuffer(ctx, nullptr, 16, "grid cells (unused)");
        refs_ = vk::createStorageBuffer(ctx, adaptive_->refs.data(), adaptive_->refs.size() * 4, "voxel references");
        std::vector<gpu::AdaptiveVoxel> packed;
        packed.reserve(adaptive_->voxels.size() + 1);
        // The GPU layout keeps only the start of each reference range, so the ranges must
        // follow each other in voxel order (the build appends them so).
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
        voxels_ = vk::createStorageBuffer(ctx, packed.data(), packed.size() * sizeof(gpu::AdaptiveVoxel), "voxels");
        tree_ = vk::createStorageBuffer(ctx, adaptive_->tree.data(), adaptive_->tree.size() * sizeof(AdaptiveNode),
                                        "split tree");
        voxelMap_ = vk::createStorageBuffer(ctx, adaptive_->voxelMap.data(), adaptive_->voxelMap.size() * 4, "voxel map");
        voxelLinks_ = vk::createStorageBuffer(ctx, nullptr, 16, "voxel links (unused)");
    }
    // Inline copies of each reference's triangle (v0.w = triangle index), where they fit the
    // device's storage-buffer range and a 512 MiB budget; else the reference indirection only.
    {
        const std::vector<uint32_t>& r = uniform_ ? uniform_->refs : adaptive_->refs;
        const uint64_t bytes = uint64_t(r.size()) * 3 * sizeof(glm::vec4);
        refTrisAvailable_ = bytes <= std::min<uint64_t>(ctx.limits().maxStorageBufferRange, 512ull << 20);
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
        refTris_ = vk::createStorageBuffer(ctx, inl.data(), inl.size() * sizeof(glm::vec4), "inline triangles");
    }
    light_ = scene.lightPosition();
    origin_ = scene.origin;
    // llvmpipe ends all loops of an invocation after 65535 iterations in total; guard below it.
    if (ctx.deviceName().find("llvmpipe") != std::string::npos) loopGuard_ = 65535 - 2048;
    if (const char* e = std::getenv("GT_NO_LOOP_GUARD"); e && std::string(e) == "1") loopGuard_ = 0;  // experiments
    frameUbo_ = vk::createBuffer(ctx, sizeof(gpu::FrameParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                 vk::MemoryUse::Upload, "frame parameters");
    counters_ = vk::createStorageBuffer(ctx, nullptr, sizeof(gpu::TraceCounters), "counters");

    // Descriptor set layout: binding 0 uniform, the rest storage buffers.
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t b = 0; b < gpu::kBindingCount; ++b)
        bindings.push_back({b, b == gpu::kBindingFrame ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                            1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    VkDescriptorSetLayoutCreateInfo lci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    lci.bindingCount = uint32_t(bindings.size());
    lci.pBindings = bindings.data();
    VkDescriptorSetLayout sl;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &lci, nullptr, &sl));
    setLayout_ = vk::UniqueDescriptorSetLayout(ctx.device(), sl);
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    plci.setLayoutCount = 1;
    plci.pSetLayouts = setLayout_.ptr();
    VkPipelineLayout pl;
    VK_CHECK(vkCreatePipelineLayout(ctx.device(), &plci, nullptr, &pl));
    pipelineLayout_ = vk::UniquePipelineLayout(ctx.device(), pl);
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, gpu::kBindingCount - 1}};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpci.maxSets = 1;
    dpci.poolSizeCount = 2;
    dpci.pPoolSizes = sizes;
    VkDescriptorPool dp;
    VK_CHECK(vkCreateDescriptorPool(ctx.device(), &dpci, nullptr, &dp));
    descriptorPool_ = vk::UniqueDescriptorPool(ctx.device(), dp);
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dsai.descriptorPool = dp;
    dsai.descriptorSetCount = 1;
    dsai.pSetLayouts = setLayout_.ptr();
    VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &dsai, &set_));

    module_ = vk::createShaderModule(ctx, gt_spv_trace_comp, sizeof(gt_spv_trace_comp));
    baselineModule_ = vk::createShaderModule(ctx, gt_spv_baseline_comp, sizeof(gt_spv_baseline_comp));

    // Our own command pool, one command buffer re-recorded on option changes, one fence.
    VkCommandPoolCreateInfo cpci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cpci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpci.queueFamilyIndex = ctx.queueFamily();
    VkCommandPool cp;
    VK_CHECK(vkCreateCommandPool(ctx.device(), &cpci, nullptr, &cp));
    cmdPool_ = vk::UniqueCommandPool(ctx.device(), cp);
    VkCommandBufferAllocateInfo cbai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cbai.commandPool = cp;
    cbai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cbai.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &cbai, &cmd_));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence f;
    VK_CHECK(vkCreateFence(ctx.device(), &fci, nullptr, &f));
    fence_ = vk::UniqueFence(ctx.device(), f);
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
    rebuild();
}

void Renderer::rebuild() {
    if (opt_.width == 0 || opt_.height == 0) throw Error("image size must be at least 1x1");
    const uint32_t tilesX = (opt_.width + gpu::kTileSize - 1) / gpu::kTileSize;
    const uint32_t tilesY = (opt_.height + gpu::kTileSize - 1) / gpu::kTileSize;

    // Shared-memory cache: the finest occupancy level that fits the budget and the device limit.
    const uint32_t limit = ctx_.limits().maxComputeSharedMemorySize;
    uint32_t budget = opt_.sharedBytes ? opt_.sharedBytes : defaultSharedBytes(ctx_);
    budget = std::min(budget, limit > 1024 ? limit - 1024 : limit);  // leave room for the compiler
    buildLookupCache(std::max(1u, budget / 4));
    sharedWords_ = opt_.sharedCache ? std::max<uint32_t>(1, uint32_t(occ_.words.size())) : 1;
    if (opt_.sharedCache && sharedWords_ * 4 > limit)
        throw Error("shared-memory cache needs " + std::to_string(sharedWords_ * 4) +
                    " bytes, more than maxComputeSharedMemorySize (" + std::to_string(limit) + ")");
    const std::vector<uint32_t>& lookup = occ_.radii.empty() ? occ_.words : occ_.radii;
    occupancy_ = vk::createStorageBuffer(ctx_, lookup.data(), lookup.size() * 4, "occupancy");

    // Persistent workgroups: a few per compute unit, laid out in the tiles' aspect ratio.
    if (opt_.persistent) {
        uint32_t total;
        if (opt_.groupsX && opt_.groupsY) {
            groupsX_ = opt_.groupsX;
            groupsY_ = opt_.groupsY;
        } else {
            const uint32_t units = ctx_.computeUnits() ? ctx_.computeUnits() : 16;
            total = units * 16;  // a few per compute unit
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

    // Output buffers.
    const VkDeviceSize pixels = VkDeviceSize(opt_.width) * opt_.height;
    color_ = vk::createStorageBuffer(ctx_, nullptr, pixels * 4, "color image");
    hitT_ = vk::createStorageBuffer(ctx_, nullptr, opt_.dumpHits ? pixels * 4 : 16, "hit distances");
    hitPrim_ = vk::createStorageBuffer(ctx_, nullptr, opt_.dumpHits ? pixels * 4 : 16, "hit triangles");

    // Descriptors.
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
    bufs[gpu::kBindingVoxelLinks] = &voxelLinks_;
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

    // Pipeline variant for these options.
    vk::SpecConstants spec;
    spec.set(gpu::kSpecShadows, opt_.shadows);
    spec.set(gpu::kSpecSharedCache, opt_.sharedCache);
    spec.set(gpu::kSpecPersistent, opt_.persistent);
    spec.set(gpu::kSpecDumpHits, opt_.dumpHits);
    spec.set(gpu::kSpecCountStats, opt_.countStats);
    spec.set(gpu::kSpecSharedWords, sharedWords_);
    spec.set(gpu::kSpecLoopGuard, loopGuard_);
    spec.set(gpu::kSpecGridKind, uniform_ ? gpu::kGridUniform : gpu::kGridAdaptive);
    // Loop shape (measured, see README "Benchmarks"): one reference per iteration was as fast or
    // faster on the H200 and clearly faster on llvmpipe, which runs masked-off code too.
    spec.set(gpu::kSpecRefsPerIter, opt_.refsPerIter ? std::clamp(opt_.refsPerIter, 1u, 4u) : 1u);
    spec.set(gpu::kSpecInlineTris, opt_.inlineTriangles && refTrisAvailable_);
    spec.set(gpu::kSpecBlockSkip, opt_.blockSkip != 0);
    spec.set(gpu::kSpecFlatLoop, opt_.flatLoop == 1);
    spec.set(gpu::kSpecLeanLoop, opt_.flatLoop == 2 && uniform_ != nullptr);
    spec.set(gpu::kSpecMailbox, opt_.mailbox == 0 ? 0u : opt_.mailbox <= 4 ? 4u : 8u);
    spec.set(gpu::kSpecEagerCells, opt_.eagerCells);
    spec.set(gpu::kSpecEmptyRadii, !occ_.radii.empty());
    spec.set(gpu::kSpecPreciseShear, opt_.preciseShear);
    spec.set(gpu::kSpecLateBary, opt_.lateBary);
    spec.set(gpu::kSpecVoxelLinks, opt_.voxelLinks);
    spec.set(gpu::kSpecBaselineWoop, opt_.baselineWoop);
    spec.set(gpu::kSpecTreeLookup, adaptive_ && (opt_.treeLookup || !adaptive_->hasMap()));
    pipeline_ = vk::createComputePipeline(ctx_, pipelineLayout_.get(), opt_.baseline ? baselineModule_.get() : module_.get(), spec);

    // The frame's command buffer: [zero counters], timestamp, dispatch, timestamp, host barrier.
    VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
    if (opt_.countStats || loopGuard_) {
        vkCmdFillBuffer(cmd_, counters_.get(), 0, VK_WHOLE_SIZE, 0);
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
    built_ = true;
}

double Renderer::render(const Camera& camera) {
    if (!built_) rebuild();
    double ms = submitFrame(camera);
    if (!loopGuard_) return ms;
    uint32_t limited = readCounters().loopLimited;
    if (limited && opt_.persistent) {
        std::fprintf(stderr, "warning: %u pixels passed llvmpipe's loop-iteration limit in persistent workgroups; "
                             "switching to one workgroup per tile\n", limited);
        opt_.persistent = false;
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
    fp.eye = glm::vec4(glm::vec3(camera.eye - origin_), 0.0f);  // local frame, moved in double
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
    fp.light = glm::vec4(glm::vec3(light_ - origin_), 1.0f);
    fp.shading = glm::vec4(opt_.ambient, 0.0f, 0.0f, 0.0f);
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

// The lookup data every ray reads, sized for the shared-memory budget when it is cached there.
// Uniform grid: occupancy bits of blocks of 2^shift cells (shift >= macroShift, so empty space
// is crossed in blocks). Adaptive grid: for each coarse cell of 2^shift sub-voxels per axis the
// deepest split-tree node whose box contains it, where tree descents start.
void Renderer::buildLookupCache(uint32_t budgetWords) {
    if (uniform_) {
        occ_ = buildOccupancy(*uniform_, opt_.sharedCache ? budgetWords : 0u, opt_.macroShift);
        if (opt_.emptyRadii && !opt_.sharedCache && opt_.blockSkip != 0) addEmptyRadii(occ_);
        return;
    }
    const AdaptiveGrid& g = *adaptive_;
    const uint32_t maxWords = opt_.sharedCache ? budgetWords : (1u << 20);
    occ_ = {};
    auto blocksFor = [&](uint32_t s) { return (g.lattice + glm::uvec3((1u << s) - 1)) >> s; };
    while (uint64_t(blocksFor(occ_.shift).x) * blocksFor(occ_.shift).y * blocksFor(occ_.shift).z > maxWords)
        ++occ_.shift;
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

std::string Renderer::describe() const {
    std::ostringstream s;
    s << "schedule: " << (opt_.persistent ? "persistent interleaved " : "one workgroup per tile ") << groupsX_ << "x"
      << groupsY_ << " workgroups of 8x8 over " << (opt_.width + 7) / 8 << "x" << (opt_.height + 7) / 8 << " tiles; ";
    if (uniform_)
        s << "occupancy blocks of " << (1u << occ_.shift) << "^3 cells" << (occ_.radii.empty() ? "" : " with empty radii");
    else
        s << ((opt_.treeLookup || !adaptive_->hasMap()) ? "tree lookup from " : "map lookup; ") << occ_.blocks.x << "x"
          << occ_.blocks.y << "x" << occ_.blocks.z << " coarse start nodes";
    s << "; shared cache " << (opt_.sharedCache ? "on" : "off");
    if (opt_.sharedCache) s << " (" << sharedWords_ * 4 << " bytes)";
    return s.str();
}

}  // namespace gt
