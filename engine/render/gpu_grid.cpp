#include "render/gpu_grid.h"

#include <algorithm>
#include <cstring>
#include <memory>

#include "render/trace_layout.h"
#include "shared/layout.h"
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
// Lookup variants a grid can have: uniform (bits, bits cached, radii), adaptive (map, tree, tree
// cached); each with two descriptor sets (with and without the inline triangle copies).
constexpr uint32_t kMaxLookups = 5;

}  // namespace

const char* gridKindName(GridKind g) { return g == GridKind::Adaptive ? "adaptive" : "uniform"; }

GpuGrid::GpuGrid(const vk::Context& ctx, const GpuScene& scene, const UniformGrid& grid)
    : GpuGrid(ctx, scene, &grid, nullptr) {}

GpuGrid::GpuGrid(const vk::Context& ctx, const GpuScene& scene, const AdaptiveGrid& grid)
    : GpuGrid(ctx, scene, nullptr, &grid) {}

GpuGrid::GpuGrid(const vk::Context& ctx, const GpuScene& scene, const UniformGrid* uniform, const AdaptiveGrid* adaptive)
    : ctx_(ctx), scene_(scene), uniform_(uniform), adaptive_(adaptive) {
    if (uniform_) uploadUniform();
    else uploadAdaptive();
    // Inline copies (3 vec4 a reference) only where they fit the device's storage-buffer range
    // and a 512 MiB budget; else the reference indirection only.
    const uint64_t refs = uniform_ ? uniform_->refs.size() : adaptive_->refs.size();
    refTrisAvailable_ = refs * 3 * sizeof(glm::vec4) <= std::min<uint64_t>(ctx_.limits().maxStorageBufferRange, 512ull << 20);
    placeholder_ = vk::createStorageBuffer(ctx_, nullptr, 16, "unused binding");
    setLayout_ = createTraceSetLayout(ctx_, gpu::kSetGrid);
    pool_ = createTracePool(ctx_, gpu::kSetGrid, 2 * kMaxLookups);
}

// The uniform grid's arrays; the adaptive grid's bindings get 16-byte placeholders.
void GpuGrid::uploadUniform() {
    // Bound whole where one descriptor holds it, else in chunks (kBindingCellChunks, layout.h).
    cellChunkShift_ = chunkShift(uniform_->cellStart.size(), 4, gpu::kCellChunkSlots, ctx_.limits().maxStorageBufferRange,
                                 ctx_.limits().minStorageBufferOffsetAlignment, "grid cells",
                                 "use a smaller --lambda, the adaptive grid or a smaller scene");
    cellStart_ = vk::createStorageBuffer(ctx_, uniform_->cellStart.data(), uniform_->cellStart.size() * 4, "grid cells",
                                         cellChunkShift_ != 0);
    uploadRefs(uniform_->refs, "grid references");
    voxels_ = vk::createStorageBuffer(ctx_, nullptr, 16, "voxels (unused)");
    tree_ = vk::createStorageBuffer(ctx_, nullptr, 16, "tree (unused)");
}

// The adaptive grid's arrays (voxels packed to the GPU layout); the uniform grid's binding gets
// a placeholder.
void GpuGrid::uploadAdaptive() {
    static_assert(sizeof(AdaptiveNode) == 8);
    static_assert(kAdaptiveMaxLatticePerAxis <= 0x10000, "voxel boxes are packed in 16-bit fields");
    cellStart_ = vk::createStorageBuffer(ctx_, nullptr, 16, "grid cells (unused)");
    uploadRefs(adaptive_->refs, "voxel references");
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
}

// The adaptive map lookup's data, uploaded the first time a lookup reads it.
void GpuGrid::ensureMap() {
    if (!voxelMap_.get())
        voxelMap_ = vk::createStorageBuffer(ctx_, adaptive_->voxelMap.data(), adaptive_->voxelMap.size() * 4, "voxel map");
}

uint64_t GpuGrid::bytes() const {
    uint64_t b = cellStart_.size + refs_.size + voxels_.size + tree_.size + voxelMap_.size + refTris_.size;
    for (const std::unique_ptr<Lookup>& l : lookups_) b += l->buffer.size;
    return b;
}

