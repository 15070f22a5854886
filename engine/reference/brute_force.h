#pragma once
// The oracle: brute force over all triangles, double precision, watertight ray–triangle test
// (Woop, Benthin, Wald 2013). Used by tests; slow by design. Rays are in the scene's local frame
// (scene.h), where the vertices are; renderBruteForce takes a world camera and moves its eye
// into the local frame in double, as the renderer does.
#include <cstdint>
#include <limits>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "scene/camera.h"
#include "scene/scene.h"

namespace gt {

struct RefHit {
    double t = std::numeric_limits<double>::infinity();
    uint32_t prim = 0xFFFFFFFFu;
    bool hit() const { return prim != 0xFFFFFFFFu; }
};

// Watertight test in double; returns true and sets t if the ray hits with tMin < t < tMax.
bool intersectTriangleD(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                        const glm::dvec3& b, const glm::dvec3& c, double tMin, double tMax, double& t);

// Nearest hit of a ray (local frame, d normalized); ties keep the lower triangle index.
RefHit traceBruteForce(const Scene& scene, const glm::dvec3& o, const glm::dvec3& d,
                       double tMin = 0.0, double tMax = std::numeric_limits<double>::infinity());

// Calls row(y) for every y in [0, height), rows handed out through an atomic counter to as many
// threads as the machine has (the reference renderers' loop; row must be safe to run in parallel).
void forEachRow(uint32_t height, const std::function<void(uint32_t)>& row);

// Every primary ray of the image of a world camera, threaded over rows. Row-major from the top
// row. The rays start at cam.eye − scene.origin (double).
std::vector<RefHit> renderBruteForce(const Scene& scene, const Camera& cam, uint32_t width,
                                     uint32_t height);

}  // namespace gt
