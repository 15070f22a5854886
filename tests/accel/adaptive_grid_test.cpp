// Adaptive grid: tiling of the lattice by voxels, map and tree agreement, conservative triangle
// lists, the split rule's limits (K, one sub-voxel, budget), determinism, the voxel walk
// (face-adjacent, no repeats, bounded, covers the ray) and hits identical to a float brute force.
#include <gtest/gtest.h>

#include "support/rng.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "accel/adaptive_grid.h"
#include "accel/grid_common.h"
#include "accel/tri_box.h"
#include "accel/uniform_grid.h"
#include "accel/uniform_grid_dda.h"
#include "scene/camera.h"
#include "scene/procedural.h"

namespace gt {
namespace {

using glm::dvec3;
using glm::uvec3;
using glm::vec3;

constexpr float kInf = std::numeric_limits<float>::infinity();

using Rng = test::XorShift;

// Random scene in [-1, 1]^3 with the awkward cases mixed in: mostly small triangles, some large
// ones, slivers, axis-aligned, collinear and point-like (degenerate) triangles.
Scene randomScene(uint32_t n, uint64_t seed) {
    Scene s;
    s.materials.push_back({});
    Rng r(seed);
    for (uint32_t i = 0; i < n; ++i) {
        const vec3 a = r.inBox(-1, 1);
        auto small = [&] { return 0.15f * r.inBox(-1, 1); };
        switch (i % 10) {
        case 0: {  // large (1 in 50), else small
            const float sz = (i % 50 == 0) ? 1.5f : 0.15f;
            s.addTriangle(a, a + sz * r.inBox(-1, 1), a + sz * r.inBox(-1, 1), 0);
            break;
        }
        case 1: {  // sliver
            const vec3 b = r.inBox(-1, 1);
            s.addTriangle(a, b, glm::mix(a, b, 0.5f) + 0.001f * small(), 0);
            break;
        }
        case 2: {  // axis-aligned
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
        default:
            s.addTriangle(a, a + small(), a + small(), 0);
        }
    }
    return s;
}

// "Teapot in a stadium": a dense cluster of small triangles (in a cube of the given half size,
// against a scene 40 wide), a few huge triangles (floor, walls, a slanted sheet) spanning the
// whole scene, a sparse scatter between.
Scene stadiumScene(uint32_t cluster, uint64_t seed, float clusterHalfSize = 1.5f) {
    Scene s;
    s.materials.push_back({});
    Rng r(seed);
    for (uint32_t i = 0; i < cluster; ++i) {
        const vec3 a = vec3(4, 2, 5) + r.inBox(-clusterHalfSize, clusterHalfSize);
        s.addTriangle(a, a + 0.05f * r.inBox(-1, 1), a + 0.05f * r.inBox(-1, 1), 0);
    }
    const float L = 20.0f;
    s.addTriangle({-L, -L, -L}, {L, -L, -L}, {L, -L, L}, 0);  // floor
    s.addTriangle({-L, -L, -L}, {L, -L, L}, {-L, -L, L}, 0);
    s.addTriangle({-L, -L, -L}, {-L, L, -L}, {-L, L, L}, 0);  // wall
    s.addTriangle({-L, -L, L}, {L, L, L}, {-L, L, -L}, 0);    // slanted sheet through the middle
    s.addTriangle({L, L, L}, {-L, L, L}, {L, -L, L}, 0);      // back wall
    for (uint32_t i = 0; i < 200; ++i) {
        const vec3 a = r.inBox(-L, L);
        s.addTriangle(a, a + 0.3f * r.inBox(-1, 1), a + 0.3f * r.inBox(-1, 1), 0);
    }
    return s;
}

void triangle(const Scene& s, uint32_t i, dvec3& a, dvec3& b, dvec3& c) {
    const uvec3 t = s.triangles[i];
    a = dvec3(s.vertices[t.x]);
    b = dvec3(s.vertices[t.y]);
    c = dvec3(s.vertices[t.z]);
}

bool oneSubVoxel(const AdaptiveVoxel& v) { return v.hi == v.lo + uvec3(1); }

// Voxels tile the lattice exactly, the map (where built) names the voxel covering each
// sub-voxel, the tree descends to the same voxel everywhere, and the stats match the arrays.
// Without a map the tiling follows from the tree check below (a full binary tree of splits
// strictly inside their boxes, whose leaves are the voxels, each once), and lookups are checked
// at every voxel's corners and at sampled lattice points.
void checkStructure(const AdaptiveGrid& g) {
    const uint64_t n = g.latticeCount();
    if (g.hasMap()) {
        ASSERT_EQ(g.voxelMap.size(), n);
    }
    ASSERT_FALSE(g.voxels.empty());
    double magnitude = 0.0;
    for (int k = 0; k < 3; ++k) {
        ASSERT_LT(g.box.lo[k], g.box.hi[k]);
        ASSERT_GE(g.lattice[k], 1u);
        ASSERT_LE(g.lattice[k], kAdaptiveMaxLatticePerAxis);
        EXPECT_NEAR(double(g.subSize[k]) * g.lattice[k], double(g.box.hi[k]) - g.box.lo[k],
                    1e-5 * (double(g.box.hi[k]) - g.box.lo[k]));
        magnitude = std::max({magnitude, std::abs(double(g.box.lo[k])), std::abs(double(g.box.hi[k]))});
    }
    for (int k = 0; k < 3; ++k)
        EXPECT_EQ(g.enlarge[k], std::max(1e-4 * double(g.subSize[k]), 4.0 * std::ldexp(1.0, -23) * magnitude));
    uint64_t volume = 0;
    uint32_t nextRef = 0;
    for (uint32_t v = 0; v < g.voxels.size(); ++v) {
        const AdaptiveVoxel& vx = g.voxels[v];
        for (int k = 0; k < 3; ++k) {
            ASSERT_LT(vx.lo[k], vx.hi[k]) << "voxel " << v;
            ASSERT_LE(vx.hi[k], g.lattice[k]) << "voxel " << v;
        }
        volume += uint64_t(vx.hi.x - vx.lo.x) * (vx.hi.y - vx.lo.y) * (vx.hi.z - vx.lo.z);
        // Refs: consecutive ranges in voxel order, strictly ascending within a voxel.
        ASSERT_EQ(vx.refStart, nextRef) << "voxel " << v;
        nextRef += vx.refCount;
        for (uint32_t r = vx.refStart + 1; r < vx.refStart + vx.refCount; ++r) ASSERT_LT(g.refs[r - 1], g.refs[r]);
        // Lookups at the corners land in the voxel.
        ASSERT_EQ(g.lookupTree(vx.lo), v);
        ASSERT_EQ(g.lookupTree(vx.hi - uvec3(1)), v);
        ASSERT_EQ(g.lookupTree(uvec3(vx.lo.x, vx.hi.y - 1, vx.lo.z)), v);
        ASSERT_EQ(g.lookup(vx.lo), v);
    }
    ASSERT_EQ(nextRef, g.refs.size());
    ASSERT_EQ(volume, n);
    if (g.hasMap()) {
        std::vector<uint32_t> cover(n, 0), owner(n, ~0u);
        for (uint32_t v = 0; v < g.voxels.size(); ++v) {
            const AdaptiveVoxel& vx = g.voxels[v];
            for (uint32_t z = vx.lo.z; z < vx.hi.z; ++z)
                for (uint32_t y = vx.lo.y; y < vx.hi.y; ++y)
                    for (uint32_t x = vx.lo.x; x < vx.hi.x; ++x) {
                        const uint32_t c = g.latticeIndex({x, y, z});
                        ++cover[c];
                        owner[c] = v;
                    }
        }
        for (uint32_t z = 0; z < g.lattice.z; ++z)
            for (uint32_t y = 0; y < g.lattice.y; ++y)
                for (uint32_t x = 0; x < g.lattice.x; ++x) {
                    const uint32_t c = g.latticeIndex({x, y, z});
                    ASSERT_EQ(cover[c], 1u) << "sub-voxel " << x << "," << y << "," << z;
                    ASSERT_EQ(g.lookupMap({x, y, z}), owner[c]);
                    ASSERT_EQ(g.lookupTree({x, y, z}), owner[c]) << "sub-voxel " << x << "," << y << "," << z;
                }
    }
    // Sampled lattice points: the tree's voxel contains the point (and the map agrees).
    Rng r(uint64_t(g.voxels.size()) * 31 + g.lattice.x);
    for (int i = 0; i < 4000; ++i) {
        const uvec3 c(r.next() % g.lattice.x, r.next() % g.lattice.y, r.next() % g.lattice.z);
        const uint32_t v = g.lookupTree(c);
        ASSERT_LT(v, g.voxels.size());
        ASSERT_TRUE(glm::all(glm::greaterThanEqual(c, g.voxels[v].lo)) && glm::all(glm::lessThan(c, g.voxels[v].hi)))
            << "sub-voxel " << c.x << "," << c.y << "," << c.z;
        if (g.hasMap()) {
            ASSERT_EQ(g.lookupMap(c), v);
        }
    }

    // Tree: a full binary tree over the voxels, each leaf naming a distinct voxel, each split
    // plane strictly inside its node's box, left child right after its parent.
    ASSERT_EQ(g.tree.size(), 2 * g.voxels.size() - 1);
    std::vector<uint32_t> leafOf(g.voxels.size(), 0);
    struct Item {
        uint32_t node;
        uvec3 lo, hi;
    };
    std::vector<Item> stack{{0, uvec3(0), g.lattice}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        ASSERT_LT(it.node, g.tree.size());
        const AdaptiveNode nd = g.tree[it.node];
        const uint32_t axis = nd.axisPlane & 3u, plane = nd.axisPlane >> 2;
        if (axis == 3) {
            ASSERT_LT(nd.right, g.voxels.size());
            ++leafOf[nd.right];
            EXPECT_EQ(g.voxels[nd.right].lo, it.lo);
            EXPECT_EQ(g.voxels[nd.right].hi, it.hi);
            continue;
        }
        ASSERT_GT(plane, it.lo[axis]);
        ASSERT_LT(plane, it.hi[axis]);
        ASSERT_GT(nd.right, it.node + 1);
        Item l{it.node + 1, it.lo, it.hi}, r{nd.right, it.lo, it.hi};
        l.hi[axis] = plane;
        r.lo[axis] = plane;
        stack.push_back(r);
        stack.push_back(l);
    }
    for (uint32_t c : leafOf) ASSERT_EQ(c, 1u);

    // Statistics consistent with the arrays.
    const AdaptiveStats& s = g.stats;
    EXPECT_EQ(s.lattice, g.lattice);
    EXPECT_EQ(s.voxels, g.voxels.size());
    EXPECT_EQ(s.treeNodes, g.tree.size());
    uint32_t mn = ~0u, mx = 0, nonEmpty = 0;
    std::vector<uint32_t> hist;
    for (const AdaptiveVoxel& v : g.voxels) {
        mn = std::min(mn, v.refCount);
        mx = std::max(mx, v.refCount);
        nonEmpty += v.refCount > 0;
        const size_t bin = v.refCount == 0 ? 0 : size_t(std::floor(std::log2(double(v.refCount)))) + 1;
        if (hist.size() <= bin) hist.resize(bin + 1, 0);
        ++hist[bin];
    }
    EXPECT_EQ(s.minPerVoxel, mn);
    EXPECT_EQ(s.maxPerVoxel, mx);
    EXPECT_EQ(s.histogram, hist);
    EXPECT_NEAR(s.meanPerVoxel, double(g.refs.size()) / g.voxels.size(), 1e-9);
    EXPECT_NEAR(s.emptyFraction, 1.0 - double(nonEmpty) / g.voxels.size(), 1e-12);
    if (nonEmpty) {
        EXPECT_NEAR(s.meanPerNonEmptyVoxel, double(g.refs.size()) / nonEmpty, 1e-9);
    }
    EXPECT_EQ(s.bytesVoxels, (g.voxels.size() + 1) * sizeof(gpu::AdaptiveVoxel));
    EXPECT_EQ(s.bytesRefs, g.refs.size() * 4);
    EXPECT_EQ(s.bytesMap, g.voxelMap.size() * 4);
    EXPECT_LE(s.treeDepth + 1, g.tree.size());
    EXPECT_EQ(s.bytesTree, g.tree.size() * 8);
    EXPECT_GE(s.buildMs, 0.0);
    EXPECT_NE(s.summary().find("[0]"), std::string::npos);
}

// Every node of a built tree with its lattice box [lo, hi), depth first, left child first;
// visit(node, tree entry, lo, hi) returns whether to descend below a split node. (The structure
// check in checkGrid walks on its own: it checks each index before it follows it.)
template <typename Visit>
void forEachNodeBox(const AdaptiveGrid& g, Visit&& visit) {
    struct Item {
        uint32_t node;
        uvec3 lo, hi;
    };
    std::vector<Item> stack{{0, uvec3(0), g.lattice}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const AdaptiveNode nd = g.tree[it.node];
        const uint32_t axis = nd.axisPlane & 3u, plane = nd.axisPlane >> 2;
        if (!visit(it.node, nd, it.lo, it.hi) || axis == 3) continue;
        Item l = it, r = it;
        l.node = it.node + 1;
        l.hi[axis] = plane;
        r.node = nd.right;
        r.lo[axis] = plane;
        stack.push_back(r);
        stack.push_back(l);
    }
}

// Voxels whose lattice box meets the inclusive lattice range [lo, hi], by a descent of the tree.
void voxelsInRange(const AdaptiveGrid& g, const uvec3& lo, const uvec3& hi, std::vector<uint32_t>& out) {
    out.clear();
    forEachNodeBox(g, [&](uint32_t, const AdaptiveNode& nd, const uvec3& blo, const uvec3& bhi) {
        if (!glm::all(glm::lessThan(lo, bhi)) || !glm::all(glm::greaterThanEqual(hi, blo))) return false;
        if ((nd.axisPlane & 3u) == 3u) out.push_back(nd.right);
        return true;
    });
}

// Each triangle is listed in every voxel it overlaps (SAT on the plain voxel box), and a voxel
// lists only triangles that overlap it once enlarged by twice the insertion enlargement.
void checkRefs(const AdaptiveGrid& g, const Scene& s) {
    std::vector<std::vector<uint32_t>> voxelsOf(s.triangleCount());
    for (uint32_t v = 0; v < g.voxels.size(); ++v)
        for (uint32_t r = g.voxels[v].refStart; r < g.voxels[v].refStart + g.voxels[v].refCount; ++r) {
            ASSERT_LT(g.refs[r], s.triangleCount());
            voxelsOf[g.refs[r]].push_back(v);
        }
    const dvec3 origin(g.box.lo), sub(g.subSize);
    std::vector<uint32_t> near;
    for (uint32_t i = 0; i < s.triangleCount(); ++i) {
        dvec3 a, b, c;
        triangle(s, i, a, b, c);
        const std::vector<uint32_t>& listed = voxelsOf[i];  // ascending
        // A triangle with a repeated vertex is listed nowhere (never reported, triangle.h).
        const glm::uvec3 t = s.triangles[i];
        if (hasRepeatedVertex(s.vertices[t.x], s.vertices[t.y], s.vertices[t.z])) {
            ASSERT_TRUE(listed.empty()) << "triangle " << i << " has a repeated vertex but is listed";
            continue;
        }
        ASSERT_FALSE(listed.empty()) << "triangle " << i << " in no voxel";
        // (1) completeness: the voxels meeting the sub-voxels near the bounding box (one
        // sub-voxel generous on each side).
        const dvec3 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
        uvec3 f, l;
        for (int k = 0; k < 3; ++k) {
            f[k] = uint32_t(std::clamp(std::floor((lo[k] - origin[k]) / sub[k]) - 1.0, 0.0, double(g.lattice[k] - 1)));
            l[k] = uint32_t(std::clamp(std::floor((hi[k] - origin[k]) / sub[k]) + 1.0, 0.0, double(g.lattice[k] - 1)));
        }
        voxelsInRange(g, f, l, near);
        for (uint32_t v : near) {
            const Boundsd vb = g.voxelBounds(v);
            if (!triangleOverlapsBox(vb.center(), 0.5 * (vb.hi - vb.lo), a, b, c)) continue;
            ASSERT_TRUE(std::binary_search(listed.begin(), listed.end(), v))
                << "triangle " << i << " missing from voxel " << v;
        }
        // (2) soundness.
        for (uint32_t v : listed) {
            const Boundsd vb = g.voxelBounds(v);
            const dvec3 half = 0.5 * (vb.hi - vb.lo) + 2.0 * g.enlarge;
            ASSERT_TRUE(triangleOverlapsBox(vb.center(), half, a, b, c))
                << "triangle " << i << " listed in far voxel " << v;
        }
    }
}

// Triangles with area in a voxel's list: what K counts (zero-area ones ride along).
uint32_t weightOf(const AdaptiveGrid& g, const Scene& s, uint32_t v) {
    uint32_t w = 0;
    for (uint32_t r = g.voxels[v].refStart; r < g.voxels[v].refStart + g.voxels[v].refCount; ++r) {
        const glm::uvec3 t = s.triangles[g.refs[r]];
        w += !hasZeroArea(s.vertices[t.x], s.vertices[t.y], s.vertices[t.z]);
    }
    return w;
}

// A voxel holds more than K triangles with area only when it is one sub-voxel, or when the
// budget stopped the build; a split voxel held more than K.
void checkSplitLimits(const AdaptiveGrid& g, const Scene& s, const AdaptiveBuildOptions& opt) {
    const AdaptiveBudgets budgets = adaptiveBudgets(s.triangleCount(), opt);
    const bool budgetHit = g.stats.budgetLimited;
    EXPECT_LE(g.voxels.size(), budgets.voxels);
    EXPECT_LE(g.refs.size(), budgets.refs);
    EXPECT_LE(g.stats.peakBuildBytes, adaptiveBuildByteBound(s.triangleCount(), opt));
    // Leaf depths, for the depth limit.
    std::vector<uint32_t> depthOf(g.voxels.size(), 0);
    {
        std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}};
        while (!stack.empty()) {
            const auto [n, d] = stack.back();
            stack.pop_back();
            const AdaptiveNode nd = g.tree[n];
            if ((nd.axisPlane & 3u) == 3) {
                depthOf[nd.right] = d;
                continue;
            }
            stack.push_back({n + 1, d + 1});
            stack.push_back({nd.right, d + 1});
        }
    }
    EXPECT_EQ(g.stats.treeDepth, *std::max_element(depthOf.begin(), depthOf.end()));
    EXPECT_LE(g.stats.treeDepth, opt.maxTreeDepth);
    for (uint32_t v = 0; v < g.voxels.size(); ++v)
        if (weightOf(g, s, v) > opt.maxPerVoxel && !budgetHit && depthOf[v] < opt.maxTreeDepth) {
            EXPECT_TRUE(oneSubVoxel(g.voxels[v])) << "voxel " << v << " holds " << weightOf(g, s, v);
        }
    // Every inner node covers more than K distinct triangles (else it would be a leaf). The
    // distinct count of a node is that of the union of its leaves' lists.
    std::vector<std::vector<uint32_t>> nodeTris(g.tree.size());
    for (size_t n = g.tree.size(); n-- > 0;) {
        const AdaptiveNode nd = g.tree[n];
        std::vector<uint32_t>& out = nodeTris[n];
        if ((nd.axisPlane & 3u) == 3) {
            const AdaptiveVoxel& v = g.voxels[nd.right];
            out.assign(g.refs.begin() + v.refStart, g.refs.begin() + v.refStart + v.refCount);
        } else {
            const std::vector<uint32_t>&l = nodeTris[n + 1], &r = nodeTris[nd.right];
            std::set_union(l.begin(), l.end(), r.begin(), r.end(), std::back_inserter(out));
            // With refinement below K a node of 2..K triangles may be split (where it paid).
            const uint32_t floor = opt.refineStepCost > 0 ? std::min(1u, opt.maxPerVoxel) : opt.maxPerVoxel;
            EXPECT_GT(out.size(), floor) << "node " << n << " was split needlessly";
        }
    }
}

// A voxel's walk box as a voxel (the box the walk crosses it by; its own without expansion).
AdaptiveVoxel walkBox(const AdaptiveVoxel& v) {
    AdaptiveVoxel w = v;
    w.lo = v.walkLo;
    w.hi = v.walkHi;
    return w;
}

// Walk boxes: each holds the voxel's own box, lies in the lattice, and every voxel meeting it
// (found independently, by a descent of the split tree) lists only triangles the voxel lists;
// without expansion it is the voxel's own box.
void checkWalkBoxes(const AdaptiveGrid& g, const AdaptiveBuildOptions& opt) {
    std::vector<uint32_t> inside;
    uint32_t grown = 0;
    for (uint32_t vi = 0; vi < g.voxels.size(); ++vi) {
        const AdaptiveVoxel& v = g.voxels[vi];
        ASSERT_TRUE(glm::all(glm::lessThanEqual(v.walkLo, v.lo)) && glm::all(glm::greaterThanEqual(v.walkHi, v.hi)))
            << "voxel " << vi;
        ASSERT_TRUE(glm::all(glm::lessThanEqual(v.walkHi, g.lattice))) << "voxel " << vi;
        const bool own = v.walkLo == v.lo && v.walkHi == v.hi;
        if (opt.expandLayers == 0) {
            ASSERT_TRUE(own) << "voxel " << vi << " expanded without expansion";
        }
        if (own) continue;
        ++grown;
        for (int k = 0; k < 3; ++k) EXPECT_LE(std::max(v.lo[k] - v.walkLo[k], v.walkHi[k] - v.hi[k]), opt.expandLayers);
        voxelsInRange(g, v.walkLo, v.walkHi - 1u, inside);
        const auto mine = g.refs.begin() + v.refStart;
        for (uint32_t w : inside) {
            const AdaptiveVoxel& x = g.voxels[w];
            const auto theirs = g.refs.begin() + x.refStart;
            ASSERT_TRUE(std::includes(mine, mine + v.refCount, theirs, theirs + x.refCount))
                << "voxel " << vi << "'s walk box meets voxel " << w << ", which lists other triangles";
        }
    }
    EXPECT_DOUBLE_EQ(g.stats.expandedVoxels, g.voxels.empty() ? 0.0 : grown / double(g.voxels.size()));
}

void checkAll(const AdaptiveGrid& g, const Scene& s, const AdaptiveBuildOptions& opt) {
    checkStructure(g);
    if (testing::Test::HasFatalFailure()) return;
    checkWalkBoxes(g, opt);
    if (testing::Test::HasFatalFailure()) return;
    if (testing::Test::HasFatalFailure()) return;
    checkRefs(g, s);
    checkSplitLimits(g, s, opt);
}

// Two voxels share a face: touching along one axis, overlapping with positive area on the others.
bool faceAdjacent(const AdaptiveVoxel& a, const AdaptiveVoxel& b) {
    int touching = 0, overlapping = 0;
    for (int k = 0; k < 3; ++k) {
        if (a.hi[k] == b.lo[k] || b.hi[k] == a.lo[k]) ++touching;
        else if (a.lo[k] < b.hi[k] && b.lo[k] < a.hi[k]) ++overlapping;
    }
    return touching == 1 && overlapping == 2;
}

// Voxel b holds sub-voxels just across a face of box a (a walk box), overlapping a's range on
// the other two axes with positive area: for boxes that tile (no expansion) b is face-adjacent
// to a; a walk box may overlap the next voxel's own box, which then reaches back into it.
bool acrossFace(const AdaptiveVoxel& a, const AdaptiveVoxel& b) {
    for (int k = 0; k < 3; ++k) {
        const bool beyond = (b.lo[k] <= a.hi[k] && a.hi[k] < b.hi[k]) || (a.lo[k] > 0 && b.lo[k] <= a.lo[k] - 1 && a.lo[k] - 1 < b.hi[k]);
        if (!beyond) continue;
        bool overlap = true;
        for (int j = 0; j < 3; ++j)
            if (j != k) overlap = overlap && a.lo[j] < b.hi[j] && b.lo[j] < a.hi[j];
        if (overlap) return true;
    }
    return false;
}

// The walk: each voxel across a face of the walk box of the one before, none twice, within the
// step bound, and (where a sample point of the segment is clearly inside one sub-voxel) the
// point lies in the walk box of a visited voxel (the voxel holding it, without expansion).
void checkWalk(const AdaptiveGrid& g, const vec3& o, const vec3& d, const char* what, float tMax = kInf) {
    std::set<uint32_t> seen;
    std::vector<float> exits;
    int64_t prev = -1;
    const uint32_t n = walkAdaptiveGrid(g, o, d, 0.0f, tMax, [&](uint32_t v, float tExit) {
        EXPECT_LT(v, g.voxels.size());
        EXPECT_TRUE(seen.insert(v).second) << what << ": voxel " << v << " visited twice";
        if (prev >= 0) {
            const AdaptiveVoxel a = walkBox(g.voxels[prev]);
            if (a.lo == g.voxels[prev].lo && a.hi == g.voxels[prev].hi)
                EXPECT_TRUE(faceAdjacent(a, g.voxels[v])) << what << ": not face-adjacent";
            else
                EXPECT_TRUE(acrossFace(a, g.voxels[v])) << what << ": not across a face of the walk box";
        }
        prev = v;
        exits.push_back(tExit);
        return false;
    });
    ASSERT_EQ(n, seen.size());
    EXPECT_LE(n, adaptiveGridStepBound(g)) << what;

    // Coverage: the segment inside the box, in double.
    double t0 = 0.0, t1 = tMax;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0f) {
            if (o[k] < g.box.lo[k] || o[k] > g.box.hi[k]) t1 = -1.0;
            continue;
        }
        const double a = (double(g.box.lo[k]) - o[k]) / d[k], b = (double(g.box.hi[k]) - o[k]) / d[k];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
    }
    if (!(t0 < t1)) return;
    EXPECT_GT(n, 0u) << what;
    const dvec3 origin(g.box.lo), sub(g.subSize);
    for (int i = 0; i <= 64; ++i) {
        const double t = t0 + (t1 - t0) * (i + 0.5) / 65.0;
        const dvec3 p = dvec3(o) + t * dvec3(d);
        uvec3 c;
        bool clear = true;
        for (int k = 0; k < 3; ++k) {
            const double u = (p[k] - origin[k]) / sub[k];
            const double fl = std::floor(u);
            if (u - fl < 1e-3 || fl + 1.0 - u < 1e-3 || fl < 0.0 || fl >= g.lattice[k]) clear = false;
            c[k] = uint32_t(std::clamp(fl, 0.0, double(g.lattice[k] - 1)));
        }
        if (clear) {
            bool covered = false;
            for (uint32_t v : seen) {
                const AdaptiveVoxel& x = g.voxels[v];
                covered = covered || (glm::all(glm::greaterThanEqual(c, x.walkLo)) && glm::all(glm::lessThan(c, x.walkHi)));
            }
            EXPECT_TRUE(covered) << what << ": sub-voxel at t = " << t << " in no visited walk box";
        }
    }
}

