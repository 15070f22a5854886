#include "accel/bricked_map.h"

#include <algorithm>

#include "shared/layout.h"
#include "util/error.h"

namespace gt {

namespace {

// The voxel indices of one block's slots (past the lattice's end: the block's first voxel).
void gatherBlock(const AdaptiveGrid& g, glm::uvec3 block, uint32_t (&slots)[gpu::kBrickCells]) {
    const glm::uvec3 lo = block * gpu::kBrickEdge;
    const uint32_t first = g.lookupMap(lo);
    for (uint32_t z = 0; z < gpu::kBrickEdge; ++z)
        for (uint32_t y = 0; y < gpu::kBrickEdge; ++y)
            for (uint32_t x = 0; x < gpu::kBrickEdge; ++x) {
                const glm::uvec3 c = lo + glm::uvec3(x, y, z);
                const bool inside = c.x < g.lattice.x && c.y < g.lattice.y && c.z < g.lattice.z;
                slots[gpu::brickSlot(x, y, z)] = inside ? g.lookupMap(c) : first;
            }
}

// Appends the block's brick and returns its table entry.
uint32_t addBrick(BrickedMap& m, const uint32_t (&slots)[gpu::kBrickCells]) {
    const auto [mn, mx] = std::minmax_element(std::begin(slots), std::end(slots));
    if (*mn == *mx) {
        ++m.uniformBlocks;
        return gpu::kBrickUniform | *mn;
    }
    const uint64_t word = m.bricks.size();
    if (word > gpu::kBrickOffsetMask) throw Error("bricked voxel map: more than 2^30 words of bricks");
    if (*mx - *mn <= 0xFFFFu) {
        ++m.narrowBricks;
        m.bricks.push_back(*mn);
        for (uint32_t s = 0; s < gpu::kBrickCells; s += 2)
            m.bricks.push_back((slots[s] - *mn) | ((slots[s + 1] - *mn) << 16));
        return gpu::kBrickNarrow | uint32_t(word);
    }
    ++m.wideBricks;
    m.bricks.insert(m.bricks.end(), std::begin(slots), std::end(slots));
    return uint32_t(word);
}

}  // namespace

BrickedMap buildBrickedMap(const AdaptiveGrid& g) {
    if (!g.hasMap()) throw Error("bricked voxel map: the adaptive grid has no per-sub-voxel map");
    if (g.voxels.size() >= gpu::kBrickUniform) throw Error("bricked voxel map: voxel indices need 31 bits or fewer");
    BrickedMap m;
    m.blocks = (g.lattice + glm::uvec3(gpu::kBrickEdge - 1)) >> gpu::kBrickShift;
    m.table.resize(size_t(m.blocks.x) * m.blocks.y * m.blocks.z);
    uint32_t slots[gpu::kBrickCells];
    for (uint32_t z = 0; z < m.blocks.z; ++z)
        for (uint32_t y = 0; y < m.blocks.y; ++y)
            for (uint32_t x = 0; x < m.blocks.x; ++x) {
                gatherBlock(g, {x, y, z}, slots);
                m.table[x + m.blocks.x * (y + size_t(m.blocks.y) * z)] = addBrick(m, slots);
            }
    if (m.bricks.empty()) m.bricks.push_back(0u);  // a storage buffer may not be empty
    return m;
}

uint32_t BrickedMap::lookup(glm::uvec3 c) const {
    const glm::uvec3 b = c >> gpu::kBrickShift;
    const uint32_t entry = table[b.x + blocks.x * (b.y + size_t(blocks.y) * b.z)];
    if (gpu::brickIsUniform(entry)) return gpu::brickVoxel(entry);
    const uint32_t slot = gpu::brickSlot(c.x, c.y, c.z);
    const uint32_t base = bricks[gpu::brickWord(entry)];
    return gpu::brickSlotVoxel(entry, slot, bricks[gpu::brickSlotWord(entry, slot)], base);
}

}  // namespace gt
