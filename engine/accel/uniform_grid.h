#pragma once
// Uniform grid in the compact layout: cellStart[numCells + 1] offsets into one reference array.
// Built on the CPU in three passes (count, prefix sum, insert), each threaded over triangles.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "shared/layout.h"
#include "util/bounds.h"

namespace gt {

struct GridBuildOptions {
    double lambda = 4.0;        // target cells ≈ lambda · triangles
    bool exactInsertion = true; // triangle–box SAT; false = bounding-box insertion
    uint32_t maxResPerAxis = 1024;
    unsigned threads = 0;       // 0 = hardware concurrency
    uint64_t maxBuildBytes = 0; // absolute limit on the build's memory (0 = none)
};

struct GridStats {
    glm::uvec3 res{0};
    uint64_t cells = 0;
    double emptyFraction = 0;
    double refsPerTriangle = 0;
    uint32_t maxPerCell = 0;
    double meanPerNonEmptyCell = 0;
    uint64_t bytes = 0;  // cellStart + refs + occupancy
    double buildMs = 0;
    std::vector<std::pair<std::string, double>> phaseMs;  // build phases in order, wall-clock ms
    std::string summary() const;  // multi-line human-readable
};

struct UniformGrid {
    Bounds box;               // grid box (scene bounds, padded so no axis has zero extent)
    glm::uvec3 res{1};        // cells per axis
    glm::vec3 cellSize{1};    // box extent / res
    std::vector<uint32_t> cellStart;  // numCells + 1
    std::vector<uint32_t> refs;       // triangle indices
    GridStats stats;

    uint64_t cellCount() const { return uint64_t(res.x) * res.y * res.z; }
    uint32_t cellIndex(glm::uvec3 c) const { return c.x + res.x * (c.y + res.y * c.z); }
    // Cell box in double precision (as used for insertion).
    Boundsd cellBounds(glm::uvec3 c) const;
};

// Resolution heuristic: per-axis proportional to the box extent, about lambda·N cells in all.
glm::uvec3 gridResolution(const Bounds& box, size_t triangles, double lambda, uint32_t maxPerAxis);

UniformGrid buildUniformGrid(const Scene& scene, const GridBuildOptions& options = {});

// Occupancy bitmask over macro blocks of 2^shift cells per axis (bit set = some cell of the
// block is non-empty), as the shader reads it. Chooses the smallest shift whose mask fits in
// maxWords 32-bit words (maxWords = 0: no limit) and is at least minShift. The traversal also
// crosses an empty block in one step, so a coarser level skips empty space faster.
struct Occupancy {
    uint32_t shift = 0;
    glm::uvec3 blocks{1};
    std::vector<uint32_t> words;
    // Optional (addEmptyRadii): per block one byte, 4 per word in block order, low byte first:
    // 0 for an occupied block, else its Chebyshev distance in blocks to the nearest occupied
    // block, capped at 255. A block of radius D lies in a cube of (2D - 1)^3 empty blocks, which
    // the walks cross in one step (empty-space skipping by distance, Cohen & Sheffer 1994).
    std::vector<uint32_t> radii;
    uint32_t index(glm::uvec3 block) const { return block.x + blocks.x * (block.y + blocks.y * block.z); }
    bool occupied(glm::uvec3 block) const {
        const uint32_t i = index(block);
        return gpu::occupancyBit(words[gpu::occupancyWord(i)], i);
    }
    uint32_t radius(glm::uvec3 block) const {
        const uint32_t i = index(block);
        return gpu::radiusByte(radii[gpu::radiusWord(i)], i);
    }
};
Occupancy buildOccupancy(const UniformGrid& grid, uint32_t maxWords, uint32_t minShift = 0);
// Fills occ.radii from occ.words (a breadth-first search over the 26 neighbours of each block).
void addEmptyRadii(Occupancy& occ);

}  // namespace gt
