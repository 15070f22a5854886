// The adaptive grid's per-sub-voxel map in bricks: a coarse table over blocks of
// gpu::kBrickEdge^3 sub-voxels where a block that lies in one voxel stores that voxel, and only
// the other blocks keep a brick of per-sub-voxel indices (16-bit offsets from a base where they
// fit). Encoding in shaders/shared/layout.h; dda_adaptive.glsl reads it as lookup() does.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "accel/adaptive_grid.h"

namespace gt {

struct BrickedMap {
    glm::uvec3 blocks{0};          // blocks per axis: ceil(lattice / kBrickEdge)
    std::vector<uint32_t> table;   // one entry per block (x fastest)
    std::vector<uint32_t> bricks;  // wide and narrow bricks, where the table points
    uint32_t uniformBlocks = 0, narrowBricks = 0, wideBricks = 0;

    uint64_t bytes() const { return uint64_t(table.size() + bricks.size()) * 4; }
    // The voxel containing lattice coordinate c (inside the lattice), decoded as the shader does.
    uint32_t lookup(glm::uvec3 c) const;
};

// The bricked form of grid.voxelMap (which must exist: grid.hasMap()). Sub-voxels of a block
// that lie past the lattice's end do not count; their slots repeat the block's first voxel.
BrickedMap buildBrickedMap(const AdaptiveGrid& grid);

}  // namespace gt