// Float brute force with the shader's triangle test: nearest t, lower index on equal t.
CpuHit bruteForceF(const Scene& s, const vec3& o, const vec3& d, float tMax = kInf) {
    CpuHit h;
    for (uint32_t i = 0; i < s.triangles.size(); ++i) {
        const uvec3 t = s.triangles[i];
        float th;
        if (intersectTriangleF(o, d, s.vertices[t.x], s.vertices[t.y], s.vertices[t.z], 0.0f, std::min(h.t, tMax), th)) {
            h.t = th;
            h.prim = i;
        }
    }
    return h;
}

vec3 randomDir(Rng& r) {
    for (;;) {
        const vec3 d = r.inBox(-1, 1);
        const float l = glm::length(d);
        if (l > 0.1f && l <= 1.0f) return d / l;
    }
}

// Random rays (half from inside the scene box, half from outside aimed at it) through the
// adaptive grid hit exactly what the float brute force hits.
void checkHits(const Scene& scene, const AdaptiveGrid& grid, int rays, uint64_t seed, int minHits) {
    const Bounds b = scene.bounds();
    const vec3 c = b.center(), e = 0.5f * b.extent();
    const float radius = 2.0f * glm::length(e);
    Rng r(seed);
    int hits = 0;
    for (int i = 0; i < rays; ++i) {
        const bool inside = i % 2;
        const vec3 o = inside ? c + e * r.inBox(-1, 1) : c + radius * randomDir(r);
        const vec3 d = inside ? randomDir(r) : glm::normalize(c + 0.5f * e * r.inBox(-1, 1) - o);
        const float tMax = (i % 5 == 0) ? r.range(0.0f, radius) : kInf;  // some finite segments
        const CpuHit got = traceAdaptiveCpu(scene, grid, o, d, 0.0f, tMax);
        const CpuHit want = bruteForceF(scene, o, d, tMax);
        hits += want.hit();
        ASSERT_EQ(got.hit(), want.hit()) << "ray " << i;
        if (!want.hit()) continue;
        ASSERT_EQ(got.t, want.t) << "ray " << i;
        if (got.prim != want.prim) {
            // Only an exact tie in t may pick another triangle.
            const uvec3 t = scene.triangles[got.prim];
            float th = 0.0f;
            ASSERT_TRUE(intersectTriangleF(o, d, scene.vertices[t.x], scene.vertices[t.y], scene.vertices[t.z], 0.0f,
                                           kInf, th));
            EXPECT_EQ(th, want.t) << "ray " << i;
        }
        EXPECT_LE(got.cellsVisited, adaptiveGridStepBound(grid));
        // Any-hit finds some hit.
        EXPECT_TRUE(traceAdaptiveCpu(scene, grid, o, d, 0.0f, tMax, true).hit()) << "ray " << i;
    }
    EXPECT_GE(hits, minHits);
}

