// CPU 3DDDA (the shader's algorithm in C++): cells walked, step bound, and hits identical to a
// float brute force over all triangles with the same watertight test.
#include <cmath>
#include <cstdint>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "support/rng.h"

#include "accel/uniform_grid.h"
#include "accel/uniform_grid_dda.h"

namespace gt {
namespace {

using Rng = test::XorShift;

Scene randomScene(uint32_t n, uint64_t seed) {
    Scene s;
    s.materials.push_back({});
    Rng r(seed);
    for (uint32_t i = 0; i < n; ++i) {
        const glm::vec3 c(r.range(-1, 1), r.range(-1, 1), r.range(-1, 1));
        const float sz = (i % 50 == 0) ? 1.5f : 0.15f;
        s.addTriangle(c, c + sz * glm::vec3(r.range(-1, 1), r.range(-1, 1), r.range(-1, 1)),
                      c + sz * glm::vec3(r.range(-1, 1), r.range(-1, 1), r.range(-1, 1)), 0);
    }
    return s;
}

// Float brute force with the shader's triangle test: nearest t, lower index on equal t.
CpuHit bruteForceF(const Scene& s, const glm::vec3& o, const glm::vec3& d) {
    CpuHit h;
    for (uint32_t i = 0; i < s.triangles.size(); ++i) {
        const glm::uvec3 t = s.triangles[i];
        float th;
        if (intersectTriangleF(o, d, s.vertices[t.x], s.vertices[t.y], s.vertices[t.z], 0.0f, h.t, th)) {
            h.t = th;
            h.prim = i;
        }
    }
    return h;
}

glm::vec3 randomDir(Rng& r) {
    for (;;) {
        glm::vec3 d(r.range(-1, 1), r.range(-1, 1), r.range(-1, 1));
        const float l = glm::length(d);
        if (l > 0.1f && l <= 1.0f) return d / l;
    }
}

TEST(UniformGridDda, HitsEqualFloatBruteForce) {
    const Scene scene = randomScene(1500, 4);
    const UniformGrid grid = buildUniformGrid(scene, {});
    for (uint32_t level = 0; level < 8; ++level) {
    const uint32_t shift = level & 3;
    Occupancy occ = buildOccupancy(grid, 0, shift);
    if (level >= 4) addEmptyRadii(occ);  // the same walks crossing cubes of empty blocks
    Rng r(99);
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
        const glm::vec3 o = (i % 2) ? glm::vec3(r.range(-1, 1), r.range(-1, 1), r.range(-1, 1))  // inside
                                    : 3.0f * randomDir(r);                                       // outside
        const glm::vec3 d = (i % 2) ? randomDir(r) : glm::normalize(glm::vec3(r.range(-.5f, .5f)) - o);
        const CpuHit g = traceUniformCpu(scene, grid, occ, o, d);
        const CpuHit b = bruteForceF(scene, o, d);
        hits += b.hit();
        ASSERT_EQ(g.hit(), b.hit()) << "ray " << i;
        if (b.hit()) {
            EXPECT_EQ(g.t, b.t) << "ray " << i;
            if (g.t != b.t || g.prim != b.prim) {
                // Only an exact tie in t may pick another triangle.
                EXPECT_EQ(g.t, b.t) << "ray " << i << " prim " << g.prim << " vs " << b.prim;
            }
        }
    }
    EXPECT_GT(hits, 1000);
    }
}

bool occFull(const Occupancy& occ) {
    const uint64_t bits = uint64_t(occ.blocks.x) * occ.blocks.y * occ.blocks.z;
    for (uint64_t b = 0; b < bits; ++b)
        if (!((occ.words[b >> 5] >> (b & 31)) & 1u)) return false;
    return true;
}

// Cells come in face-adjacent order, never twice, within the bound nx + ny + nz + 3.
void checkWalk(const UniformGrid& grid, const Occupancy& occ, const glm::vec3& o, const glm::vec3& d, const char* what) {
    std::set<std::tuple<int, int, int>> seen;
    glm::ivec3 prev(-100);
    bool first = true;
    const uint32_t n = walkUniformGrid(grid, occ, o, d, 0.0f, std::numeric_limits<float>::infinity(),
                                       [&](const glm::ivec3& c, float) {
                                           EXPECT_TRUE(seen.insert({c.x, c.y, c.z}).second) << what << ": cell visited twice";
                                           if (!first) {
                                               const glm::ivec3 dl = glm::abs(c - prev);
                                               if (occ.shift == 0 && occFull(occ)) {
                                                   EXPECT_EQ(dl.x + dl.y + dl.z, 1) << what << ": not face-adjacent";
                                               }
                                           }
                                           first = false;
                                           prev = c;
                                           return false;
                                       });
    EXPECT_LE(n, uniformGridStepBound(grid)) << what;
}

// Each block's empty radius is its Chebyshev distance (in blocks) to the nearest occupied block,
// capped at 255; 0 for occupied blocks; 255 everywhere when no block is occupied.
TEST(UniformGridDda, EmptyRadiiAreChebyshevDistances) {
    Occupancy occ;
    occ.blocks = {23, 9, 14};
    const uint32_t n = occ.blocks.x * occ.blocks.y * occ.blocks.z;
    occ.words.assign((n + 31) / 32, 0u);
    addEmptyRadii(occ);
    for (uint32_t i = 0; i < n; ++i)
        ASSERT_EQ(occ.radius({i % 23, (i / 23) % 9, i / (23 * 9)}), 255u) << "empty grid, block " << i;
    Rng r(5);
    std::vector<glm::ivec3> occupied;
    for (int k = 0; k < 6; ++k) {
        const glm::ivec3 b(r.next() % 23, r.next() % 9, r.next() % 14);
        occupied.push_back(b);
        const uint32_t i = b.x + 23 * (b.y + 9 * b.z);
        occ.words[i >> 5] |= 1u << (i & 31);
    }
    addEmptyRadii(occ);
    for (uint32_t z = 0; z < 14; ++z)
        for (uint32_t y = 0; y < 9; ++y)
            for (uint32_t x = 0; x < 23; ++x) {
                int best = 255;
                for (const glm::ivec3& b : occupied) {
                    const glm::ivec3 dl = glm::abs(b - glm::ivec3(x, y, z));
                    best = std::min(best, std::max({dl.x, dl.y, dl.z}));
                }
                ASSERT_EQ(occ.radius({x, y, z}), uint32_t(best)) << x << "," << y << "," << z;
            }
}

TEST(UniformGridDda, WalkIsFaceConnectedAndBounded) {
    const Scene scene = randomScene(800, 5);
    const UniformGrid grid = buildUniformGrid(scene, {});
    // Every block marked occupied: the plain cell-by-cell walk, face-adjacent steps.
    Occupancy full = buildOccupancy(grid, 0, 0);
    std::fill(full.words.begin(), full.words.end(), ~0u);
    Occupancy radii0 = buildOccupancy(grid, 0, 0), radii2 = buildOccupancy(grid, 0, 2);
    addEmptyRadii(radii0);
    addEmptyRadii(radii2);
    for (const Occupancy& occ : {full, buildOccupancy(grid, 0, 0), buildOccupancy(grid, 0, 2), radii0, radii2}) {
    Rng r(7);
    for (int i = 0; i < 2000; ++i) checkWalk(grid, occ, 3.0f * randomDir(r), -randomDir(r), "random");
    // Diagonals through lattice points and axis-parallel rays with +0 and -0 components.
    const glm::vec3 lo = grid.box.lo, cs = grid.cellSize;
    for (int i = 0; i < 200; ++i) {
        const glm::vec3 lattice = lo + cs * glm::vec3(glm::ivec3(r.next() % grid.res.x, r.next() % grid.res.y, r.next() % grid.res.z));
        checkWalk(grid, occ, lattice, glm::normalize(glm::vec3(1, 1, 1)), "diagonal (1,1,1)");
        checkWalk(grid, occ, lattice, glm::normalize(glm::vec3(-1, 1, -1)), "diagonal (-1,1,-1)");
        checkWalk(grid, occ, lattice, glm::vec3(1, 0, 0), "+x");
        checkWalk(grid, occ, lattice, glm::vec3(-1, -0.0f, 0), "-x with -0");
        checkWalk(grid, occ, lattice, glm::vec3(-0.0f, -1, 0), "-y");
        checkWalk(grid, occ, lattice, glm::vec3(0, -0.0f, 1), "+z");
    }
    }
}

}  // namespace
}  // namespace gt
