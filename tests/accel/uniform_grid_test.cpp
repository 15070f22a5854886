// Uniform grid construction: resolution heuristic, insertion invariants, determinism,
// special scenes and the occupancy mask.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "accel/tri_box.h"
#include "accel/triangle.h"
#include "accel/uniform_grid.h"

namespace {

using glm::dvec3;
using glm::uvec3;
using glm::vec3;

// Seeded random scene in [0, 10]^3 with the awkward cases mixed in: small triangles, huge ones,
// thin slivers, axis-aligned ones, collinear and point-like (degenerate) ones.
gt::Scene randomScene(uint32_t count, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    auto p = [&] { return vec3(u01(rng), u01(rng), u01(rng)) * 10.0f; };
    auto small = [&] { return (vec3(u01(rng), u01(rng), u01(rng)) - 0.5f) * 0.8f; };
    gt::Scene s;
    for (uint32_t i = 0; i < count; ++i) {
        const vec3 a = p();
        switch (i % 10) {
        case 0:  // huge: spans much of the scene
            if (i % 100 == 0) s.addTriangle(p(), p(), p(), 0);
            else s.addTriangle(a, a + small(), a + small(), 0);
            break;
        case 1: {  // thin sliver
            const vec3 b = p();
            s.addTriangle(a, b, glm::mix(a, b, 0.5f) + small() * 0.001f, 0);
            break;
        }
        case 2: {  // axis-aligned (constant x, y or z)
            vec3 b = a + small(), c = a + small();
            const int k = int(i / 10) % 3;
            b[k] = c[k] = a[k];
            s.addTriangle(a, b, c, 0);
            break;
        }
        case 3: {  // collinear
            const vec3 d = small();
            s.addTriangle(a, a + d, a + 2.0f * d, 0);
            break;
        }
        case 4:  // a point
            s.addTriangle(a, a, a, 0);
            break;
        default:  // small random triangle
            s.addTriangle(a, a + small(), a + small(), 0);
        }
    }
    return s;
}

void triangle(const gt::Scene& s, uint32_t i, dvec3& a, dvec3& b, dvec3& c) {
    const uvec3 t = s.triangles[i];
    a = dvec3(s.vertices[t.x]);
    b = dvec3(s.vertices[t.y]);
    c = dvec3(s.vertices[t.z]);
}

// Structural invariants: offsets monotonic and complete, refs valid and sorted per cell.
void checkLayout(const gt::UniformGrid& g, size_t triangles) {
    ASSERT_EQ(g.cellStart.size(), g.cellCount() + 1);
    ASSERT_EQ(g.cellStart.front(), 0u);
    ASSERT_EQ(g.cellStart.back(), g.refs.size());
    for (uint64_t c = 0; c < g.cellCount(); ++c) {
        ASSERT_LE(g.cellStart[c], g.cellStart[c + 1]);
        for (uint32_t r = g.cellStart[c]; r < g.cellStart[c + 1]; ++r) {
            ASSERT_LT(g.refs[r], triangles);
            if (r > g.cellStart[c]) {
                ASSERT_LT(g.refs[r - 1], g.refs[r]) << "cell " << c;
            }
        }
    }
}

// Every vertex strictly inside the grid box, and no flat axis.
void checkBox(const gt::UniformGrid& g, const gt::Scene& s) {
    for (int k = 0; k < 3; ++k) ASSERT_LT(g.box.lo[k], g.box.hi[k]);
    for (const uvec3& t : s.triangles)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) {
                ASSERT_LT(g.box.lo[k], s.vertices[t[j]][k]);
                ASSERT_GT(g.box.hi[k], s.vertices[t[j]][k]);
            }
}

