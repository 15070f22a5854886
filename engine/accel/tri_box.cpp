#include "accel/tri_box.h"

#include <algorithm>
#include <cmath>

namespace gt {

namespace {

// True if `axis` separates the triangle (vertices relative to the box centre) from the box:
// the triangle's projection interval lies strictly outside [-r, r], r = the box's projected
// half-width. Touching (an interval endpoint equal to ±r) is not a separation. A zero axis
// (parallel edges) projects everything to 0 and never separates, so no normalisation (and no
// NaN) is needed, which also keeps degenerate triangles safe.
bool separatedOn(const glm::dvec3& axis, const glm::dvec3& half, const glm::dvec3& v0,
                 const glm::dvec3& v1, const glm::dvec3& v2) {
    const double p0 = glm::dot(axis, v0);
    const double p1 = glm::dot(axis, v1);
    const double p2 = glm::dot(axis, v2);
    const double r = half.x * std::abs(axis.x) + half.y * std::abs(axis.y) + half.z * std::abs(axis.z);
    const double lo = std::min({p0, p1, p2});
    const double hi = std::max({p0, p1, p2});
    return lo > r || hi < -r;
}

}  // namespace

bool triangleOverlapsBox(const glm::dvec3& boxCenter, const glm::dvec3& boxHalf,
                         const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    // Work in the box's frame: centre at the origin.
    const glm::dvec3 v0 = a - boxCenter;
    const glm::dvec3 v1 = b - boxCenter;
    const glm::dvec3 v2 = c - boxCenter;

    // 1. The three box face normals: the triangle's bounding box against the box.
    for (int k = 0; k < 3; ++k) {
        const double lo = std::min({v0[k], v1[k], v2[k]});
        const double hi = std::max({v0[k], v1[k], v2[k]});
        if (lo > boxHalf[k] || hi < -boxHalf[k]) return false;
    }

    // 2. The triangle normal (zero for a degenerate triangle: then it cannot separate, and the
    //    other axes are complete for a segment or a point). Tested before the edge axes: it
    //    separates most often (the order does not change the answer, only how soon it comes).
    const glm::dvec3 edges[3] = {v1 - v0, v2 - v1, v0 - v2};
    const glm::dvec3 n = glm::cross(edges[0], edges[1]);
    if (separatedOn(n, boxHalf, v0, v1, v2)) return false;

    // 3. The nine cross products of the box axes with the triangle edges.
    for (const glm::dvec3& e : edges) {
        // unit_x × e, unit_y × e, unit_z × e, written out.
        if (separatedOn({0.0, -e.z, e.y}, boxHalf, v0, v1, v2)) return false;
        if (separatedOn({e.z, 0.0, -e.x}, boxHalf, v0, v1, v2)) return false;
        if (separatedOn({-e.y, e.x, 0.0}, boxHalf, v0, v1, v2)) return false;
    }
    return true;
}

}  // namespace gt
