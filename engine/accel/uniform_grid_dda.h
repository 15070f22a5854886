#pragma once
// CPU 3DDDA over the uniform grid: the same algorithm, the same float arithmetic and the same
// tie rule as shaders/dda_uniform.glsl, so tests can check what the shader does step by step
// (cells visited, step bound) and compare hits without a GPU.
#include <cstdint>
#include <functional>
#include <limits>

#include <glm/glm.hpp>

#include "accel/triangle.h"  // the triangle test of both walks
#include "accel/uniform_grid.h"
#include "scene/scene.h"

namespace gt {

// Calls visit(cell, tExit) for each non-empty-block cell the ray segment [tMin, tMax] passes,
// in order, until visit returns true or the ray leaves the grid; empty occupancy blocks are
// crossed in one step, as the shader does (with occ.radii, the cube of empty blocks around
// the block). Returns the number of steps taken (cells visited +
// blocks crossed), which never exceeds uniformGridStepBound().
uint32_t walkUniformGrid(const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o, const glm::vec3& d,
                         float tMin, float tMax,
                         const std::function<bool(const glm::ivec3& cell, float tExit)>& visit);

// The loop bound the shader uses: nx + ny + nz + 3 cells.
inline uint32_t uniformGridStepBound(const UniformGrid& g) { return g.res.x + g.res.y + g.res.z + 3; }

struct CpuHit {
    float t = std::numeric_limits<float>::infinity();
    uint32_t prim = 0xFFFFFFFFu;
    uint32_t cellsVisited = 0;
    uint32_t trisTested = 0;
    bool hit() const { return prim != 0xFFFFFFFFu; }
};

// The loop over one cell's or voxel's references refs[begin, end) both CPU walks run, as the
// shader's: each triangle but skipPrim tested (counted in hit.trisTested) for a hit in
// [tMin, min(hit.t, tMax)], the nearest kept in `hit`. True when anyHit and one was found.
bool testRefs(const Scene& scene, const uint32_t* refs, uint32_t begin, uint32_t end, const RayShear& sh,
              const glm::vec3& o, float tMin, float tMax, bool anyHit, uint32_t skipPrim, CpuHit& hit);

// Nearest hit (or any hit) through the grid, exactly as the shader's traceUniform.
CpuHit traceUniformCpu(const Scene& scene, const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o,
                       const glm::vec3& d, float tMin = 0.0f, float tMax = std::numeric_limits<float>::infinity(), bool anyHit = false,
                       uint32_t skipPrim = 0xFFFFFFFFu);

}  // namespace gt