// Cell range [first, last] per axis whose cell boxes can meet [lo, hi] (generous by one cell).
void candidateRange(const gt::UniformGrid& g, const dvec3& lo, const dvec3& hi, uvec3& first, uvec3& last) {
    for (int k = 0; k < 3; ++k) {
        const double o = g.box.lo[k], h = g.cellSize[k];
        first[k] = uint32_t(std::clamp(std::floor((lo[k] - o) / h) - 1.0, 0.0, double(g.res[k] - 1)));
        last[k] = uint32_t(std::clamp(std::floor((hi[k] - o) / h) + 1.0, 0.0, double(g.res[k] - 1)));
    }
}

// Exact-insertion correctness: each triangle is listed in every cell it overlaps (plain cell
// box), and only in cells it overlaps when they are enlarged by twice the insertion epsilon.
void checkExactInsertion(const gt::UniformGrid& g, const gt::Scene& s) {
    std::vector<std::vector<uint32_t>> cellsOf(s.triangleCount());
    for (uint32_t c = 0; c < g.cellCount(); ++c)
        for (uint32_t r = g.cellStart[c]; r < g.cellStart[c + 1]; ++r) cellsOf[g.refs[r]].push_back(c);

    for (uint32_t i = 0; i < s.triangleCount(); ++i) {
        dvec3 a, b, c;
        triangle(s, i, a, b, c);
        const std::vector<uint32_t>& listed = cellsOf[i];  // ascending (cells visited in order)
        // A triangle with a repeated vertex is listed nowhere (never reported, triangle.h).
        const glm::uvec3 t = s.triangles[i];
        if (gt::hasRepeatedVertex(s.vertices[t.x], s.vertices[t.y], s.vertices[t.z])) {
            EXPECT_TRUE(listed.empty()) << "triangle " << i << " has a repeated vertex but is listed";
            continue;
        }
        // (1) completeness over all cells near the bounding box.
        uvec3 f, l;
        candidateRange(g, glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c)), f, l);
        for (uint32_t z = f.z; z <= l.z; ++z)
            for (uint32_t y = f.y; y <= l.y; ++y)
                for (uint32_t x = f.x; x <= l.x; ++x) {
                    const gt::Boundsd cb = g.cellBounds({x, y, z});
                    if (!gt::triangleOverlapsBox(cb.center(), 0.5 * (cb.hi - cb.lo), a, b, c)) continue;
                    ASSERT_TRUE(std::binary_search(listed.begin(), listed.end(), g.cellIndex({x, y, z})))
                        << "triangle " << i << " missing from cell " << x << "," << y << "," << z;
                }
        // (2) soundness: a listed cell is overlapped once enlarged by twice the enlargement.
        for (uint32_t cell : listed) {
            const uvec3 ci(cell % g.res.x, (cell / g.res.x) % g.res.y, cell / (g.res.x * g.res.y));
            const gt::Boundsd cb = g.cellBounds(ci);
            const dvec3 half = 0.5 * (cb.hi - cb.lo) + 2.0 * g.enlarge;
            ASSERT_TRUE(gt::triangleOverlapsBox(cb.center(), half, a, b, c))
                << "triangle " << i << " listed in far cell " << ci.x << "," << ci.y << "," << ci.z;
        }
    }
}

TEST(GridResolution, ProportionalAndAboutLambdaN) {
    gt::Bounds box;
    box.extend(vec3(0, 0, 0));
    box.extend(vec3(4, 2, 1));
    const uvec3 r = gt::gridResolution(box, 1000, 4.0, 1024);
    EXPECT_EQ(r, uvec3(32, 16, 8));  // k = cbrt(4000 / 8)
    for (size_t n : {10u, 1000u, 54321u, 1000000u}) {
        const uvec3 q = gt::gridResolution(box, n, 2.0, 100000);
        const double cells = double(q.x) * q.y * q.z;
        // Each axis is the rounded extent · cbrt(lambda·N / V), so total ≈ lambda·N.
        const double k = std::cbrt(2.0 * n / 8.0);
        EXPECT_NEAR(q.x, std::max(1.0, 4.0 * k), 0.5 + 1e-9) << n;
        EXPECT_NEAR(q.y, std::max(1.0, 2.0 * k), 0.5 + 1e-9) << n;
        EXPECT_NEAR(q.z, std::max(1.0, 1.0 * k), 0.5 + 1e-9) << n;
        if (n >= 1000) {
            EXPECT_NEAR(cells / (2.0 * n), 1.0, 0.25) << n;
        }
        EXPECT_GE(q.x, q.y);
        EXPECT_GE(q.y, q.z);
    }
}

