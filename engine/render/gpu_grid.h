#pragma once
// One grid on the GPU: its arrays, uploaded once, and per lookup variant a frame asks for (the
// shared-memory cache, empty radii, the adaptive tree lookup) the lookup data and the
// descriptor set (gpu::kSetGrid) that binds them. Several GpuGrids stay resident over one
// GpuScene, and a frame binds one of them (Renderer::setGrid), so switching grids costs nothing.
// The CPU grid must outlive its GpuGrid (lookup variants are built from it on first use).
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/gpu_scene.h"
#include "shared/layout.h"
#include "util/bounds.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/handle.h"

namespace gt {

enum class GridKind { Uniform, Adaptive };
const char* gridKindName(GridKind g);

// How a reference array of `refs` entries is bound: 0 when it fits one descriptor of
// maxRangeBytes, else log2 of the references per chunk (the largest power of two within the
// range). Throws gt::Error when it needs more chunks than the shaders bind (1 + kRefChunkSlots).
uint32_t refChunkShift(uint64_t refs, uint64_t maxRangeBytes, uint64_t offsetAlignment);

class GpuGrid {
public:
    GpuGrid(const vk::Context& ctx, const GpuScene& scene, const UniformGrid& grid);
    GpuGrid(const vk::Context& ctx, const GpuScene& scene, const AdaptiveGrid& grid);
    GpuGrid(const GpuGrid&) = delete;
    GpuGrid& operator=(const GpuGrid&) = delete;

    GridKind kind() const { return uniform_ ? GridKind::Uniform : GridKind::Adaptive; }
    const UniformGrid* uniform() const { return uniform_; }
    const AdaptiveGrid* adaptive() const { return adaptive_; }
    // The region box, cells per axis (adaptive: the lattice), cell size (adaptive: sub-voxel
    // size) and number of cells (adaptive: voxels): what a frame's parameters carry.
    const Bounds& box() const { return uniform_ ? uniform_->box : adaptive_->box; }
    glm::uvec3 res() const { return uniform_ ? uniform_->res : adaptive_->lattice; }
    glm::vec3 cellSize() const { return uniform_ ? uniform_->cellSize : adaptive_->subSize; }
    uint32_t cellCount() const { return uniform_ ? uint32_t(uniform_->cellCount()) : uint32_t(adaptive_->voxels.size()); }
    // Each reference can carry an inline copy of its triangle: they fit the device (they are
    // built and uploaded when a lookup first asks for them).
    bool inlineTrianglesAvailable() const { return refTrisAvailable_; }
    // Whether lookups descend the split tree: asked for, or the build made no map.
    bool usesTreeLookup(bool requested) const { return adaptive_ && (requested || !adaptive_->hasMap()); }
    // References per chunk = 2^refChunkShift() (kSpecRefChunkShift; 0 = bound whole).
    uint32_t refChunkShift() const { return refChunkShift_; }
    // Uniform grid: cell starts per chunk = 2^cellChunkShift() (kSpecCellChunkShift; 0 = bound whole).
    uint32_t cellChunkShift() const { return cellChunkShift_; }
    // Bytes uploaded for this grid so far (lookup variants' data and maps built on first use
    // included).
    uint64_t bytes() const;

    // The lookup data a walk reads, for one combination of the trace options that shape it.
    struct Lookup {
        bool sharedCache = false, emptyRadii = false, treeLookup = false;  // the variant, as in force
        bool radiiAsked = false;     // emptyRadii as asked (before a grid without empty blocks
                                     // turns it off): with the other flags, the cache's key
        Occupancy occ;               // uniform: occupancy bits (+ radii); adaptive tree lookup: start
                                     // nodes in occ.words; map lookup: one unused word
        uint32_t sharedWords = 1;    // 32-bit words the shared-memory cache holds (1 when off)
        double emptyBlockFraction = 0;  // uniform grid: occupancy blocks without triangles
        bool skipEmpty = false;      // uniform grid: empty cells check their block (kSpecSkipEmpty)
        vk::Buffer buffer;           // what kBindingOccupancy binds
        // gpu::kSetGrid: this grid's arrays and this buffer, [0] with the references alone, [1]
        // with the inline triangle copies; each made on first use (GpuGrid::descriptorSet).
        mutable VkDescriptorSet sets[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
    };
    // Built, uploaded and given its descriptor set on first use, then kept: toggling an option
    // back costs nothing. Not thread-safe (the thread that records frames calls it).
    const Lookup& lookup(bool sharedCache, bool emptyRadii, bool treeLookup);
    // The set a frame binds with lookup l: with the inline triangle copies (uploaded on first
    // use; only where inlineTrianglesAvailable()) or with the references alone. The lookup data
    // does not depend on the choice, so switching it allocates and writes one set, once.
    VkDescriptorSet descriptorSet(const Lookup& l, bool inlineTriangles);
    // The arrays set descriptorSet(l, inlineTriangles) binds (call it first: it uploads the map
    // and the inline copies) and lookup l's data fit the device's texel-buffer views
    // (maxTexelBufferElements) and none is bound in chunks, so the walk may read them through
    // texelFetch (kSpecTexelLoads).
    bool texelLoadsAvailable(const Lookup& l, bool inlineTriangles) const;

    // What a frame binds with lookup l and reads, per structure (name, bytes), placeholders
    // left out; inline triangles only where the frame reads them.
    std::vector<std::pair<const char*, uint64_t>> boundBytes(const Lookup& l, bool inlineTriangles) const;

private:
    GpuGrid(const vk::Context& ctx, const GpuScene& scene, const UniformGrid* uniform, const AdaptiveGrid* adaptive);
    void uploadUniform();
    void uploadAdaptive();
    void uploadRefs(const HugeVector<uint32_t>& refs, const char* what);
    void ensureInlineTriangles();
    void buildStartNodes(Occupancy& occ, uint32_t maxWords) const;
    void boundBuffers(const Lookup& l, bool inlineTriangles, const vk::Buffer* bufs[gpu::kBindingCount]) const;
    void writeSet(const Lookup& l, bool inlineTriangles, VkDescriptorSet set);
    VkBufferView texelView(const vk::Buffer& b, const gpu::TexelBindingDecl& t);
    void ensureMap();

    const vk::Context& ctx_;
    const GpuScene& scene_;
    const UniformGrid* uniform_ = nullptr;  // exactly one of the two is set
    const AdaptiveGrid* adaptive_ = nullptr;
    bool refTrisAvailable_ = false;
    uint32_t refChunkShift_ = 0, cellChunkShift_ = 0;
    // The maps and the inline triangle copies are uploaded on first use (a lookup that reads
    // them); until then, and for the uniform grid's maps, their bindings take the placeholder.
    vk::Buffer cellStart_, refs_, voxels_, tree_, voxelMap_, refTris_, placeholder_;
    vk::UniqueDescriptorSetLayout setLayout_;
    vk::UniqueDescriptorPool pool_;
    std::vector<std::unique_ptr<Lookup>> lookups_;
    // Texel-buffer views of the arrays the walk can read through texelFetch (kSpecTexelLoads),
    // made when a set first binds them.
    struct TexelView {
        VkBuffer buffer;
        uint32_t binding;
        vk::UniqueBufferView view;
    };
    std::vector<TexelView> views_;
};

}  // namespace gt
