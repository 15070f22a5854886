#pragma once
// The hard cases `gridtrace accuracy` measures on, built the way the numerical-stability suite
// builds them (tests/stability: stability_common.h, robustness_test.cpp, traversal_test.cpp):
// closed meshes seen from inside, the lit plane with a box at several scales, a random soup with
// axis-aligned quads, and triangles lying in the cell planes of a grid.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace gt::acc {

// Seeded xorshift (the stability suite's: the same seeds give the same scenes).
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 1) {}
    uint32_t next() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        return uint32_t(s >> 11);
    }
    double uniform() { return double(next() & 0xFFFFFF) / double(0x1000000); }
    float range(float a, float b) { return float(a + (b - a) * uniform()); }
    glm::vec3 inBox(const glm::vec3& lo, const glm::vec3& hi) {
        return {range(lo.x, hi.x), range(lo.y, hi.y), range(lo.z, hi.z)};
    }
    glm::vec3 dir() {
        for (;;) {
            const glm::vec3 d(range(-1, 1), range(-1, 1), range(-1, 1));
            const float l = glm::length(d);
            if (l > 0.1f && l <= 1.0f) return d / l;
        }
    }
};

Scene emptyScene(const char* name = "stability");
void addQuad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d);
Scene randomSoup(uint32_t n, uint64_t seed, float size = 0.15f);
// Closed UV sphere (shared vertices and poles) and a closed cube of n x n quads per face.
Scene tessellatedSphere(glm::vec3 centre, float radius, int nu, int nv);
Scene tessellatedCube(float lo, float hi, int n);
// Vertices (and the light) scaled, then moved.
Scene transformed(const Scene& in, double scale, glm::dvec3 offset);
// A double vector rounded to float per component (the GPU receives the eye in float).
glm::dvec3 floatRounded(const glm::dvec3& v);

// A camera case: scene, camera, image size.
struct View {
    std::string name;
    Scene scene;
    Camera cam;
    uint32_t width = 64, height = 64;
};

// Cameras inside closed meshes looking at a shared vertex (every pixel must hit): the stability
// suite's WatertightGpu views. Odd sizes put the centre pixel exactly on the vertex.
std::vector<View> closedMeshViews(uint32_t size, bool all);

// The lit plane of 8 x 8 coplanar quads with an open box on it, a point light above
// (ShadowAcneGpu), at a placement: uniform scale, then translation.
struct Placement {
    std::string name;
    double scale;
    glm::dvec3 offset;
    bool tilted = false;  // first turned 30 degrees about (1, 0.3, 0.2): no face axis-aligned, so hit
                          // points carry rounding off their plane (on axis-aligned faces they do not)
};
Scene plainBoxScene();
// A random soup with axis-aligned quads on every axis, and the 24 axis-parallel directions (±1
// on one axis, each zero component +0.0 or -0.0) the signed-zero cases shoot through it.
Scene axisScene();
std::vector<glm::vec3> axisDirections();
View shadowView(const Placement& p, uint32_t width, uint32_t height);

// Traversal hard cases for a grid built with these options (the planes and lattice points are
// the grid's own, so any insertion enlargement gives the same cells): eye on a lattice point
// looking along the lattice diagonal, axis-parallel views from a lattice point, and a scene with
// triangles lying in cell (sub-voxel) planes seen with rows of rays running along a plane.
std::vector<View> traversalViews(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao,
                                 uint32_t size, bool all);

// The same hard cases as rays no camera can make (traversal_test.cpp): origins on cell planes,
// lattice points and edge midpoints, directions with exact +0 / -0 components, 1e-7 off a plane,
// (±1, ±1, ±1) and cell diagonals, and rays aimed at the triangles lying in cell planes. Traced
// by the CPU walk, the shaders' algorithm in the same float arithmetic.
struct RayCase {
    std::string name;
    Scene scene;
    std::vector<glm::vec3> origins, dirs;
};
std::vector<RayCase> traversalRays(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao, bool all);

}  // namespace gt::acc