TEST(GridResolution, EdgeCases) {
    gt::Bounds box;
    box.extend(vec3(0, 0, 0));
    box.extend(vec3(1, 1, 1));
    EXPECT_EQ(gt::gridResolution(box, 0, 4.0, 1024), uvec3(1));         // no triangles
    EXPECT_EQ(gt::gridResolution(gt::Bounds{}, 100, 4.0, 1024), uvec3(1));  // empty box
    EXPECT_EQ(gt::gridResolution(box, 1000000, 4.0, 8), uvec3(8));      // clamped
    // Flat box (z extent 0): z gets one cell, x·y ≈ lambda·N.
    gt::Bounds flat;
    flat.extend(vec3(0, 0, 5));
    flat.extend(vec3(2, 1, 5));
    const uvec3 f = gt::gridResolution(flat, 5000, 4.0, 1024);
    EXPECT_EQ(f.z, 1u);
    EXPECT_NEAR(double(f.x) * f.y / 20000.0, 1.0, 0.05);
    EXPECT_NEAR(double(f.x) / f.y, 2.0, 0.05);
    // A line (two zero axes) and a point.
    gt::Bounds line;
    line.extend(vec3(0, 3, 3));
    line.extend(vec3(7, 3, 3));
    EXPECT_EQ(gt::gridResolution(line, 100, 4.0, 1024), uvec3(400, 1, 1));
    gt::Bounds point;
    point.extend(vec3(1, 2, 3));
    EXPECT_EQ(gt::gridResolution(point, 100, 4.0, 1024), uvec3(1));
    // A very thin box: the thin axis gets one cell, the others share the budget.
    gt::Bounds thin;
    thin.extend(vec3(0, 0, 0));
    thin.extend(vec3(10, 10, 1e-6f));
    const uvec3 t = gt::gridResolution(thin, 1000, 4.0, 1024);
    EXPECT_EQ(t.z, 1u);
    EXPECT_NEAR(double(t.x) * t.y / 4000.0, 1.0, 0.05);
}

TEST(UniformGrid, RandomSceneInvariants) {
    const gt::Scene s = randomScene(3000, 7);
    gt::GridBuildOptions opt;
    opt.threads = 2;
    const gt::UniformGrid g = gt::buildUniformGrid(s, opt);
    checkBox(g, s);
    checkLayout(g, s.triangleCount());
    checkExactInsertion(g, s);
    // Resolution as the heuristic says, from the scene bounds and the triangles with area.
    size_t withArea = 0;
    for (const glm::uvec3& t : s.triangles) withArea += !gt::hasZeroArea(s.vertices[t.x], s.vertices[t.y], s.vertices[t.z]);
    EXPECT_LT(withArea, s.triangleCount());  // the scene has zero-area triangles
    EXPECT_EQ(g.res, gt::gridResolution(s.localBounds(), withArea, opt.lambda, opt.maxResPerAxis));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(g.cellSize[k] * g.res[k], g.box.hi[k] - g.box.lo[k], 1e-5);
    // Statistics consistent with the arrays.
    EXPECT_EQ(g.stats.res, g.res);
    EXPECT_EQ(g.stats.cells, g.cellCount());
    EXPECT_NEAR(g.stats.refsPerTriangle, double(g.refs.size()) / s.triangleCount(), 1e-12);
    uint32_t maxPer = 0;
    uint64_t empty = 0;
    for (uint64_t c = 0; c < g.cellCount(); ++c) {
        maxPer = std::max(maxPer, g.cellStart[c + 1] - g.cellStart[c]);
        empty += g.cellStart[c + 1] == g.cellStart[c];
    }
    EXPECT_EQ(g.stats.maxPerCell, maxPer);
    EXPECT_NEAR(g.stats.emptyFraction, double(empty) / g.cellCount(), 1e-12);
    EXPECT_NEAR(g.stats.meanPerNonEmptyCell, double(g.refs.size()) / (g.cellCount() - empty), 1e-9);
    EXPECT_GE(g.stats.bytes, (g.cellStart.size() + g.refs.size()) * 4);
    EXPECT_GE(g.stats.buildMs, 0.0);
    EXPECT_NE(g.stats.summary().find('\n'), std::string::npos);
}

