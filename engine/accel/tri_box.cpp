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

// separatedOn for an axis (a, b) in two coordinates (the third component zero), with the box's
// half-widths ha, hb and the vertices' coordinates on those two axes.
inline bool separatedOn2(double a, double b, double ha, double hb, double x0, double y0, double x1, double y1,
                         double x2, double y2) {
    const double p0 = a * x0 + b * y0;
    const double p1 = a * x1 + b * y1;
    const double p2 = a * x2 + b * y2;
    const double r = ha * std::abs(a) + hb * std::abs(b);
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

    // 3. The nine cross products of the box axes with the triangle edges: unit_x × e = (0, -e.z,
    //    e.y) and so on, each with its zero component left out of the sums (adding the ±0 it
    //    contributes changes no value, so the answer is the three-component test's).
    for (const glm::dvec3& e : edges) {
        if (separatedOn2(-e.z, e.y, boxHalf.y, boxHalf.z, v0.y, v0.z, v1.y, v1.z, v2.y, v2.z)) return false;
        if (separatedOn2(e.z, -e.x, boxHalf.x, boxHalf.z, v0.x, v0.z, v1.x, v1.z, v2.x, v2.z)) return false;
        if (separatedOn2(-e.y, e.x, boxHalf.x, boxHalf.y, v0.x, v0.y, v1.x, v1.y, v2.x, v2.y)) return false;
    }
    return true;
}

}  // namespace gt