TEST(AdaptiveGrid, RandomSceneInvariants) {
    const Scene s = randomScene(3000, 7);
    AdaptiveBuildOptions opt;
    opt.threads = 2;
    const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
    // The region is the uniform grid's box; the lattice at least the uniform heuristic's at
    // lambda = latticeLambda, as adaptiveLatticeResolution says.
    const UniformGrid u = buildUniformGrid(s);
    EXPECT_EQ(g.box.lo, u.box.lo);
    EXPECT_EQ(g.box.hi, u.box.hi);
    EXPECT_EQ(g.lattice, adaptiveLatticeResolution(s, opt));
    // (The heuristic counts the triangles with area: the scene's zero-area ones drive nothing.)
    size_t withArea = 0;
    for (const glm::uvec3& t : s.triangles) withArea += !hasZeroArea(s.vertices[t.x], s.vertices[t.y], s.vertices[t.z]);
    EXPECT_LT(withArea, s.triangleCount());
    EXPECT_TRUE(glm::all(glm::greaterThanEqual(
        g.lattice, gridResolution(s.localBounds(), withArea, opt.latticeLambda, opt.maxLatticePerAxis))));
    EXPECT_GT(g.voxels.size(), 100u);
    checkAll(g, s, opt);
}

TEST(AdaptiveGrid, StadiumSceneInvariants) {
    const Scene s = stadiumScene(4000, 3);
    for (uint32_t expand : {0u, 1u, 16u}) {
        SCOPED_TRACE("expand " + std::to_string(expand));
        AdaptiveBuildOptions opt;
        opt.expandLayers = expand;
        const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
        checkAll(g, s, opt);
        if (expand > 0) {
            EXPECT_GT(g.stats.expandedVoxels, 0.05) << "some voxels should grow";
        }
    }
}