TEST(UniformGrid, BoundingBoxInsertionContainsExact) {
    const gt::Scene s = randomScene(2000, 11);
    gt::GridBuildOptions exact, bbox;
    bbox.exactInsertion = false;
    const gt::UniformGrid ge = gt::buildUniformGrid(s, exact);
    const gt::UniformGrid gb = gt::buildUniformGrid(s, bbox);
    checkLayout(gb, s.triangleCount());
    ASSERT_EQ(ge.res, gb.res);
    ASSERT_GT(gb.refs.size(), ge.refs.size());  // SAT does reject something on this scene
    for (uint64_t c = 0; c < ge.cellCount(); ++c)
        ASSERT_TRUE(std::includes(gb.refs.begin() + gb.cellStart[c], gb.refs.begin() + gb.cellStart[c + 1],
                                  ge.refs.begin() + ge.cellStart[c], ge.refs.begin() + ge.cellStart[c + 1]))
            << "cell " << c;
    // Bounding-box insertion lists each triangle in every cell its bounding box touches (but
    // for those with a repeated vertex, which are listed nowhere).
    for (uint32_t i = 0; i < s.triangleCount(); i += 7) {
        dvec3 a, b, c;
        triangle(s, i, a, b, c);
        if (a == b || b == c || a == c) continue;
        const dvec3 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
        uvec3 f, l;
        candidateRange(gb, lo, hi, f, l);
        for (uint32_t z = f.z; z <= l.z; ++z)
            for (uint32_t y = f.y; y <= l.y; ++y)
                for (uint32_t x = f.x; x <= l.x; ++x) {
                    const gt::Boundsd cb = gb.cellBounds({x, y, z});
                    if (glm::any(glm::greaterThan(cb.lo, hi)) || glm::any(glm::lessThan(cb.hi, lo))) continue;
                    const uint32_t cell = gb.cellIndex({x, y, z});
                    ASSERT_TRUE(std::binary_search(gb.refs.begin() + gb.cellStart[cell],
                                                   gb.refs.begin() + gb.cellStart[cell + 1], i));
                }
    }
}

TEST(UniformGrid, SameOutputForAnyThreadCount) {
    const gt::Scene s = randomScene(4000, 3);
    for (bool exactInsertion : {true, false}) {
        gt::GridBuildOptions one, four;
        one.threads = 1;
        four.threads = 4;
        one.exactInsertion = four.exactInsertion = exactInsertion;
        const gt::UniformGrid a = gt::buildUniformGrid(s, one);
        const gt::UniformGrid b = gt::buildUniformGrid(s, four);
        EXPECT_EQ(a.res, b.res);
        EXPECT_EQ(a.box.lo, b.box.lo);
        EXPECT_EQ(a.box.hi, b.box.hi);
        EXPECT_EQ(a.cellStart, b.cellStart);
        EXPECT_EQ(a.refs, b.refs);
    }
}

TEST(UniformGrid, FlatScene) {
    // Everything in z = 0: the grid box gets a z extent, one cell in z.
    gt::Scene s = randomScene(2000, 5);
    for (vec3& v : s.vertices) v.z = 0.0f;
    const gt::UniformGrid g = gt::buildUniformGrid(s);
    EXPECT_EQ(g.res.z, 1u);
    EXPECT_GT(g.res.x, 10u);
    checkBox(g, s);
    checkLayout(g, s.triangleCount());
    checkExactInsertion(g, s);
}