std::vector<std::pair<const char*, uint64_t>> GpuGrid::boundBytes(const Lookup& l, bool inlineTriangles) const {
    std::vector<std::pair<const char*, uint64_t>> out;
    const bool inl = inlineTriangles && refTrisAvailable_;
    if (inl) out.emplace_back("inline_triangles", refTris_.size);
    else out.emplace_back("references", refs_.size);
    if (uniform_) {
        out.emplace_back("cell_starts", cellStart_.size);
        if (l.skipEmpty || l.sharedCache) out.emplace_back(l.occ.radii.empty() ? "occupancy" : "empty_radii", l.buffer.size);
        return out;
    }
    out.emplace_back("adaptive_voxels", voxels_.size);
    if (l.treeLookup) {
        out.emplace_back("split_tree", tree_.size);
        out.emplace_back("start_nodes", l.buffer.size);
    } else {
        out.emplace_back("voxel_map", voxelMap_.size);
    }
    return out;
}

// The references: one buffer, bound whole where it fits the device's per-descriptor range, else
// in chunks of the largest power of two of references within it (kBindingRefChunks, layout.h).
void GpuGrid::uploadRefs(const HugeVector<uint32_t>& refs, const char* what) {
    const uint64_t bytes = uint64_t(refs.size()) * 4;
    refChunkShift_ = gt::refChunkShift(refs.size(), ctx_.limits().maxStorageBufferRange, ctx_.limits().minStorageBufferOffsetAlignment);
    refs_ = vk::createStorageBuffer(ctx_, refs.data(), bytes, what, refChunkShift_ != 0);
}

// Inline copies of each reference's triangle (v0.w = triangle index), built the first time a
// lookup reads them (where inlineTrianglesAvailable()).
void GpuGrid::ensureInlineTriangles() {
    if (refTris_.get()) return;
    const std::vector<glm::vec4>& tri = scene_.packedTriangles();
    const HugeVector<uint32_t>& r = uniform_ ? uniform_->refs : adaptive_->refs;
    std::vector<glm::vec4> inl(size_t(r.size()) * 3);
    for (size_t k = 0; k < r.size(); ++k) {
        const uint32_t t = r[k];
        float bits;
        std::memcpy(&bits, &t, 4);
        inl[3 * k] = glm::vec4(glm::vec3(tri[3 * t]), bits);
        inl[3 * k + 1] = tri[3 * t + 1];
        inl[3 * k + 2] = tri[3 * t + 2];
    }
    refTris_ = vk::createStorageBuffer(ctx_, inl.data(), inl.size() * sizeof(glm::vec4), "inline triangles");
}