TEST(AdaptiveGrid, SmallKAndLargeK) {
    const Scene s = randomScene(600, 21);
    for (uint32_t k : {0u, 1u, 2u, 50u, 100000u}) {
        AdaptiveBuildOptions opt;
        opt.maxPerVoxel = k;
        const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
        SCOPED_TRACE("K = " + std::to_string(k));
        checkAll(g, s, opt);
        if (k == 0) {
            // Split until every voxel holding a triangle with area is a single sub-voxel (the
            // scene's zero-area triangles drive no split).
            for (uint32_t v = 0; v < g.voxels.size(); ++v)
                if (weightOf(g, s, v) > 0) {
                    ASSERT_TRUE(oneSubVoxel(g.voxels[v]));
                }
        }
        if (k == 100000u) {
            EXPECT_EQ(g.voxels.size(), 1u);
        }
    }
}

TEST(AdaptiveGrid, VoxelBudget) {
    const Scene s = stadiumScene(2000, 8);
    const uint32_t unlimited = uint32_t(buildAdaptiveGrid(s).voxels.size());
    ASSERT_GT(unlimited, 100u);
    for (uint32_t budget : {0u, 1u, 2u, 17u, unlimited / 2, unlimited - 1, unlimited, unlimited + 1}) {
        AdaptiveBuildOptions opt;
        opt.maxVoxels = budget;
        const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
        SCOPED_TRACE("budget " + std::to_string(budget));
        EXPECT_EQ(g.voxels.size(), std::clamp(budget, 1u, unlimited));
        EXPECT_EQ(g.stats.budgetLimited, budget < unlimited);
        checkAll(g, s, opt);
    }
}

// Two builds made the same grid: region, lattice, voxels (boxes, walk boxes, lists), references,
// map and split tree.
void expectSameGrid(const AdaptiveGrid& a, const AdaptiveGrid& b) {
    EXPECT_EQ(a.box.lo, b.box.lo);
    EXPECT_EQ(a.box.hi, b.box.hi);
    EXPECT_EQ(a.lattice, b.lattice);
    EXPECT_TRUE(a.voxelMap == b.voxelMap);
    ASSERT_EQ(a.voxels.size(), b.voxels.size());
    for (size_t v = 0; v < a.voxels.size(); ++v) {
        const AdaptiveVoxel &x = a.voxels[v], &y = b.voxels[v];
        ASSERT_TRUE(x.lo == y.lo && x.hi == y.hi && x.walkLo == y.walkLo && x.walkHi == y.walkHi &&
                    x.refStart == y.refStart && x.refCount == y.refCount)
            << "voxel " << v;
    }
    ASSERT_TRUE(std::equal(a.refs.begin(), a.refs.end(), b.refs.begin(), b.refs.end()));
    ASSERT_EQ(a.tree.size(), b.tree.size());
    for (size_t i = 0; i < a.tree.size(); ++i)
        ASSERT_TRUE(a.tree[i].axisPlane == b.tree[i].axisPlane && a.tree[i].right == b.tree[i].right) << "node " << i;
}

// The budget-limited search (thresholds tried in turn, each extending the last tree that fitted)
// builds the tree the rule defines whichever way it is reached: a forecast that gives up the
// first attempt on any scene (budgetForecast tiny) still ends at the unlimited tree where that
// fits, and where a budget binds, the tree is the same with the forecast on or off and on one
// thread or two.
TEST(AdaptiveGrid, BudgetSearchBuildsTheRulesTree) {
    const Scene s = stadiumScene(2000, 8);
    AdaptiveBuildOptions plain;
    plain.threads = 2;
    const AdaptiveGrid unlimited = buildAdaptiveGrid(s, plain);
    ASSERT_FALSE(unlimited.stats.budgetLimited);
    AdaptiveBuildOptions mistaken = plain;
    mistaken.budgetForecast = 1e-9;
    const AdaptiveGrid searched = buildAdaptiveGrid(s, mistaken);
    EXPECT_FALSE(searched.stats.budgetLimited);
    expectSameGrid(unlimited, searched);

    AdaptiveBuildOptions bound = plain;
    bound.maxVoxels = uint32_t(unlimited.voxels.size() / 3);
    const AdaptiveGrid limited = buildAdaptiveGrid(s, bound);
    EXPECT_TRUE(limited.stats.budgetLimited);
    EXPECT_EQ(limited.voxels.size(), bound.maxVoxels);
    checkAll(limited, s, bound);
    for (double forecast : {0.0, 1e-9}) {
        for (unsigned threads : {1u, 2u}) {
            AdaptiveBuildOptions o = bound;
            o.budgetForecast = forecast;
            o.threads = threads;
            SCOPED_TRACE("forecast " + std::to_string(forecast) + ", threads " + std::to_string(threads));
            expectSameGrid(limited, buildAdaptiveGrid(s, o));
        }
    }
}

// The split nodes of a grid's tree, as their lattice boxes (unique in a k-d tree).
std::set<std::array<uint32_t, 6>> splitBoxes(const AdaptiveGrid& g) {
    std::set<std::array<uint32_t, 6>> boxes;
    forEachNodeBox(g, [&](uint32_t, const AdaptiveNode& nd, const uvec3& lo, const uvec3& hi) {
        if ((nd.axisPlane & 3u) != 3u) boxes.insert({lo.x, lo.y, lo.z, hi.x, hi.y, hi.z});
        return true;
    });
    return boxes;
}

// The budget-limited rule (S(W), then W - 1 in leaf order) makes splits one at a time in a fixed
// order, so one more voxel of budget is the same tree and one more split: every threshold the
// search tries, and its shortcuts (predicted steps, the fill as the last trial near a budget),
// must land on it. Budgets across the range where the search runs, on one thread and two; on
// this scene (738 voxels unlimited) 36 and 78 end with a fill that stops at the budget, 57, 64,
// 71 and 108 with one that completes a threshold first (at 108 with budget left over for the
// next).
TEST(AdaptiveGrid, BudgetLimitedTreesGrowOneSplitAtATime) {
    const Scene s = stadiumScene(2000, 8);
    const uint32_t unlimited = uint32_t(buildAdaptiveGrid(s).voxels.size());
    ASSERT_EQ(unlimited, 738u);  // the budgets below were picked on this tree
    for (uint32_t budget : {36u, 57u, 64u, 71u, 78u, 108u, unlimited / 3, unlimited / 2, unlimited - 2}) {
        AdaptiveBuildOptions a;
        a.maxVoxels = budget;
        a.threads = 2;
        AdaptiveBuildOptions b = a;
        b.maxVoxels = budget + 1;
        b.threads = 1;
        const AdaptiveGrid ga = buildAdaptiveGrid(s, a), gb = buildAdaptiveGrid(s, b);
        SCOPED_TRACE("budget " + std::to_string(budget));
        ASSERT_TRUE(ga.stats.budgetLimited);
        ASSERT_EQ(ga.voxels.size(), budget);  // the fill goes split by split up to the budget
        ASSERT_EQ(gb.voxels.size(), budget + 1);
        const auto sa = splitBoxes(ga), sb = splitBoxes(gb);
        EXPECT_EQ(sa.size() + 1, sb.size());
        EXPECT_TRUE(std::includes(sb.begin(), sb.end(), sa.begin(), sa.end()));
    }
}

