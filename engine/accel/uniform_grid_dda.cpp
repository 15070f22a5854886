#include "accel/uniform_grid_dda.h"

#include "accel/grid_common.h"
#include "accel/triangle.h"

#include <algorithm>
#include <cmath>

namespace gt {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace

uint32_t walkUniformGrid(const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o, const glm::vec3& d,
                         float tMin, float tMax, const std::function<bool(const glm::ivec3&, float)>& visit) {
    const glm::vec3 gmin = grid.box.lo, gmax = grid.box.hi;
    const glm::ivec3 res(grid.res);
    const glm::vec3 invCell = glm::vec3(grid.res) / (gmax - gmin);
    const glm::vec3 cs = grid.cellSize;

    // Clip to the grid box.
    float tEnter, tLeave;
    glm::vec3 invD;
    if (!clipRayToBox(grid.box, o, d, tMin, tMax, tEnter, tLeave, invD)) return 0;

    // Entry cell and per-axis boundary distances.
    const glm::vec3 p = o + d * tEnter;
    glm::ivec3 cell, stp;
    glm::vec3 tNext;
    for (int k = 0; k < 3; ++k) {
        cell[k] = std::clamp(int(std::floor((p[k] - gmin[k]) * invCell[k])), 0, res[k] - 1);
        stp[k] = d[k] > 0.0f ? 1 : (d[k] < 0.0f ? -1 : 0);
        tNext[k] = d[k] == 0.0f ? kInf : (gmin[k] + float(cell[k] + (d[k] > 0.0f)) * cs[k] - o[k]) * invD[k];
    }

    const uint32_t bound = uniformGridStepBound(grid);
    const uint32_t shift = occ.shift;
    auto blockOccupied = [&](const glm::ivec3& c) { return occ.occupied(glm::uvec3(c) >> shift); };
    auto boundary = [&](int k, int c) { return (gmin[k] + float(c) * cs[k] - o[k]) * invD[k]; };
    uint32_t visited = 0;
    for (uint32_t i = 0; i < bound; ++i) {
        ++visited;
        if (!blockOccupied(cell)) {
            // Cross the empty block in one step (see the shader for the rule); with radii, the
            // cube of empty blocks around it.
            const glm::ivec3 block(glm::uvec3(cell) >> shift);
            const int r = occ.radii.empty() ? 0 : int(occ.radius(glm::uvec3(block))) - 1;
            const glm::ivec3 blo = glm::max(block - r, glm::ivec3(0)) << int(shift);
            const glm::ivec3 bhi = glm::min((block + r + 1) << int(shift), res);
            glm::vec3 tb;
            for (int k = 0; k < 3; ++k) tb[k] = d[k] == 0.0f ? kInf : boundary(k, d[k] > 0.0f ? bhi[k] : blo[k]);
            const float tOut = std::min({tb.x, tb.y, tb.z});
            if (tOut >= tLeave) break;
            const int axis = (tb.x < tb.y) ? ((tb.x < tb.z) ? 0 : 2) : ((tb.y < tb.z) ? 1 : 2);
            glm::ivec3 next;
            for (int k = 0; k < 3; ++k) {
                next[k] = std::clamp(int(std::floor((o[k] + tOut * d[k] - gmin[k]) * invCell[k])), blo[k], bhi[k] - 1);
                next[k] = d[k] > 0.0f ? std::max(next[k], cell[k]) : std::min(next[k], cell[k]);
            }
            next[axis] = d[axis] > 0.0f ? bhi[axis] : blo[axis] - 1;
            if (next[axis] < 0 || next[axis] >= res[axis]) break;
            cell = next;
            for (int k = 0; k < 3; ++k) tNext[k] = d[k] == 0.0f ? kInf : boundary(k, cell[k] + (d[k] > 0.0f));
            continue;
        }
        const float tExit = std::min({tNext.x, tNext.y, tNext.z});
        if (visit(cell, tExit)) break;
        if (tExit >= tLeave) break;
        // Nearest boundary; on ties the higher axis steps first.
        const int axis = (tNext.x < tNext.y) ? ((tNext.x < tNext.z) ? 0 : 2) : ((tNext.y < tNext.z) ? 1 : 2);
        cell[axis] += stp[axis];
        if (cell[axis] < 0 || cell[axis] >= res[axis]) break;
        tNext[axis] = boundary(axis, cell[axis] + (d[axis] > 0.0f));
    }
    return visited;
}

CpuHit traceUniformCpu(const Scene& scene, const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o,
                       const glm::vec3& d, float tMin, float tMax, bool anyHit, uint32_t skipPrim) {
    CpuHit hit;
    const RayShear sh = makeShear(d);
    hit.cellsVisited = walkUniformGrid(grid, occ, o, d, tMin, tMax, [&](const glm::ivec3& c, float tExit) {
        const uint32_t ci = grid.cellIndex(glm::uvec3(c));
        for (uint32_t k = grid.cellStart[ci]; k < grid.cellStart[ci + 1]; ++k) {
            const uint32_t tri = grid.refs[k];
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
        return hit.hit() && hit.t <= tExit;
    });
    return hit;
}

}  // namespace gt