// The lookup data the walk reads, sized for the shared-memory budget when it is cached there.
// Uniform grid: occupancy bits of blocks of 2^shift cells (shift >= kOccupancyShift), with empty
// radii where asked for and not cached. Adaptive grid: with the tree lookup, for each coarse cell
// of 2^shift sub-voxels per axis the deepest split-tree node whose box contains it, where
// descents start; the map lookup reads none, so nothing is built or cached for it.
const GpuGrid::Lookup& GpuGrid::lookup(bool sharedCache, bool emptyRadii, bool treeLookup) {
    // The variant as it takes effect on this grid.
    Lookup want;
    want.treeLookup = usesTreeLookup(treeLookup);
    want.sharedCache = sharedCache && (uniform_ || want.treeLookup);
    want.emptyRadii = uniform_ && emptyRadii && !want.sharedCache;
    want.radiiAsked = want.emptyRadii;
    for (const std::unique_ptr<Lookup>& l : lookups_)
        if (l->sharedCache == want.sharedCache && l->radiiAsked == want.radiiAsked && l->treeLookup == want.treeLookup)
            return *l;
    // The pool holds two sets per variant a grid can have; asking again for one returns it.
    if (lookups_.size() >= kMaxLookups)
        throw Error("grid lookup variants: more than " + std::to_string(kMaxLookups) + " asked for one grid");
    if (adaptive_ && !want.treeLookup) ensureMap();

    auto l = std::make_unique<Lookup>(std::move(want));
    const uint32_t limit = ctx_.limits().maxComputeSharedMemorySize;
    const uint32_t budgetWords = std::max(1u, std::min(kSharedCacheBytes, limit > 1024 ? limit - 1024 : limit) / 4);
    if (uniform_) {
        l->occ = buildOccupancy(*uniform_, l->sharedCache ? budgetWords : 0u, kOccupancyShift);
        const uint64_t blocks = uint64_t(l->occ.blocks.x) * l->occ.blocks.y * l->occ.blocks.z;
        uint64_t occupied = 0;
        for (uint32_t i = 0; i < blocks; ++i) occupied += gpu::occupancyBit(l->occ.words[gpu::occupancyWord(i)], i);
        l->emptyBlockFraction = blocks ? double(blocks - occupied) / double(blocks) : 0.0;
        l->skipEmpty = l->emptyBlockFraction >= kMinEmptyBlockFraction;
        l->emptyRadii = l->emptyRadii && l->skipEmpty;
        if (l->emptyRadii) addEmptyRadii(l->occ);
    } else if (l->treeLookup) {
        buildStartNodes(l->occ, l->sharedCache ? budgetWords : kMaxStartNodes);
    } else {
        l->occ.words = {0u};
    }
    l->sharedWords = l->sharedCache ? std::max<uint32_t>(1, uint32_t(l->occ.words.size())) : 1;
    if (l->sharedCache && l->sharedWords * 4 > limit)
        throw Error("shared-memory cache needs " + std::to_string(l->sharedWords * 4) +
                    " bytes, more than maxComputeSharedMemorySize (" + std::to_string(limit) + ")");
    const std::vector<uint32_t>& data = l->occ.radii.empty() ? l->occ.words : l->occ.radii;
    l->buffer = vk::createStorageBuffer(ctx_, data.data(), data.size() * 4, "grid lookup data");
    lookups_.push_back(std::move(l));
    return *lookups_.back();
}

VkDescriptorSet GpuGrid::descriptorSet(const Lookup& l, bool inlineTriangles) {
    const bool inl = inlineTriangles && refTrisAvailable_;
    VkDescriptorSet& set = l.sets[inl ? 1 : 0];
    if (set != VK_NULL_HANDLE) return set;
    if (inl) ensureInlineTriangles();
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool_.get();
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = setLayout_.ptr();
    VK_CHECK(vkAllocateDescriptorSets(ctx_.device(), &ai, &set));
    writeSet(l, inl, set);
    return set;
}

// Adaptive tree lookup: the coarsest level of at most maxWords coarse cells, each holding the
// deepest split-tree node whose box contains it.
void GpuGrid::buildStartNodes(Occupancy& occ, uint32_t maxWords) const {
    const AdaptiveGrid& g = *adaptive_;
    auto blocksFor = [&](uint32_t s) { return (g.lattice + glm::uvec3((1u << s) - 1)) >> s; };
    while (uint64_t(blocksFor(occ.shift).x) * blocksFor(occ.shift).y * blocksFor(occ.shift).z > maxWords) ++occ.shift;
    occ.blocks = blocksFor(occ.shift);
    occ.words.resize(size_t(occ.blocks.x) * occ.blocks.y * occ.blocks.z);
    for (uint32_t z = 0; z < occ.blocks.z; ++z)
        for (uint32_t y = 0; y < occ.blocks.y; ++y)
            for (uint32_t x = 0; x < occ.blocks.x; ++x) {
                const glm::uvec3 lo = glm::uvec3(x, y, z) << occ.shift;
                const glm::uvec3 hi = glm::min((glm::uvec3(x, y, z) + 1u) << occ.shift, g.lattice);
                uint32_t node = 0;
                for (;;) {
                    const AdaptiveNode& n = g.tree[node];
                    const uint32_t axis = n.axisPlane & 3u, plane = n.axisPlane >> 2;
                    if (axis == 3u) break;
                    if (hi[axis] <= plane) node = node + 1;
                    else if (lo[axis] >= plane) node = n.right;
                    else break;
                }
                occ.words[x + occ.blocks.x * (y + occ.blocks.y * z)] = node;
            }
}