TEST(AdaptiveGrid, TreeDepthLimit) {
    // K = 0 on a fine lattice splits deep; the depth limit stops it like the budget does, at
    // the same tree for any thread count.
    const Scene s = stadiumScene(1000, 4);
    for (uint32_t limit : {0u, 1u, 5u, 12u}) {
        AdaptiveBuildOptions opt;
        opt.maxPerVoxel = 0;
        opt.maxTreeDepth = limit;
        opt.threads = 1;
        const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
        SCOPED_TRACE("depth limit " + std::to_string(limit));
        EXPECT_EQ(g.stats.treeDepth, limit);
        if (limit <= 5) {
            EXPECT_EQ(g.voxels.size(), 1u << limit);  // every voxel holds something: a full tree
        }
        checkAll(g, s, opt);
        opt.threads = 3;
        const AdaptiveGrid h = buildAdaptiveGrid(s, opt);
        EXPECT_EQ(g.refs, h.refs);
        ASSERT_EQ(g.tree.size(), h.tree.size());
        for (size_t n = 0; n < g.tree.size(); ++n) ASSERT_EQ(g.tree[n].axisPlane, h.tree[n].axisPlane);
    }
}

// Voxel expansion by its definition, the slow way: rounds of one layer per face (-x, +x, -y,
// +y, -z, +z), a layer taken when every voxel meeting it (found by a descent of the tree) lists
// only triangles the voxel lists. The build's faster tests (occupancy bits, map lookups, range
// queries from the voxel's own path, faces retired at their first failure) must give exactly
// these walk boxes, on each path: the bits with the map, the bits with the tree, the tree alone.
void checkExpansionIsTheDefinition(const AdaptiveGrid& g, uint32_t rounds) {
    std::vector<uint32_t> meets;
    auto listedIn = [&](uint32_t w, uint32_t v) {
        const AdaptiveVoxel& a = g.voxels[w];
        const AdaptiveVoxel& b = g.voxels[v];
        const auto ab = g.refs.begin() + a.refStart, bb = g.refs.begin() + b.refStart;
        return std::includes(bb, bb + b.refCount, ab, ab + a.refCount);
    };
    for (uint32_t v = 0; v < g.voxels.size(); ++v) {
        uvec3 lo = g.voxels[v].lo, hi = g.voxels[v].hi;
        for (uint32_t r = 0; r < rounds; ++r) {
            bool grew = false;
            for (int axis = 0; axis < 3; ++axis)
                for (int positive = 0; positive < 2; ++positive) {
                    if (positive ? hi[axis] >= g.lattice[axis] : lo[axis] == 0) continue;
                    uvec3 llo = lo, lhi = hi - 1u;  // inclusive range for voxelsInRange
                    llo[axis] = lhi[axis] = positive ? hi[axis] : lo[axis] - 1;
                    voxelsInRange(g, llo, lhi, meets);
                    bool ok = true;
                    for (uint32_t w : meets) ok = ok && listedIn(w, v);
                    if (!ok) continue;
                    if (positive) ++hi[axis];
                    else --lo[axis];
                    grew = true;
                }
            if (!grew) break;
        }
        ASSERT_EQ(g.voxels[v].walkLo, lo) << "voxel " << v;
        ASSERT_EQ(g.voxels[v].walkHi, hi) << "voxel " << v;
    }
}

TEST(AdaptiveGrid, ExpansionIsItsDefinition) {
    const Scene random = randomScene(1500, 31), stadium = stadiumScene(1500, 32);
    for (uint32_t rounds : {1u, 16u}) {
        AdaptiveBuildOptions o;
        o.expandLayers = rounds;
        o.refineStepCost = 0.5;
        {
            SCOPED_TRACE("map and occupancy bits, rounds " + std::to_string(rounds));
            const AdaptiveGrid g = buildAdaptiveGrid(random, o);
            ASSERT_TRUE(g.hasMap());
            checkExpansionIsTheDefinition(g, rounds);
        }
        {
            SCOPED_TRACE("occupancy bits and the tree, rounds " + std::to_string(rounds));
            AdaptiveBuildOptions t = o;
            t.maxMapSubVoxels = 0;
            const AdaptiveGrid g = buildAdaptiveGrid(random, t);
            ASSERT_FALSE(g.hasMap());
            checkExpansionIsTheDefinition(g, rounds);
        }
        {
            SCOPED_TRACE("the tree alone (a lattice too fine for bits), rounds " + std::to_string(rounds));
            const AdaptiveGrid g = buildAdaptiveGrid(stadium, o);
            ASSERT_FALSE(g.hasMap());
            ASSERT_GT(g.latticeCount() / 4, uint64_t(16) << 20);  // the bits would pass their 16 MiB
            checkExpansionIsTheDefinition(g, rounds);
        }
    }
}

// Merging (mergeStepCost): each merged voxel is the union of split voxels (boxes and lists),
// the voxels still tile the lattice, both lookups agree everywhere, merged runs obey the cost
// rule, the result does not depend on the threads, the memory stays under the bound, and the walk
// finds the brute force's hits.
TEST(AdaptiveGrid, MergedVoxelsAreUnionsOfSplitVoxels) {
    const Scene scenes[] = {randomScene(3000, 7), stadiumScene(4000, 3), makeProceduralScene("sphereflake:1")};
    for (const Scene& s : scenes) {
        for (uint32_t expand : {0u, 16u}) {
            SCOPED_TRACE(s.name + ", expand " + std::to_string(expand));
            AdaptiveBuildOptions opt;
            opt.expandLayers = expand;
            opt.threads = 2;
            const AdaptiveGrid g0 = buildAdaptiveGrid(s, opt);
            opt.mergeStepCost = kMergeStepCost;
            const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
            ASSERT_GT(g.stats.mergedVoxels, 0u);
            ASSERT_EQ(g.voxels.size() + g.stats.mergedVoxels, g0.voxels.size());
            EXPECT_LE(g.refs.size(), g0.refs.size());
            EXPECT_LE(g.stats.peakBuildBytes, adaptiveBuildByteBound(s.triangleCount(), opt));
            // The same splits; each leaf names the merged voxel that holds its split voxel.
            ASSERT_EQ(g.tree.size(), g0.tree.size());
            std::vector<std::vector<uint32_t>> parts(g.voxels.size());
            for (size_t n = 0; n < g.tree.size(); ++n) {
                ASSERT_EQ(g.tree[n].axisPlane, g0.tree[n].axisPlane);
                if ((g.tree[n].axisPlane & 3u) != 3u) continue;
                const AdaptiveVoxel& part = g0.voxels[g0.tree[n].right];
                ASSERT_LT(g.tree[n].right, g.voxels.size());
                const AdaptiveVoxel& whole = g.voxels[g.tree[n].right];
                ASSERT_TRUE(glm::all(glm::lessThanEqual(whole.lo, part.lo)) && glm::all(glm::lessThanEqual(part.hi, whole.hi)));
                parts[g.tree[n].right].push_back(g0.tree[n].right);
            }
            uint64_t volume = 0;
            uint32_t nextRef = 0;
            for (uint32_t v = 0; v < g.voxels.size(); ++v) {
                const AdaptiveVoxel& x = g.voxels[v];
                ASSERT_FALSE(parts[v].empty()) << "voxel " << v;
                // Its box is the parts' union (their volumes add up: they tile it), its list
                // their lists' union, ascending, in voxel order.
                uint64_t partsVolume = 0;
                std::vector<uint32_t> want;
                for (uint32_t p : parts[v]) {
                    const AdaptiveVoxel& y = g0.voxels[p];
                    partsVolume += uint64_t(y.hi.x - y.lo.x) * (y.hi.y - y.lo.y) * (y.hi.z - y.lo.z);
                    want.insert(want.end(), g0.refs.begin() + y.refStart, g0.refs.begin() + y.refStart + y.refCount);
                }
                std::sort(want.begin(), want.end());
                want.erase(std::unique(want.begin(), want.end()), want.end());
                const uint64_t vol = uint64_t(x.hi.x - x.lo.x) * (x.hi.y - x.lo.y) * (x.hi.z - x.lo.z);
                ASSERT_EQ(partsVolume, vol) << "voxel " << v;
                volume += vol;
                ASSERT_EQ(x.refStart, nextRef);
                nextRef += x.refCount;
                ASSERT_EQ(std::vector<uint32_t>(g.refs.begin() + x.refStart, g.refs.begin() + x.refStart + x.refCount), want)
                    << "voxel " << v;
                if (expand == 0) {
                    EXPECT_EQ(x.walkLo, x.lo);
                    EXPECT_EQ(x.walkHi, x.hi);
                }
                // Merged voxels pay at most what their parts did: A·(n + s) against the sum.
                if (parts[v].size() > 1) {
                    auto cost = [&](const AdaptiveVoxel& y, size_t n) {
                        const glm::dvec3 e = glm::dvec3(y.hi - y.lo) * glm::dvec3(g.subSize);
                        return (e.x * e.y + e.y * e.z + e.z * e.x) * (double(n) + kMergeStepCost);
                    };
                    double sum = 0.0;
                    for (uint32_t p : parts[v]) sum += cost(g0.voxels[p], g0.voxels[p].refCount);
                    EXPECT_LE(cost(x, x.refCount), sum * (1.0 + 1e-9)) << "voxel " << v;
                }
            }
            ASSERT_EQ(nextRef, g.refs.size());
            ASSERT_EQ(volume, g.latticeCount());
            // Lookups: the map and the tree name the same voxel, which holds the sub-voxel.
            Rng r(91 + expand);
            for (int i = 0; i < 20000; ++i) {
                const uvec3 c(r.next() % g.lattice.x, r.next() % g.lattice.y, r.next() % g.lattice.z);
                const uint32_t v = g.lookupTree(c);
                ASSERT_TRUE(glm::all(glm::greaterThanEqual(c, g.voxels[v].lo)) && glm::all(glm::lessThan(c, g.voxels[v].hi)));
                if (g.hasMap()) {
                    ASSERT_EQ(g.lookupMap(c), v);
                }
            }
            if (expand > 0) checkWalkBoxes(g, opt);
            opt.threads = 1;
            expectSameGrid(g, buildAdaptiveGrid(s, opt));
            checkHits(s, g, 2000, 41 + expand, 200);
        }
    }
}