TEST(UniformGrid, EmptyScene) {
    const gt::Scene s;
    const gt::UniformGrid g = gt::buildUniformGrid(s);
    EXPECT_EQ(g.res, uvec3(1));
    EXPECT_EQ(g.cellStart, gt::HugeVector<uint32_t>({0, 0}));
    EXPECT_TRUE(g.refs.empty());
    for (int k = 0; k < 3; ++k) EXPECT_GT(g.box.hi[k] - g.box.lo[k], 0.0f);
    EXPECT_EQ(g.stats.emptyFraction, 1.0);
    EXPECT_EQ(gt::buildOccupancy(g, 16).words, std::vector<uint32_t>({0u}));
}

TEST(UniformGrid, SingleTriangleAndPoint) {
    gt::Scene s;
    s.addTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 1}, 0);
    const gt::UniformGrid g = gt::buildUniformGrid(s);
    EXPECT_EQ(g.cellCount(), 8u);  // round(cbrt(4)) = 2 per axis on a cube
    checkBox(g, s);
    checkLayout(g, 1);
    checkExactInsertion(g, s);
    EXPECT_GE(g.refs.size(), 1u);

    // One degenerate triangle at a single point, far from the origin: never reported by the
    // triangle test, so listed nowhere.
    gt::Scene p;
    p.addTriangle({1000, -2000, 3}, {1000, -2000, 3}, {1000, -2000, 3}, 0);
    const gt::UniformGrid gp = gt::buildUniformGrid(p);
    EXPECT_EQ(gp.res, uvec3(1));
    checkBox(gp, p);
    EXPECT_TRUE(gp.refs.empty());
}

TEST(UniformGrid, TriangleOnCellBoundaries) {
    // A grid of axis-aligned quads lying exactly on the planes x = k (integer), in a scene whose
    // bounds make cell boundaries land on or near those planes: each quad must be found in the
    // cells on both sides (it touches both), and nothing may be lost.
    gt::Scene s;
    for (int k = 0; k <= 8; ++k) {
        const float x = float(k);
        s.addTriangle({x, 0, 0}, {x, 8, 0}, {x, 8, 8}, 0);
        s.addTriangle({x, 0, 0}, {x, 8, 8}, {x, 0, 8}, 0);
    }
    gt::GridBuildOptions opt;
    opt.lambda = 512.0 / s.triangleCount();  // about 8^3 cells
    const gt::UniformGrid g = gt::buildUniformGrid(s, opt);
    checkLayout(g, s.triangleCount());
    checkExactInsertion(g, s);
}

