#include "reference/brute_force.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <utility>

namespace gt {

namespace {

// Index of the component of largest magnitude.
int maxDim(const glm::dvec3& v) {
    const glm::dvec3 a = glm::abs(v);
    return a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
}

}  // namespace

bool intersectTriangleD(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                        const glm::dvec3& b, const glm::dvec3& c, double tMin, double tMax, double& t) {
    // Permute axes so that z is the dominant ray axis; swapping x and y when d[kz] < 0 keeps
    // the winding (and so the sign convention of the edge functions) unchanged.
    const int kz = maxDim(d);
    int kx = (kz + 1) % 3;
    int ky = (kx + 1) % 3;
    if (d[kz] < 0.0) std::swap(kx, ky);
    if (d[kz] == 0.0) return false;  // zero direction

    // Shear constants: map the ray onto the +z axis through the origin.
    const double sx = d[kx] / d[kz];
    const double sy = d[ky] / d[kz];
    const double sz = 1.0 / d[kz];

    // Vertices relative to the ray origin, sheared (each vertex transformed the same way in
    // every triangle that uses it: this is what makes the test watertight).
    const glm::dvec3 A = a - o, B = b - o, C = c - o;
    const double ax = A[kx] - sx * A[kz], ay = A[ky] - sy * A[kz];
    const double bx = B[kx] - sx * B[kz], by = B[ky] - sy * B[kz];
    const double cx = C[kx] - sx * C[kz], cy = C[ky] - sy * C[kz];

    // 2D edge functions at the origin.
    double u = cx * by - cy * bx;
    double v = ax * cy - ay * cx;
    double w = bx * ay - by * ax;
    // An edge function of exactly zero: recompute just that one in extended precision to get
    // its true sign where the hardware offers more (the paper's float->double fallback, one
    // level up). Only zero values are recomputed, and the formula is antisymmetric in the two
    // edge vertices, so a shared edge still gets exactly opposite values in its two triangles.
    using L = long double;
    if (u == 0.0) u = double(L(cx) * L(by) - L(cy) * L(bx));
    if (v == 0.0) v = double(L(ax) * L(cy) - L(ay) * L(cx));
    if (w == 0.0) w = double(L(bx) * L(ay) - L(by) * L(ax));

    // Outside if the signs are mixed (zero counts as either side: edges and vertices hit).
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    const double det = u + v + w;
    if (det == 0.0) return false;  // ray parallel to the triangle, or degenerate triangle

    // Scaled hit distance T = t · det. Sign-aware early-out of the paper: T and det of
    // opposite signs mean t < 0. The range test is then done on t = T/det itself rather than
    // T against tMax·|det|, so that "strictly nearer" is exact, which the tie rule of
    // traceBruteForce relies on.
    const double az = sz * A[kz], bz = sz * B[kz], cz = sz * C[kz];
    const double T = u * az + v * bz + w * cz;
    if (tMin >= 0.0 && T != 0.0 && std::signbit(T) != std::signbit(det)) return false;
    const double tt = T / det;
    if (!(tt > tMin && tt < tMax)) return false;
    t = tt;
    return true;
}

RefHit traceBruteForce(const Scene& scene, const glm::dvec3& o, const glm::dvec3& d, double tMin,
                       double tMax) {
    // Nearest hit: each accepted t is strictly below the best so far, so in index order an
    // exactly equal t never replaces the lower index.
    RefHit best;
    best.t = tMax;
    for (size_t i = 0; i < scene.triangles.size(); ++i) {
        const glm::uvec3 tri = scene.triangles[i];
        double t;
        if (intersectTriangleD(o, d, glm::dvec3(scene.vertices[tri.x]), glm::dvec3(scene.vertices[tri.y]),
                               glm::dvec3(scene.vertices[tri.z]), tMin, best.t, t)) {
            best.t = t;
            best.prim = uint32_t(i);
        }
    }
    if (!best.hit()) best.t = std::numeric_limits<double>::infinity();
    return best;
}

std::vector<RefHit> renderBruteForce(const Scene& scene, const Camera& cam, uint32_t width,
                                     uint32_t height) {
    std::vector<RefHit> hits(size_t(width) * height);
    if (width == 0 || height == 0) return hits;
    const Camera::Basis basis = cam.basis(width, height);
    const glm::dvec3 eye = scene.toLocal(cam.eye);

    forEachRow(height, [&](uint32_t y) {
        for (uint32_t x = 0; x < width; ++x)
            hits[size_t(y) * width + x] = traceBruteForce(scene, eye, cam.direction(basis, x, y, width, height));
    });
    return hits;
}

void forEachRow(uint32_t height, const std::function<void(uint32_t)>& row) {
    std::atomic<uint32_t> nextRow{0};
    auto worker = [&] {
        for (uint32_t y = nextRow++; y < height; y = nextRow++) row(y);
    };
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const unsigned n = std::min<unsigned>(hw, height);
    std::vector<std::thread> pool;
    for (unsigned i = 1; i < n; ++i) pool.emplace_back(worker);
    worker();
    for (std::thread& th : pool) th.join();
}

}  // namespace gt