TEST(AdaptiveGrid, SameOutputForAnyThreadCount) {
    const Scene s = stadiumScene(3000, 5);
    AdaptiveBuildOptions one, two, four;
    one.threads = 1;
    two.threads = 2;
    four.threads = 4;
    const AdaptiveGrid a = buildAdaptiveGrid(s, one);
    for (const AdaptiveBuildOptions* opt : {&two, &four}) {
        SCOPED_TRACE(std::to_string(opt->threads) + " threads");
        expectSameGrid(a, buildAdaptiveGrid(s, *opt));  // walk boxes too: expansion runs on the threads
    }
}

TEST(AdaptiveGrid, EmptyScene) {
    const Scene s;
    const AdaptiveGrid g = buildAdaptiveGrid(s);
    EXPECT_EQ(g.lattice, uvec3(1));
    ASSERT_EQ(g.voxels.size(), 1u);
    EXPECT_EQ(g.voxels[0].lo, uvec3(0));
    EXPECT_EQ(g.voxels[0].hi, uvec3(1));
    EXPECT_EQ(g.voxels[0].refCount, 0u);
    EXPECT_TRUE(g.refs.empty());
    EXPECT_EQ(g.voxelMap, HugeVector<uint32_t>({0}));
    ASSERT_EQ(g.tree.size(), 1u);
    EXPECT_EQ(g.tree[0].axisPlane, 3u);
    EXPECT_EQ(g.tree[0].right, 0u);
    EXPECT_EQ(g.stats.emptyFraction, 1.0);
    EXPECT_EQ(g.stats.refsPerTriangle, 0.0);
    checkStructure(g);
    // Rays walk the single voxel and hit nothing.
    EXPECT_EQ(walkAdaptiveGrid(g, vec3(0), vec3(1, 0, 0), 0.0f, kInf, [](uint32_t, float) { return false; }), 1u);
    EXPECT_FALSE(traceAdaptiveCpu(s, g, vec3(-3, 0.1f, 0.2f), vec3(1, 0, 0)).hit());
}

TEST(AdaptiveGrid, SingleTriangleAndPoint) {
    Scene s;
    s.materials.push_back({});
    s.addTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 1}, 0);
    AdaptiveBuildOptions opt;
    opt.maxPerVoxel = 0;  // even K = 0: splits down to single sub-voxels around the triangle
    const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
    EXPECT_EQ(g.lattice, uvec3(2));  // round(cbrt(8)) per axis
    checkAll(g, s, opt);
    checkHits(s, g, 400, 3, 20);

    // A point triangle is never reported by the triangle test, so it is listed nowhere.
    Scene p;
    p.addTriangle({1000, -2000, 3}, {1000, -2000, 3}, {1000, -2000, 3}, 0);
    const AdaptiveGrid gp = buildAdaptiveGrid(p);
    EXPECT_EQ(gp.lattice, uvec3(1));
    EXPECT_TRUE(gp.refs.empty());
    checkAll(gp, p, {});
}

TEST(AdaptiveGrid, FlatScene) {
    Scene s = randomScene(2000, 5);
    for (vec3& v : s.vertices) v.z = 0.0f;
    AdaptiveBuildOptions opt;
    const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
    EXPECT_EQ(g.lattice.z, 1u);
    EXPECT_GT(g.lattice.x, 20u);
    checkAll(g, s, opt);
    Rng r(4);
    for (int i = 0; i < 300; ++i) checkWalk(g, 3.0f * randomDir(r), -randomDir(r), "flat");
    for (int i = 0; i < 300; ++i) {
        // Rays in the plane of the scene and crossing it.
        const vec3 o(r.range(-1, 1), r.range(-1, 1), 0.0f);
        vec3 d = randomDir(r);
        d.z = (i % 2) ? 0.0f : -0.0f;
        checkWalk(g, o, glm::normalize(d), "in plane");
    }
    checkHits(s, g, 1000, 6, 100);
}

TEST(AdaptiveGrid, SplitPlaneBalancesRegistrations) {
    // Two equal clusters at x ~ 1 and x ~ 9 over a long box: the root splits along x (the longest
    // axis) between them, near the middle.
    Scene s;
    Rng r(12);
    s.addTriangle({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0);
    s.addTriangle({10, 2, 2}, {10, 2, 2}, {10, 2, 2}, 0);
    for (int i = 0; i < 400; ++i) {
        const vec3 a = vec3(i % 2 ? 9.0f : 1.0f, 1, 1) + 0.2f * r.inBox(-1, 1);
        s.addTriangle(a, a + 0.05f * r.inBox(-1, 1), a + 0.05f * r.inBox(-1, 1), 0);
    }
    const AdaptiveGrid g = buildAdaptiveGrid(s);
    ASSERT_NE(g.tree[0].axisPlane & 3u, 3u);
    EXPECT_EQ(g.tree[0].axisPlane & 3u, 0u);
    const float plane = g.box.lo.x + float(g.tree[0].axisPlane >> 2) * g.subSize.x;
    EXPECT_GT(plane, 1.5f);
    EXPECT_LT(plane, 8.5f);
    // Balanced and equally good everywhere between the clusters: the plane nearest the middle.
    EXPECT_NEAR(double(g.tree[0].axisPlane >> 2), 0.5 * g.lattice.x, 0.5 + 1e-9);
    checkAll(g, s, {});
}

TEST(AdaptiveGrid, WalkIsFaceConnectedAndBounded) {
    const Scene scene = stadiumScene(3000, 9);
    for (uint32_t expand : {0u, 16u}) {
    SCOPED_TRACE("expand " + std::to_string(expand));
    AdaptiveBuildOptions eo;
    eo.expandLayers = expand;
    const AdaptiveGrid g = buildAdaptiveGrid(scene, eo);
    ASSERT_GT(g.voxels.size(), 100u);
    const vec3 c = scene.bounds().center();
    const float radius = 1.5f * glm::length(scene.bounds().extent());
    Rng r(7);
    for (int i = 0; i < 1500; ++i) checkWalk(g, c + radius * randomDir(r), -randomDir(r), "random outside");
    for (int i = 0; i < 1500; ++i) checkWalk(g, c + 10.0f * r.inBox(-1, 1), randomDir(r), "random inside");
    for (int i = 0; i < 300; ++i) checkWalk(g, c + radius * randomDir(r), randomDir(r), "random segment", radius);

    // Diagonals through lattice points, axis-parallel rays with +0 and -0 components, and rays
    // lying in lattice planes or grazing them.
    const vec3 lo = g.box.lo, ss = g.subSize;
    auto latticePoint = [&] {
        return lo + ss * vec3(uvec3(r.next() % (g.lattice.x + 1), r.next() % (g.lattice.y + 1),
                                    r.next() % (g.lattice.z + 1)));
    };
    for (int i = 0; i < 300; ++i) {
        const vec3 p = latticePoint();
        checkWalk(g, p, glm::normalize(vec3(1, 1, 1)), "diagonal (1,1,1)");
        checkWalk(g, p, glm::normalize(vec3(-1, 1, -1)), "diagonal (-1,1,-1)");
        checkWalk(g, p, glm::normalize(vec3(ss.x, -ss.y, ss.z)), "lattice diagonal");
        checkWalk(g, p, glm::normalize(vec3(2 * ss.x, ss.y, 0)), "lattice diagonal in plane");
        checkWalk(g, p, vec3(1, 0, 0), "+x");
        checkWalk(g, p, vec3(-1, -0.0f, 0), "-x with -0");
        checkWalk(g, p, vec3(-0.0f, -1, 0), "-y");
        checkWalk(g, p, vec3(0, -0.0f, 1), "+z");
        checkWalk(g, p, glm::normalize(vec3(1, 1e-6f, -1e-7f)), "grazing +x");
        checkWalk(g, p, glm::normalize(vec3(-1e-7f, 1e-6f, -1)), "grazing -z");
        const vec3 q = latticePoint();
        if (q != p) checkWalk(g, p, glm::normalize(q - p), "lattice point to lattice point");
    }
    // Origins on the box faces and outside with zero components.
    checkWalk(g, vec3(lo.x, c.y, c.z), vec3(1, 0, 0), "from the -x face");
    checkWalk(g, vec3(g.box.hi.x, c.y, c.z), vec3(-1, -0.0f, 0), "from the +x face");
    checkWalk(g, vec3(lo.x - 1, c.y, g.box.hi.z + 1), vec3(1, 0, 0), "missing beside the box");
    }
}

// The walk of walkAdaptiveGrid with the GPU's likely contractions (o + d·t and the face
// position lo + c·subSize as fused multiply-adds, as NVIDIA's compiler emits them), and the
// monotone rule switchable: returns the voxels visited, or -1 if a voxel came twice (a bounce).
int fusedWalk(const AdaptiveGrid& g, vec3 o, vec3 d, bool monotone) {
    const vec3 gmin = g.box.lo, gmax = g.box.hi, cs = g.subSize, invSub = vec3(g.lattice) / (gmax - gmin);
    const vec3 invD = 1.0f / d;
    float tEnter = 0.0f, tLeave = kInf;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0f) {
            if (o[k] < gmin[k] || o[k] > gmax[k]) return 0;
            continue;
        }
        const float t0 = (gmin[k] - o[k]) * invD[k], t1 = (gmax[k] - o[k]) * invD[k];
        tEnter = std::max(tEnter, std::min(t0, t1));
        tLeave = std::min(tLeave, std::max(t0, t1));
    }
    if (!(tEnter <= tLeave)) return 0;
    const glm::ivec3 lat(g.lattice);
    glm::ivec3 c;
    for (int k = 0; k < 3; ++k)
        c[k] = std::clamp(int(std::floor((std::fma(d[k], tEnter, o[k]) - gmin[k]) * invSub[k])), 0, lat[k] - 1);
    std::set<uint32_t> seen;
    for (uint32_t i = 0; i < adaptiveGridStepBound(g); ++i) {
        const uint32_t vi = g.lookup(uvec3(c));
        if (!seen.insert(vi).second) return -1;
        const AdaptiveVoxel& v = g.voxels[vi];
        vec3 tf;
        for (int k = 0; k < 3; ++k)
            tf[k] = d[k] == 0.0f ? kInf : (std::fma(float(d[k] > 0.0f ? v.walkHi[k] : v.walkLo[k]), cs[k], gmin[k]) - o[k]) * invD[k];
        const float tExit = std::min({tf.x, tf.y, tf.z});
        if (tExit >= tLeave) return int(seen.size());
        const int axis = (tf.x < tf.y) ? ((tf.x < tf.z) ? 0 : 2) : ((tf.y < tf.z) ? 1 : 2);
        glm::ivec3 n;
        for (int k = 0; k < 3; ++k) {
            n[k] = std::clamp(int(std::floor((std::fma(d[k], tExit, o[k]) - gmin[k]) * invSub[k])), int(v.walkLo[k]),
                              int(v.walkHi[k]) - 1);
            if (monotone) n[k] = d[k] > 0.0f ? std::max(n[k], c[k]) : std::min(n[k], c[k]);
        }
        n[axis] = d[axis] > 0.0f ? int(v.walkHi[axis]) : int(v.walkLo[axis]) - 1;
        if (n[axis] < 0 || n[axis] >= lat[axis]) return int(seen.size());
        c = n;
    }
    return -1;
}