TEST(UniformGrid, InsertionIsConservativeByEpsilon) {
    // Two point triangles fix the bounds to about [0, 8]^3 (they count for nothing else: no
    // area) and lambda gives 8^3 cells for the one triangle with area; a small
    // probe triangle just left of the plane between cells x = 3 and x = 4 must also go into
    // cell 4 when it is within the 1e-4 cell-size epsilon, and not when it is 3e-4 away.
    auto build = [](double probeX) {
        gt::Scene s;
        s.addTriangle({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0);
        s.addTriangle({8, 8, 8}, {8, 8, 8}, {8, 8, 8}, 0);
        const float x = float(probeX);
        s.addTriangle({x, 1.2f, 1.2f}, {x - 0.3f, 1.7f, 1.3f}, {x - 0.2f, 1.3f, 1.8f}, 0);
        gt::GridBuildOptions opt;
        opt.lambda = 512.0;
        return gt::buildUniformGrid(s, opt);
    };
    const gt::UniformGrid g0 = build(2.0);
    ASSERT_EQ(g0.res, uvec3(8));
    const double boundary = g0.cellBounds({4, 1, 1}).lo.x, size = g0.cellSize.x;
    auto listedIn = [](const gt::UniformGrid& g, uvec3 c) {
        const uint32_t i = g.cellIndex(c);
        return std::binary_search(g.refs.begin() + g.cellStart[i], g.refs.begin() + g.cellStart[i + 1], 2u);
    };
    const gt::UniformGrid gNear = build(boundary - 0.5e-4 * size);
    ASSERT_EQ(gNear.box.lo, g0.box.lo);
    EXPECT_TRUE(listedIn(gNear, {3, 1, 1}));
    EXPECT_TRUE(listedIn(gNear, {4, 1, 1}));
    const gt::UniformGrid gFar = build(boundary - 3e-4 * size);
    EXPECT_TRUE(listedIn(gFar, {3, 1, 1}));
    EXPECT_FALSE(listedIn(gFar, {4, 1, 1}));
}

TEST(UniformGrid, Occupancy) {
    const gt::Scene s = randomScene(1500, 9);
    gt::GridBuildOptions opt;
    opt.lambda = 0.5;  // a sparse grid, so the mask has both set and clear bits
    gt::UniformGrid g = gt::buildUniformGrid(s, opt);
    ASSERT_GT(g.res.x, 4u);

    auto wordsAt = [&](uint32_t shift) {
        const uvec3 b = (g.res + uvec3((1u << shift) - 1)) >> shift;
        return uint32_t((uint64_t(b.x) * b.y * b.z + 31) / 32);
    };
    for (uint32_t shift : {0u, 1u, 2u}) {
        // A budget of exactly this shift's size selects it (each coarser level is smaller).
        const gt::Occupancy occ = gt::buildOccupancy(g, wordsAt(shift));
        ASSERT_EQ(occ.shift, shift);
        ASSERT_EQ(occ.blocks, (g.res + uvec3((1u << shift) - 1)) >> shift);
        ASSERT_EQ(occ.words.size(), wordsAt(shift));
        // Each bit equals "some cell of the block has refs"; bits past the end are clear.
        std::vector<bool> expect(size_t(occ.words.size()) * 32, false);
        for (uint32_t z = 0; z < g.res.z; ++z)
            for (uint32_t y = 0; y < g.res.y; ++y)
                for (uint32_t x = 0; x < g.res.x; ++x) {
                    const uint32_t c = g.cellIndex({x, y, z});
                    if (g.cellStart[c + 1] == g.cellStart[c]) continue;
                    const uvec3 bl = uvec3(x, y, z) >> shift;
                    expect[bl.x + occ.blocks.x * (bl.y + occ.blocks.y * bl.z)] = true;
                }
        size_t set = 0;
        for (size_t bit = 0; bit < expect.size(); ++bit) {
            const bool got = (occ.words[bit >> 5] >> (bit & 31)) & 1u;
            ASSERT_EQ(got, expect[bit]) << "shift " << shift << " bit " << bit;
            set += got;
        }
        if (shift == 0) {
            ASSERT_GT(set, 0u);
            ASSERT_LT(set, size_t(g.cellCount()));
        }
    }
    // Budget selection: 0 means shift 0; one short of a level's size forces the next level;
    // a budget of one word gives one block or a few blocks.
    EXPECT_EQ(gt::buildOccupancy(g, 0).shift, 0u);
    EXPECT_EQ(gt::buildOccupancy(g, wordsAt(0) - 1).shift, 1u);
    EXPECT_EQ(gt::buildOccupancy(g, wordsAt(1) - 1).shift, 2u);
    const gt::Occupancy one = gt::buildOccupancy(g, 1);
    EXPECT_EQ(one.words.size(), 1u);
    EXPECT_LE(uint64_t(one.blocks.x) * one.blocks.y * one.blocks.z, 32u);
    EXPECT_EQ(wordsAt(one.shift), 1u);
    EXPECT_GT(wordsAt(one.shift - 1), 1u);
}

}  // namespace
