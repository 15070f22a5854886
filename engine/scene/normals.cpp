#include "scene/normals.h"

#include <algorithm>
#include <cmath>

#include "shared/layout.h"

namespace gt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Unit normal of each triangle (zero for a degenerate one) and the angle at each corner.
void faceNormalsAndAngles(const Scene& s, std::vector<glm::dvec3>& normals, std::vector<double>& angles) {
    const size_t nt = s.triangles.size();
    normals.assign(nt, glm::dvec3(0.0));
    angles.assign(3 * nt, 0.0);
    for (size_t i = 0; i < nt; ++i) {
        const glm::uvec3 t = s.triangles[i];
        const glm::dvec3 p[3] = {glm::dvec3(s.vertices[t.x]), glm::dvec3(s.vertices[t.y]), glm::dvec3(s.vertices[t.z])};
        const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double len = glm::length(n);
        if (!(len > 0.0) || !std::isfinite(len)) continue;
        normals[i] = n / len;
        for (int c = 0; c < 3; ++c) {
            const glm::dvec3 a = p[(c + 1) % 3] - p[c], b = p[(c + 2) % 3] - p[c];
            const double la = glm::length(a), lb = glm::length(b);
            angles[3 * i + c] = la > 0.0 && lb > 0.0 ? std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0)) : 0.0;
        }
    }
}

}  // namespace

bool computeCornerNormals(Scene& scene, double creaseDeg) {
    if (!scene.cornerNormals.empty() || scene.triangles.empty()) return false;
    const size_t nt = scene.triangles.size(), nv = scene.vertices.size();
    std::vector<glm::dvec3> fn;
    std::vector<double> angle;
    faceNormalsAndAngles(scene, fn, angle);

    // Corners around each vertex (compressed rows: corners of vertex v at [start[v], start[v + 1])).
    std::vector<uint32_t> start(nv + 1, 0), corners(3 * nt);
    for (const glm::uvec3& t : scene.triangles)
        for (int c = 0; c < 3; ++c) ++start[t[c] + 1];
    for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < nt; ++i)
        for (int c = 0; c < 3; ++c) corners[fill[scene.triangles[i][c]]++] = uint32_t(3 * i + c);

    const double cosCrease = std::cos(creaseDeg * kPi / 180.0);
    const double cosFlat = std::cos(kFlatWithinDeg * kPi / 180.0);
    std::vector<glm::vec3> out(3 * nt);
    bool smooth = false;
    for (size_t i = 0; i < nt; ++i) {
        for (int c = 0; c < 3; ++c) {
            const glm::dvec3 own = fn[i];
            glm::dvec3 sum = own;
            const uint32_t v = scene.triangles[i][c];
            const uint32_t b = start[v], e = start[v + 1];
            if (own != glm::dvec3(0.0) && e - b <= kMaxSmoothValence) {
                sum = glm::dvec3(0.0);
                for (uint32_t k = b; k < e; ++k) {
                    const glm::dvec3& n = fn[corners[k] / 3];
                    if (glm::dot(n, own) >= cosCrease) sum += angle[corners[k]] * n;
                }
                const double len = glm::length(sum);
                sum = len > 0.0 ? sum / len : own;
            }
            smooth |= glm::dot(sum, own) < cosFlat;
            out[3 * i + c] = glm::vec3(sum);
        }
    }
    if (smooth) scene.cornerNormals = std::move(out);
    return smooth;
}

uint32_t packOctNormal(const glm::vec3& n) {
    const double x = n.x, y = n.y, z = n.z;
    const double l1 = std::abs(x) + std::abs(y) + std::abs(z);
    if (!(l1 > 0.0) || !std::isfinite(l1)) return gpu::kZeroNormal;
    double u = x / l1, v = y / l1;
    if (z < 0.0) {  // the lower half folded over the upper (sign of 0 taken as +, as the decoder)
        const double fu = (1.0 - std::abs(v)) * (u >= 0.0 ? 1.0 : -1.0);
        const double fv = (1.0 - std::abs(u)) * (v >= 0.0 ? 1.0 : -1.0);
        u = fu;
        v = fv;
    }
    const double limit = gpu::kOctNormalScale - 1.0;
    auto code = [&](double c) {
        return uint32_t(uint16_t(int16_t(std::lround(std::clamp(c * gpu::kOctNormalScale, -limit, limit)))));
    };
    return code(u) | (code(v) << 16);
}

glm::vec3 shadingNormalAsStored(const glm::vec3& n) {
    const uint32_t w = packOctNormal(n);
    return w == gpu::kZeroNormal ? glm::vec3(0.0f) : glm::normalize(gpu::unpackOctNormal(w));
}

}  // namespace gt