// What each storage binding of a grid set binds: this grid's arrays (the inline triangle copies,
// or the placeholder in their binding; the map or its placeholder) and the variant's lookup buffer.
void GpuGrid::boundBuffers(const Lookup& l, bool inlineTriangles, const vk::Buffer* bufs[gpu::kBindingCount]) const {
    bufs[gpu::kBindingCellStart] = &cellStart_;
    bufs[gpu::kBindingRefs] = &refs_;
    bufs[gpu::kBindingOccupancy] = &l.buffer;
    bufs[gpu::kBindingVoxels] = &voxels_;
    bufs[gpu::kBindingTree] = &tree_;
    bufs[gpu::kBindingVoxelMap] = voxelMap_.get() ? &voxelMap_ : &placeholder_;
    bufs[gpu::kBindingRefTris] = inlineTriangles ? &refTris_ : &placeholder_;
}

bool GpuGrid::texelLoadsAvailable(const Lookup& l, bool inlineTriangles) const {
    if (refChunkShift_ || cellChunkShift_) return false;
    const vk::Buffer* bufs[gpu::kBindingCount] = {};
    boundBuffers(l, inlineTriangles && refTrisAvailable_, bufs);
    return texelViewsFit(ctx_, bufs);
}

// The texel view t of buffer b, made the first time a set binds it.
VkBufferView GpuGrid::texelView(const vk::Buffer& b, const gpu::TexelBindingDecl& t) {
    for (const TexelView& v : views_)
        if (v.buffer == b.get() && v.binding == t.binding) return v.view.get();
    views_.push_back({b.get(), t.binding, createTexelView(ctx_, b, t)});
    return views_.back().view.get();
}

// A grid set: the buffers boundBuffers names, each texel binding a view of its source's buffer.
void GpuGrid::writeSet(const Lookup& l, bool inlineTriangles, VkDescriptorSet set) {
    const vk::Buffer* bufs[gpu::kBindingCount] = {};
    boundBuffers(l, inlineTriangles, bufs);
    VkDescriptorBufferInfo infos[gpu::kBindingCount];
    VkBufferView views[gpu::kBindingCount];
    VkWriteDescriptorSet writes[gpu::kBindingCount];
    uint32_t n = 0;
    for (const gpu::BindingDecl& b : gpu::kBindings) {
        if (b.set != gpu::kSetGrid) continue;
        writes[n] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[n].dstSet = set;
        writes[n].dstBinding = b.binding;
        writes[n].descriptorCount = 1;
        writes[n].descriptorType = traceDescriptorType(b.type);
        if (b.type == gpu::BindingType::UniformTexel) {
            // A texel view of the buffer its storage binding names (kTexelBindings).
            const gpu::TexelBindingDecl& t = *gpu::texelBinding(b.binding);
            views[n] = texelView(*bufs[t.source], t);
            writes[n].pTexelBufferView = &views[n];
        } else {
            // Arrays bound in chunks take their first chunk here, the rest in writeChunkSlots below.
            const VkDeviceSize range = b.binding == gpu::kBindingRefs        ? chunkRange(refs_.size, 4, refChunkShift_, 0)
                                       : b.binding == gpu::kBindingCellStart ? chunkRange(cellStart_.size, 4, cellChunkShift_, 0)
                                                                             : VK_WHOLE_SIZE;
            infos[n] = {bufs[b.binding]->get(), 0, range};
            writes[n].pBufferInfo = &infos[n];
        }
        ++n;
    }
    vkUpdateDescriptorSets(ctx_.device(), n, writes, 0, nullptr);

    writeChunkSlots(ctx_, set, gpu::kBindingRefChunks, gpu::kRefChunkSlots, refs_, 4, refChunkShift_);
    writeChunkSlots(ctx_, set, gpu::kBindingCellChunks, gpu::kCellChunkSlots, cellStart_, 4, cellChunkShift_);
}

uint32_t refChunkShift(uint64_t refs, uint64_t maxRangeBytes, uint64_t offsetAlignment) {
    return chunkShift(refs, 4, gpu::kRefChunkSlots, maxRangeBytes, offsetAlignment, "grid references",
                      "use the uniform grid, a smaller --lambda or a smaller scene");
}

}  // namespace gt