// With expanded (overlapping) walk boxes and fused arithmetic, camera rays must not bounce
// between two walk boxes where they pass an edge: the monotone step rule (header) prevents it.
// Without the rule the same fused walk does bounce here (H100 run 13, before the rule: 11 of
// 2 M bunny rays ran to the step limit), which keeps this test able to fail.
TEST(AdaptiveGrid, ExpandedWalkNeverBouncesWithFusedArithmetic) {
    const Scene scene = makeProceduralScene("teapot-stadium");
    const AdaptiveGrid g = buildAdaptiveGrid(scene);  // expansion on (the default)
    ASSERT_GT(g.stats.expandedVoxels, 0.0);
    Camera cam;
    cam.eye = {0.0, 0.0, 3.0};
    cam.target = {0.0, 0.0, 0.0};
    cam.fovDeg = 60;
    const uint32_t w = 640, h = 360;
    const Camera::Basis b = cam.basis(w, h);
    int bouncesWithoutRule = 0;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const vec3 d = vec3(cam.direction(b, x, y, w, h));
            ASSERT_GE(fusedWalk(g, vec3(cam.eye), d, true), 0) << "pixel " << x << "," << y << " bounced";
            bouncesWithoutRule += fusedWalk(g, vec3(cam.eye), d, false) < 0;
        }
    std::printf("  walks that bounce without the monotone rule: %d of %u\n", bouncesWithoutRule, w * h);
    EXPECT_GT(bouncesWithoutRule, 0) << "the fused model no longer reproduces the bounce: the test proves nothing";
}

TEST(AdaptiveGrid, HitsEqualFloatBruteForce) {
    {
        SCOPED_TRACE("random scene");
        const Scene s = randomScene(1500, 4);
        checkHits(s, buildAdaptiveGrid(s), 4000, 99, 1000);
    }
    {
        SCOPED_TRACE("stadium scene");
        const Scene s = stadiumScene(3000, 2);
        checkHits(s, buildAdaptiveGrid(s), 3000, 5, 1000);
    }
    {
        SCOPED_TRACE("stadium scene, no expansion");
        const Scene s = stadiumScene(3000, 2);
        AdaptiveBuildOptions opt;
        opt.expandLayers = 0;
        checkHits(s, buildAdaptiveGrid(s, opt), 3000, 5, 1000);
    }
    {
        SCOPED_TRACE("random scene, expansion 64");
        const Scene s = randomScene(1500, 4);
        AdaptiveBuildOptions opt;
        opt.expandLayers = 64;
        checkHits(s, buildAdaptiveGrid(s, opt), 4000, 99, 1000);
    }
    {
        SCOPED_TRACE("random scene, K = 1, fine lattice");
        const Scene s = randomScene(800, 13);
        AdaptiveBuildOptions opt;
        opt.maxPerVoxel = 1;
        opt.latticeLambda = 30.0;
        checkHits(s, buildAdaptiveGrid(s, opt), 2000, 17, 500);
    }
}

TEST(AdaptiveGrid, RefinementBelowK) {
    // Surface-area refinement below K: more, smaller voxels on an evenly filled scene, the same
    // invariants, exact hits, thread-independent output, and no explosion where triangles
    // crowd below the sub-voxel size (the stadium's knot).
    for (int scene = 0; scene < 2; ++scene) {
        const Scene s = scene == 0 ? randomScene(2000, 31) : stadiumScene(3000, 6);
        SCOPED_TRACE(scene == 0 ? "random scene" : "stadium scene");
        AdaptiveBuildOptions plain, opt;
        opt.refineStepCost = 0.5;
        opt.threads = 1;
        const AdaptiveGrid a = buildAdaptiveGrid(s, plain);
        const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
        checkAll(g, s, opt);
        EXPECT_GT(g.voxels.size(), a.voxels.size());
        // Bounded growth (the plain rule at K = 4 makes 0.86 M voxels of the 13 k on the
        // procedural teapot-stadium: see adaptive_grid.h).
        EXPECT_LT(g.voxels.size(), 8 * a.voxels.size()) << g.voxels.size() << " refined, " << a.voxels.size() << " plain";
        EXPECT_LT(g.stats.meanPerNonEmptyVoxel, a.stats.meanPerNonEmptyVoxel);
        opt.threads = 3;
        const AdaptiveGrid h = buildAdaptiveGrid(s, opt);
        EXPECT_EQ(g.refs, h.refs);
        ASSERT_EQ(g.tree.size(), h.tree.size());
        for (size_t n = 0; n < g.tree.size(); ++n) ASSERT_EQ(g.tree[n].axisPlane, h.tree[n].axisPlane);
        checkHits(s, g, 2000, 41, 500);
    }
}

TEST(AdaptiveGrid, CountsEvenOutOnClusteredScene) {
    // Compared with uniform grids on clustered scenes: one with as many cells as the adaptive
    // grid has voxels, and the default one (lambda 4, tens of times more cells).
    auto compare = [](const Scene& s, const AdaptiveBuildOptions& opt, uint32_t vsSame, double vsDefault) {
        const AdaptiveGrid a = buildAdaptiveGrid(s, opt);
        GridBuildOptions same;
        same.lambda = double(a.voxels.size()) / double(s.triangleCount());
        const UniformGrid u = buildUniformGrid(s, same);
        const UniformGrid ud = buildUniformGrid(s);
        const std::string info = "adaptive: " + std::to_string(a.voxels.size()) + " voxels, max " +
                                 std::to_string(a.stats.maxPerVoxel) + "; uniform at equal cells: " +
                                 std::to_string(u.cellCount()) + " cells, max " + std::to_string(u.stats.maxPerCell) +
                                 "; default uniform: " + std::to_string(ud.cellCount()) + " cells, max " +
                                 std::to_string(ud.stats.maxPerCell);
        EXPECT_NEAR(double(u.cellCount()) / a.voxels.size(), 1.0, 0.35) << info;
        EXPECT_LT(a.voxels.size() * 10, ud.cellCount()) << info;
        EXPECT_LT(a.stats.maxPerVoxel * vsSame, u.stats.maxPerCell) << info;
        EXPECT_LT(a.stats.maxPerVoxel * vsDefault, double(ud.stats.maxPerCell)) << info;
    };
    {
        SCOPED_TRACE("loose cluster");
        compare(stadiumScene(4000, 1, 3.0f), {}, 10, 1.2);
    }
    {
        SCOPED_TRACE("tight cluster");
        compare(stadiumScene(4000, 1, 1.5f), {}, 10, 4.0);
    }
}

// Teapot in a stadium: thousands of tiny triangles in a unit cube at the centre of a 2000-unit
// box with a floor, walls and a few scattered triangles. The uniform grid puts the whole cluster
// into one cell; the implicit lattice is fine enough (no map: it has ~2^47 sub-voxels) for the
// adaptive grid to cut it down to voxels of about K triangles.
Scene tinyClusterInHugeBox(uint32_t cluster, uint64_t seed) {
    Scene s;
    s.materials.push_back({});
    Rng r(seed);
    for (uint32_t i = 0; i < cluster; ++i) {
        const vec3 a = vec3(0.3f, 0.7f, -0.2f) + r.inBox(-0.5f, 0.5f);
        s.addTriangle(a, a + 0.02f * r.inBox(-1, 1), a + 0.02f * r.inBox(-1, 1), 0);
    }
    const float L = 1000.0f;
    s.addTriangle({-L, -L, -L}, {L, -L, -L}, {L, -L, L}, 0);  // floor
    s.addTriangle({-L, -L, -L}, {L, -L, L}, {-L, -L, L}, 0);
    s.addTriangle({-L, -L, -L}, {-L, L, -L}, {-L, L, L}, 0);  // wall
    s.addTriangle({L, L, L}, {-L, L, L}, {L, -L, L}, 0);      // back wall
    for (uint32_t i = 0; i < 100; ++i) {
        const vec3 a = r.inBox(-L, L);
        s.addTriangle(a, a + 5.0f * r.inBox(-1, 1), a + 5.0f * r.inBox(-1, 1), 0);
    }
    return s;
}

