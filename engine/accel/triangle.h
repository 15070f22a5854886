#pragma once
// The CPU twin of shaders/triangle.glsl: the watertight ray/triangle test of Woop, Benthin and
// Wald (JCGT 2013) in float, with the shader's arithmetic operation for operation, so that the
// CPU walks (traceUniformCpu, traceAdaptiveCpu) and the tests get the bits the GPU gets. Inline:
// the walks call it once per reference.
//
// Per ray: kz = the axis of the largest |d| (ties: z, then y), kx, ky the next two cyclically,
// and the shear Sx = d[kx]/d[kz], Sy = d[ky]/d[kz], Sz = 1/d[kz] that maps the ray onto +z.
// Woop et al. swap kx and ky when d[kz] < 0 to keep the winding; that only negates u, v, w and
// det together, which neither the inside test nor t = (...)/det sees, so the rotation stays
// cyclic (as in triangle.glsl, whose rows of the shear map give the same values: x' = A[kx] −
// Sx·A[kz] and so on, with exact zeros and ones elsewhere). Each vertex is sheared the same way
// in every triangle that uses it, so an edge shared by two triangles gets edge functions of
// exactly opposite sign: no ray slips between them. Nothing here may be contracted into fused
// multiply-adds (the shader marks the edge functions `precise`; x86-64 without -mfma has none).
#include <glm/glm.hpp>

namespace gt {

struct RayShear {
    int kz;        // dominant axis
    glm::vec3 s;   // Sx, Sy, Sz
};

// (v[kx], v[ky], v[kz]) for the cyclic rotation putting kz last.
inline glm::vec3 rotateToShear(const glm::vec3& v, int kz) {
    return kz == 0 ? glm::vec3(v.y, v.z, v.x) : kz == 1 ? glm::vec3(v.z, v.x, v.y) : v;
}

inline RayShear makeShear(const glm::vec3& d) {
    const glm::vec3 ad = glm::abs(d);
    const int kz = (ad.x > ad.y) ? ((ad.x > ad.z) ? 0 : 2) : ((ad.y > ad.z) ? 1 : 2);
    const glm::vec3 dr = rotateToShear(d, kz);
    const float sz = 1.0f / dr.z;
    return {kz, glm::vec3(dr.x * sz, dr.y * sz, sz)};
}

// True for a hit with tMin < t < tMax (t out). The inside test comes before the determinant and
// t, as in the shader.
inline bool intersectTriangle(const RayShear& s, const glm::vec3& o, const glm::vec3& v0, const glm::vec3& v1,
                              const glm::vec3& v2, float tMin, float tMax, float& t) {
    const glm::vec3 a = rotateToShear(v0 - o, s.kz), b = rotateToShear(v1 - o, s.kz), c = rotateToShear(v2 - o, s.kz);
    const float ax = a.x - s.s.x * a.z, ay = a.y - s.s.y * a.z;
    const float bx = b.x - s.s.x * b.z, by = b.y - s.s.y * b.z;
    const float cx = c.x - s.s.x * c.z, cy = c.y - s.s.y * c.z;
    const float u = cx * by - cy * bx;
    const float v = ax * cy - ay * cx;
    const float w = bx * ay - by * ax;
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
    const float det = u + v + w;
    if (det == 0.0f) return false;
    const float tt = (u * (s.s.z * a.z) + v * (s.s.z * b.z) + w * (s.s.z * c.z)) / det;
    if (!(tt > tMin && tt < tMax)) return false;
    t = tt;
    return true;
}

// The same for one ray and one triangle.
inline bool intersectTriangleF(const glm::vec3& o, const glm::vec3& d, const glm::vec3& a, const glm::vec3& b,
                               const glm::vec3& c, float tMin, float tMax, float& t) {
    return intersectTriangle(makeShear(d), o, a, b, c, tMin, tMax, t);
}

// Degenerate triangles.
//
// A triangle with two equal vertex positions is never reported by this test, by the shader, or
// by the double oracle (intersectTriangleD): equal vertices are sheared to equal values, so for
// a == b the edge function w = bx·ay − by·ax = ax·ay − ay·ax is exactly 0 and u = cx·ay − cy·ax,
// v = ax·cy − ay·cx = −u exactly (products commute and rounding is symmetric in sign): either
// u and v have opposite signs (outside) or all three are 0 (det = 0). b == c and a == c are the
// same with the roles turned. The oracle's extended-precision recomputation of a zero edge
// function keeps that antisymmetry. So the grids need not list such triangles at all.
inline bool hasRepeatedVertex(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    return a == b || b == c || a == c;
}

// Zero area: the cross product of two edges, in double, is exactly 0 (collinear vertices, a
// needle or a point). Such a triangle with three distinct vertices can still be reported where
// rounding of the sheared coordinates leaves it a sliver of area, so the grids keep listing it
// wherever it overlaps; it only carries no weight in the adaptive build's decisions (lattice
// density, split counts, split planes).
inline bool hasZeroArea(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::dvec3 e1 = glm::dvec3(b) - glm::dvec3(a), e2 = glm::dvec3(c) - glm::dvec3(a);
    const glm::dvec3 n = glm::cross(e1, e2);
    return n.x == 0.0 && n.y == 0.0 && n.z == 0.0;
}

}  // namespace gt
