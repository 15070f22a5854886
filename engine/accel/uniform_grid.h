#pragma once
// Uniform grid in the compact layout: cellStart[numCells + 1] offsets into one reference array.
// Built on the CPU in three passes (count, prefix sum, insert), each threaded over triangles.
//
// Cells: about lambda·N (gridResolution; N the triangles with area, triangle.h), at most
// maxResPerAxis per axis, and never narrower
// than kMinCellUlps float ulps of the grid box's largest coordinate (grid_common.h; the stats
// record precisionCapped when that cap binds). A triangle is listed in every cell whose box,
// enlarged per side by max(1e-4 of a cell, kInsertionUlps ulps of that coordinate), it
// overlaps (exact SAT); triangles with two equal vertex positions are listed nowhere (the
// watertight test never reports them, triangle.h).
//
// Memory: the cell arrays (8 bytes a cell) are checked against maxBuildBytes before they are
// allocated, the references while they are found (12 bytes each while the build runs: the
// per-thread lists, grown by doubling, and the reference array); a build that would pass the
// limit throws gt::Error naming it.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "accel/grid_common.h"
#include "scene/scene.h"
#include "shared/layout.h"
#include "util/bounds.h"

namespace gt {

struct GridBuildOptions {
    double lambda = 4.0;        // target cells ≈ lambda · triangles
    bool exactInsertion = true; // triangle–box SAT; false = bounding-box insertion
    uint32_t maxResPerAxis = 1024;
    // Insertion enlargement: a triangle goes into every cell whose box, grown by this fraction of
    // the cell on each side, it overlaps, so float rounding in the walk near a cell boundary
    // cannot lose a hit. 0 = the exact cell boxes (measured by `gridtrace accuracy`).
    double cellEnlargement = 1e-4;
    double enlargementUlps = kInsertionUlps;  // ... and at least this many float ulps of the largest coordinate
    unsigned threads = 0;       // 0 = hardware concurrency
    // Absolute limit on the memory the build allocates, in bytes (0 = none: the caller decides,
    // e.g. defaultBuildByteLimit() in util/memory.h or --max-build-mb).
    uint64_t maxBuildBytes = 0;
};

struct GridStats {
    glm::uvec3 res{0};
    uint64_t cells = 0;
    double emptyFraction = 0;
    double refsPerTriangle = 0;
    uint32_t maxPerCell = 0;
    double meanPerNonEmptyCell = 0;
    uint64_t bytes = 0;  // cellStart + refs + occupancy
    uint64_t peakBuildBytes = 0;   // the most the build held at once (its own accounting)
    bool precisionCapped = false;  // the resolution was reduced to keep cells >= kMinCellUlps ulps wide
    double buildMs = 0;
    std::vector<BuildPhase> phases;  // build phases in order (grid_common.h)
    std::string summary() const;  // multi-line human-readable
};

struct UniformGrid {
    Bounds box;               // grid box (scene bounds, padded so no axis has zero extent)
    glm::uvec3 res{1};        // cells per axis
    glm::vec3 cellSize{1};    // box extent / res
    glm::dvec3 enlarge{0};    // enlargement of cell boxes per side used for insertion
    HugeVector<uint32_t> cellStart;  // numCells + 1
    HugeVector<uint32_t> refs;       // triangle indices
    GridStats stats;

    uint64_t cellCount() const { return uint64_t(res.x) * res.y * res.z; }
    uint32_t cellIndex(glm::uvec3 c) const { return c.x + res.x * (c.y + res.y * c.z); }
    // Cell box in double precision (as used for insertion).
    Boundsd cellBounds(glm::uvec3 c) const;
};

// Resolution heuristic: per-axis proportional to the box extent, about lambda·N cells in all.
glm::uvec3 gridResolution(const Bounds& box, size_t triangles, double lambda, uint32_t maxPerAxis);

UniformGrid buildUniformGrid(const Scene& scene, const GridBuildOptions& options = {});

// What a build with these options would make, without building it: the resolution and cells
// exactly, the references estimated from `samples` triangles spread over the scene, each
// counted as the build counts it (for checking what fits a device before building).
struct UniformGridEstimate {
    glm::uvec3 res{0};
    uint64_t cells = 0;
    uint64_t refs = 0;
    double refsPerTriangle = 0;
};
UniformGridEstimate estimateUniformGrid(const Scene& scene, const GridBuildOptions& options, size_t samples = 4096);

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