// Rays from around the cluster aimed into it: the hits equal the float brute force, and the
// adaptive grid tests a small fraction of the triangles the uniform grid tests.
void checkClusterRays(const Scene& s, const AdaptiveGrid& a, const vec3& centre, float spread, float distance,
                      int rays, uint64_t seed, double maxRatio) {
    const UniformGrid u = buildUniformGrid(s);
    const Occupancy occ = buildOccupancy(u, 0);
    Rng r(seed);
    uint64_t testedA = 0, testedU = 0;
    int hits = 0;
    for (int i = 0; i < rays; ++i) {
        const vec3 o = centre + distance * randomDir(r);
        const vec3 d = glm::normalize(centre + spread * r.inBox(-1, 1) - o);
        const CpuHit got = traceAdaptiveCpu(s, a, o, d);
        const CpuHit uni = traceUniformCpu(s, u, occ, o, d);
        const CpuHit want = bruteForceF(s, o, d);
        ASSERT_EQ(got.hit(), want.hit()) << "ray " << i;
        ASSERT_EQ(got.t, want.t) << "ray " << i;
        ASSERT_EQ(uni.t, want.t) << "ray " << i;
        hits += want.hit();
        testedA += got.trisTested;
        testedU += uni.trisTested;
        EXPECT_LE(got.cellsVisited, adaptiveGridStepBound(a));
    }
    EXPECT_GT(hits, rays / 4);
    EXPECT_LT(double(testedA), maxRatio * double(testedU))
        << "triangles tested per ray: adaptive " << double(testedA) / rays << ", uniform " << double(testedU) / rays;
}

TEST(AdaptiveGrid, TinyClusterInHugeBox) {
    const Scene s = tinyClusterInHugeBox(6000, 4);
    AdaptiveBuildOptions opt;
    const AdaptiveGrid a = buildAdaptiveGrid(s, opt);
    const UniformGrid u = buildUniformGrid(s);
    SCOPED_TRACE("adaptive: lattice " + std::to_string(a.lattice.x) + ", " + std::to_string(a.voxels.size()) +
                 " voxels, max " + std::to_string(a.stats.maxPerVoxel) + "; uniform max " +
                 std::to_string(u.stats.maxPerCell));
    EXPECT_FALSE(a.hasMap());
    EXPECT_EQ(a.stats.bytesMap, 0u);
    EXPECT_GE(a.lattice.x, 1u << 15);  // sub-voxels of a few hundredths in a 2000-unit box
    EXPECT_GE(u.stats.maxPerCell, 5000u);
    EXPECT_LE(a.stats.maxPerVoxel, 4 * opt.maxPerVoxel);
    EXPECT_LT(a.stats.meanPerNonEmptyVoxel, double(opt.maxPerVoxel));
    EXPECT_LT(a.voxels.size(), 4 * s.triangleCount());
    checkAll(a, s, opt);
    checkClusterRays(s, a, vec3(0.3f, 0.7f, -0.2f), 0.5f, 3.0f, 400, 8, 0.04);  // (a soup: rays cross much of it)
    Rng r(5);
    for (int i = 0; i < 200; ++i)
        checkWalk(a, vec3(0.3f, 0.7f, -0.2f) + 2.0f * randomDir(r), randomDir(r), "through the cluster");
    for (int i = 0; i < 100; ++i) checkWalk(a, 1500.0f * randomDir(r), -randomDir(r), "across the box");
}

TEST(AdaptiveGrid, TeapotStadiumProceduralScene) {
    // The project's own stadium: a 32k-triangle torus knot about 1 unit across in a 1000-unit
    // arena. The lattice is capped at 2^16 (or less) per axis, so single sub-voxels on the knot
    // may hold a few dozen triangles; the point is the work per ray.
    const Scene s = makeProceduralScene("teapot-stadium");
    AdaptiveBuildOptions opt;
    const AdaptiveGrid a = buildAdaptiveGrid(s, opt);
    const UniformGrid u = buildUniformGrid(s);
    SCOPED_TRACE("adaptive: lattice " + std::to_string(a.lattice.x) + ", " + std::to_string(a.voxels.size()) +
                 " voxels, max " + std::to_string(a.stats.maxPerVoxel) + "; uniform max " +
                 std::to_string(u.stats.maxPerCell));
    EXPECT_FALSE(a.hasMap());
    EXPECT_GE(u.stats.maxPerCell, 30000u);
    EXPECT_LE(a.stats.maxPerVoxel, 16 * opt.maxPerVoxel);
    EXPECT_LT(a.stats.meanPerNonEmptyVoxel, 2.0 * opt.maxPerVoxel);
    EXPECT_LT(a.voxels.size(), s.triangleCount());
    checkStructure(a);
    checkClusterRays(s, a, vec3(0.0f, 0.8f, 0.0f), 0.6f, 4.0f, 300, 9, 0.005);
}

TEST(AdaptiveGrid, MapAndTreeLookupsAgree) {
    // The same build with and without the map: identical voxels and tree; the walk (map
    // lookups in one, tree descents in the other) visits the same voxels.
    const Scene s = stadiumScene(2000, 6);
    AdaptiveBuildOptions withMap, without;
    withMap.maxMapSubVoxels = ~uint64_t(0);
    withMap.maxLatticePerAxis = 200;
    without = withMap;
    without.maxMapSubVoxels = 0;
    const AdaptiveGrid m = buildAdaptiveGrid(s, withMap), t = buildAdaptiveGrid(s, without);
    ASSERT_TRUE(m.hasMap());
    ASSERT_FALSE(t.hasMap());
    EXPECT_EQ(t.stats.bytesMap, 0u);
    EXPECT_EQ(m.lattice, t.lattice);
    EXPECT_EQ(m.refs, t.refs);
    ASSERT_EQ(m.tree.size(), t.tree.size());
    for (size_t n = 0; n < m.tree.size(); ++n) ASSERT_EQ(m.tree[n].axisPlane, t.tree[n].axisPlane);
    checkAll(m, s, withMap);
    checkStructure(t);
    const vec3 c = s.bounds().center();
    Rng r(2);
    for (int i = 0; i < 500; ++i) {
        const vec3 o = c + 40.0f * randomDir(r), d = -randomDir(r);
        std::vector<uint32_t> a, b;
        walkAdaptiveGrid(m, o, d, 0.0f, kInf, [&](uint32_t v, float) { return a.push_back(v), false; });
        walkAdaptiveGrid(t, o, d, 0.0f, kInf, [&](uint32_t v, float) { return b.push_back(v), false; });
        ASSERT_EQ(a, b) << "ray " << i;
    }
}

TEST(AdaptiveGrid, LatticeFollowsTriangleSize) {
    // Per the rule: max(lambda heuristic, ceil(extent / h)), h = quantile size / sub-voxels per
    // triangle, capped per axis; a flat axis keeps one sub-voxel.
    Scene s;
    s.materials.push_back({});
    for (int i = 0; i < 100; ++i) {
        const vec3 a(float(i), 0.0f, float(i % 10));
        s.addTriangle(a, a + vec3(0.5f, 0, 0), a + vec3(0, 0, 0.5f), 0);  // size 0.5, flat in y
    }
    AdaptiveBuildOptions opt;
    opt.latticeLambda = 1.0;
    opt.subVoxelsPerTriangle = 4.0;  // h = 0.125
    const uvec3 res = adaptiveLatticeResolution(s, opt);
    EXPECT_EQ(res.y, 1u);
    EXPECT_EQ(res.x, uint32_t(std::ceil(99.5 / 0.125)));
    EXPECT_EQ(res.z, uint32_t(std::ceil(9.5 / 0.125)));
    opt.maxLatticePerAxis = 100;
    EXPECT_EQ(adaptiveLatticeResolution(s, opt), uvec3(100, 1, 76));
    opt.maxLatticePerAxis = ~0u;  // clamped to 2^16
    opt.subVoxelsPerTriangle = 1e6;
    // x reaches 2^16; z is held by the precision cap: sub-voxels of at least 64 float ulps of
    // the largest coordinate (about 99.5 here), 9.5 / (64 · 2^-23 · M) of them.
    bool capped = false;
    const uvec3 fine = adaptiveLatticeResolution(s, opt, &capped);
    const AdaptiveGrid g = buildAdaptiveGrid(s, opt);
    const double minSub = 64.0 * std::ldexp(double(coordinateMagnitude(g.box)), -23);
    EXPECT_TRUE(capped);
    EXPECT_EQ(fine, uvec3(kAdaptiveMaxLatticePerAxis, 1,
                          uint32_t(std::floor((double(g.box.hi.z) - double(g.box.lo.z)) / minSub))));
    EXPECT_LT(fine.z, kAdaptiveMaxLatticePerAxis);
    EXPECT_EQ(g.lattice, fine);
    EXPECT_TRUE(g.stats.precisionCapped);
    EXPECT_GE(double(g.subSize.z), minSub * (1.0 - 1e-6));
    checkAll(g, s, opt);
}

}  // namespace
}  // namespace gt
