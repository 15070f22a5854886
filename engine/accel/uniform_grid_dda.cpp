#include "accel/uniform_grid_dda.h"

#include "accel/grid_common.h"
#include "accel/triangle.h"

#include <algorithm>
#include <cmath>

namespace gt {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// The float state of one walk, as the shader holds it.
struct UniformWalk {
    glm::vec3 gmin, invCell, cs, invD;
    glm::ivec3 res;
    const glm::vec3& o;
    const glm::vec3& d;
    // Distance along the ray to the cell boundary plane c on axis k.
    float boundary(int k, int c) const { return (gmin[k] + float(c) * cs[k] - o[k]) * invD[k]; }
};

// Crosses the empty occupancy block holding `cell` in one step (with radii, the cube of empty
// blocks around it): cell becomes the first cell past it, tNext that cell's boundaries. False
// when the ray leaves the grid or its segment (tLeave) first.
bool crossEmptyBlock(const UniformWalk& w, const Occupancy& occ, float tLeave, glm::ivec3& cell, glm::vec3& tNext) {
    const int shift = int(occ.shift);
    const glm::ivec3 block(glm::uvec3(cell) >> uint32_t(shift));
    const int r = occ.radii.empty() ? 0 : int(occ.radius(glm::uvec3(block))) - 1;
    const glm::ivec3 blo = glm::max(block - r, glm::ivec3(0)) << shift;
    const glm::ivec3 bhi = glm::min((block + r + 1) << shift, w.res);
    glm::vec3 tb;
    for (int k = 0; k < 3; ++k) tb[k] = w.d[k] == 0.0f ? kInf : w.boundary(k, w.d[k] > 0.0f ? bhi[k] : blo[k]);
    const float tOut = std::min({tb.x, tb.y, tb.z});
    if (tOut >= tLeave) return false;
    const int axis = (tb.x < tb.y) ? ((tb.x < tb.z) ? 0 : 2) : ((tb.y < tb.z) ? 1 : 2);
    glm::ivec3 next;
    for (int k = 0; k < 3; ++k) {
        next[k] = std::clamp(int(std::floor((w.o[k] + tOut * w.d[k] - w.gmin[k]) * w.invCell[k])), blo[k], bhi[k] - 1);
        next[k] = w.d[k] > 0.0f ? std::max(next[k], cell[k]) : std::min(next[k], cell[k]);
    }
    next[axis] = w.d[axis] > 0.0f ? bhi[axis] : blo[axis] - 1;
    if (next[axis] < 0 || next[axis] >= w.res[axis]) return false;
    cell = next;
    for (int k = 0; k < 3; ++k) tNext[k] = w.d[k] == 0.0f ? kInf : w.boundary(k, cell[k] + (w.d[k] > 0.0f));
    return true;
}

}  // namespace

uint32_t walkUniformGrid(const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o, const glm::vec3& d,
                         float tMin, float tMax, const std::function<bool(const glm::ivec3&, float)>& visit) {
    UniformWalk w{grid.box.lo, glm::vec3(grid.res) / (grid.box.hi - grid.box.lo), grid.cellSize, glm::vec3(0),
                  glm::ivec3(grid.res), o, d};

    // Clip to the grid box.
    float tEnter, tLeave;
    if (!clipRayToBox(grid.box, o, d, tMin, tMax, tEnter, tLeave, w.invD)) return 0;

    // Entry cell and per-axis boundary distances.
    const glm::vec3 p = o + d * tEnter;
    glm::ivec3 cell, stp;
    glm::vec3 tNext;
    for (int k = 0; k < 3; ++k) {
        cell[k] = std::clamp(int(std::floor((p[k] - w.gmin[k]) * w.invCell[k])), 0, w.res[k] - 1);
        stp[k] = d[k] > 0.0f ? 1 : (d[k] < 0.0f ? -1 : 0);
        tNext[k] = d[k] == 0.0f ? kInf : (w.gmin[k] + float(cell[k] + (d[k] > 0.0f)) * w.cs[k] - o[k]) * w.invD[k];
    }

    // Steps: an empty block is crossed in one (see the shader for the rule), a cell of an
    // occupied block is visited and left across its nearest boundary (ties: the higher axis).
    const uint32_t bound = uniformGridStepBound(grid);
    uint32_t visited = 0;
    for (uint32_t i = 0; i < bound; ++i) {
        ++visited;
        if (!occ.occupied(glm::uvec3(cell) >> occ.shift)) {
            if (!crossEmptyBlock(w, occ, tLeave, cell, tNext)) break;
            continue;
        }
        const float tExit = std::min({tNext.x, tNext.y, tNext.z});
        if (visit(cell, tExit)) break;
        if (tExit >= tLeave) break;
        const int axis = (tNext.x < tNext.y) ? ((tNext.x < tNext.z) ? 0 : 2) : ((tNext.y < tNext.z) ? 1 : 2);
        cell[axis] += stp[axis];
        if (cell[axis] < 0 || cell[axis] >= w.res[axis]) break;
        tNext[axis] = w.boundary(axis, cell[axis] + (d[axis] > 0.0f));
    }
    return visited;
}

CpuHit traceUniformCpu(const Scene& scene, const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o,
                       const glm::vec3& d, float tMin, float tMax, bool anyHit, uint32_t skipPrim) {
    CpuHit hit;
    const RayShear sh = makeShear(d);
    hit.cellsVisited = walkUniformGrid(grid, occ, o, d, tMin, tMax, [&](const glm::ivec3& c, float tExit) {
        const uint32_t ci = grid.cellIndex(glm::uvec3(c));
        if (testRefs(scene, grid.refs.data(), grid.cellStart[ci], grid.cellStart[ci + 1], sh, o, tMin, tMax, anyHit, skipPrim, hit))
            return true;
        return hit.hit() && hit.t <= tExit;
    });
    return hit;
}

bool testRefs(const Scene& scene, const uint32_t* refs, uint32_t begin, uint32_t end, const RayShear& sh,
              const glm::vec3& o, float tMin, float tMax, bool anyHit, uint32_t skipPrim, CpuHit& hit) {
    for (uint32_t k = begin; k < end; ++k) {
        const uint32_t tri = refs[k];
        if (tri == skipPrim) continue;
        ++hit.trisTested;
        const glm::uvec3 t = scene.triangles[tri];
        float th;
        if (intersectTriangle(sh, o, scene.vertices[t.x], scene.vertices[t.y], scene.vertices[t.z], tMin,
                              std::min(hit.t, tMax), th)) {
            hit.t = th;
            hit.prim = tri;
            if (anyHit) return true;
        }
    }
    return false;
}

}  // namespace gt
