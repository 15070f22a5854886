#pragma once
// Adaptive grid, as the method builds it (paper §3.1): a fine lattice of sub-voxels laid over
// the region that holds objects; the region is split in two along a lattice plane, and the
// more populated voxel is split again, until every voxel holds at most K triangles or is one
// sub-voxel wide. Voxels are axis-aligned boxes on the lattice that tile the region exactly.
//
// The lattice is implicit: nothing is stored per sub-voxel during the build. Each voxel being
// split carries its own triangle list (conservative, see "Insertion" below), so the lattice can
// be far finer than a uniform grid could afford: up to 2^16 sub-voxels per axis, which lets a
// "teapot in a stadium" (a 1-unit object in a 1000-unit arena) be cut down to voxels of a few
// triangles.
//
// Lattice resolution (adaptiveLatticeResolution): per axis of non-zero scene extent,
//   max(gridResolution(scene bounds, N, latticeLambda)[k], ceil(extent[k] / h)),
//   h = (triangleSizeQuantile-quantile of the triangles' sizes) / subVoxelsPerTriangle,
// clamped to [1, maxLatticePerAxis (<= 2^16)]; N and the sizes count only triangles with area
// (triangle.h: zero-area ones, which real files hold by the ten thousand, make nothing finer),
// a triangle's size is its bounding box's largest extent. Flat axes (zero scene extent) get one
// sub-voxel. Then the precision cap (grid_common.h): no sub-voxel narrower than kMinCellUlps
// (64) float ulps of the region's largest coordinate (stats.precisionCapped when it binds; in
// the scene's local frame, scene.h, it binds only past 2^18 sub-voxels per axis). Defaults: latticeLambda 8, the 10 % quantile, 0.5 sub-voxels per triangle (a
// sub-voxel spans about two of the smaller triangles). So where triangles are tiny against the
// scene (teapot in a stadium: 0.013-unit triangles in a 1000-unit arena) the lattice gets
// 38196 sub-voxels across the arena (2^16 at most), and on evenly filled scenes it stays near
// the 8·N floor. Finer is not better: voxels stop splitting only at <= K or one sub-voxel, and
// where more than K triangles meet (a vertex of high valence, a sub-voxel-sized patch of a
// dense surface) a finer lattice only adds chains of ever smaller voxels repeating the same
// triangles. Measured on bunny, Sponza
// and sphereflake (20k random rays from inside the scene box, CPU walk, K = 6): sub-voxels of
// 1/2 the 10 % triangle size instead of 2× tested 17-60 % more triangles per ray, with 2.3-2.5×
// the voxels.
//
// K (maxPerVoxel) default 6: against K = 8 it tests 19-25 % fewer triangles per ray for 3-4 %
// more voxels per ray and 14-25 % more voxels (same scenes and rays); K <= 4 explodes on
// teapot-stadium (the knot's triangles are smaller than its sub-voxels, so voxels on it can
// only stop at one sub-voxel: 0.86 M voxels at K = 4 against 13 k at K = 6).
//
// Refinement below K (refineStepCost C > 0; the app's default on CPU drivers, C = 0.5): a voxel
// of 2..K triangles is split as well (same axis and plane rule) and the split kept only where
// C + (A_L·n_L + A_R·n_R) / A < n (box surface areas A, triangle counts n), else the voxel
// stays a leaf. Splits whose halves repeat the parent's triangles never pass, which is what
// keeps teapot-stadium at 17 k voxels where plain K = 4 makes 0.86 M. Measured (lavapipe,
// 2026-12-16): random 10k 6.3 instead of 10.0 triangles tested per ray for 2.8 instead of 2.2
// voxels; frame time -7 % (random) to -29 % (teapot.obj) with shadow rays.
//
// Split rule: every voxel with more than K triangles is split (where a budget binds, only those
// above a weight threshold, see "Determinism" below; a voxel at depth maxTreeDepth (<= 63) is not
// split either, so a tree lookup reads at most maxTreeDepth + 1 nodes). Here and in K and the
// refinement cost a voxel's triangles are those of its list that have area: zero-area triangles
// stay listed where they overlap (the float test can report one with three distinct vertices, at a
// rounding) but drive no split, no plane and no cost. Its split axis is its longest axis in world
// units among those more than one sub-voxel wide (equal lengths: the lower axis). Its split plane
// is, among up to 63 candidate lattice planes spread evenly over the voxel's lattice range on that
// axis (all interior planes when there are at most 63; else plane_j = lo + floor((j + 1)·n / 64), j
// = 0..62, n = hi − lo, which includes the middle plane lo + floor(n / 2)), the one that best
// balances L_j = #triangles whose bounding box starts below the plane against R_j = #triangles
// whose bounding box ends above it (|L_j − R_j| smallest; ties: nearest the middle, then the
// lower). The children's lists are then exact: a triangle of the parent goes into a child when it
// overlaps the child's enlarged box (SAT, tri_box.h; a triangle whose bounding box lies on one side
// of the plane's ±eps band goes to that side without a test, and one whose bounding box lies within
// the voxel's enlarged box on the other two axes, or whose crossing of the plane lies inside that
// box, to both).
//
// Insertion: a triangle is listed in a voxel when it overlaps the voxel's world box enlarged on
// each side by enlarge[k] = max(1e-4 · subSize[k], 4 · 2^-23 · M), M = the largest |coordinate|
// of the region box (kInsertionUlps, grid_common.h). A triangle with two equal vertex positions
// is listed nowhere: no watertight test ever reports it (triangle.h). The second term is what keeps the enlargement meaningful with tiny
// sub-voxels far from the origin: the GPU computes voxel faces as lo + float(c)·subSize and exit
// points o + d·t in float, whose rounding is a few ulps of the coordinates' magnitude (about
// 2^-23·M each), independent of the sub-voxel size. (Rays whose origin is much farther from the
// origin than the region add error of order ulp(|o|); the primary and shadow rays of the
// renderer start inside or near the region.)
//
// The build needs no memory per sub-voxel; the per-sub-voxel map (voxelMap) is built only when
// the lattice has at most maxMapSubVoxels sub-voxels (default 2^22, a 16 MiB map) and it fits
// the byte limit, else it is left empty (hasMap() false) and lookups descend the split tree
// (lookupTree, always available).
//
// Bounded builds: the build makes at most adaptiveBudgets(N).voxels = min(maxVoxels, 8·N +
// 2^16) voxels and holds at most adaptiveBudgets(N).refs = 32·N + 2^20 references in the lists
// of unsplit voxels (N = the scene's triangles); a split that would pass either is not made,
// and splitting stops there (stats.budgetLimited). Real meshes stay far below both (Sponza 1.9
// voxels and 6.7 references a triangle, random triangles packed into a cube 5.6 and 31): they
// bind where splits cannot separate triangles, which is what a lattice finer than the float
// spacing did far from the origin (every enlarged child box covered nearly its whole parent,
// so lists were copied down to single sub-voxels: past 20 GB for 70k triangles). The build
// accounts the bytes it holds (stats.peakBuildBytes; per triangle its box, class and lists, per
// voxel two split nodes and the output voxel and tree nodes, per reference its list and output
// entry, plus map, occupancy bits and the expansion's 20-byte neighbour records), which stays
// under adaptiveBuildByteBound(N): about 2.2 KB a triangle + 22 MiB + the map and bits at the
// budgets, measured 0.35-0.75 KB a triangle on the shared assets. With maxBuildBytes set, a
// build that would pass it throws gt::Error naming the limit and what it was building; the
// optional map and occupancy bits are left out instead where they alone would not fit.
//
// Determinism and threads: without a budget binding, every voxel whose triangles with area
// number more than K (more than one sub-voxel, depth below maxTreeDepth) is split, and a split
// depends only on the voxel's own box and list, so the tree does not depend on the order of
// splits; the build runs it depth first on a pool of threads. If a budget would be passed, the
// tree is instead S(W) for the smallest weight W whose tree fits the budgets, where S(W) splits
// every voxel that weighs at least W and would be split without a budget (so the heaviest
// voxels are split first). S(W) only grows as W falls, so the build finds W by search, each
// trial extending the last tree that fitted, on the threads; then voxels of weight W − 1 are
// split one at a time in depth-first leaf order until the next split would pass a budget. (The
// depth-first attempt may be given up early on a forecast, budgetForecast; only time changes.)
// Voxel indices follow the depth-first (left first) leaf order of the tree, so voxels, refs,
// tree and map are independent of the thread count.
//
// GPU traversal (mirrored by walkAdaptiveGrid below and shaders/dda_adaptive.glsl):
//   1. Clip the ray to the region box; entry lattice coordinate = floor((p - lo) / subSize)
//      of the entry point, clamped into the lattice; voxel = lookup(coordinate).
//   2. In voxel V (lattice box [vlo, vhi): its walk box, which is its own box unless the build
//      expanded it, see expandLayers): per axis the exit distance is
//      tx = (lo + (d > 0 ? vhi : vlo) · subSize − o) / d (+inf where d == ±0).
//      tExit = min; exit axis a = the minimum, ties to the higher axis (z, then y, then x).
//   3. Test V's triangles; a hit with t <= tExit ends the walk.
//   4. Next lattice coordinate: on axis a, d > 0 ? vhi[a] : vlo[a] − 1 (outside the lattice:
//      done). On the other axes b: floor((o[b] + tExit·d[b] − lo[b]) / subSize[b]) clamped
//      into [vlo[b], vhi[b] − 1] — the exit point lies on V's face, so the neighbour found is
//      one that shares that face point; no epsilon nudging — and never behind the current
//      coordinate c (d[b] > 0: max with c[b], else min): rounding where the ray passes an edge
//      could otherwise step back, and expanded walk boxes overlap, so a walk could bounce
//      between two of them there (measured: 11 of 2 M hagrid-camera rays on the bunny with
//      NVIDIA's fused arithmetic, before this rule).
//   5. voxel = lookup(next coordinate); repeat. At most Lx + Ly + Lz + 3 voxels are visited.
// lookup() is either the per-sub-voxel index map (where built) or a descent of the split tree
// (at most stats.treeDepth + 1 nodes).
//
// Exact float arithmetic (what walkAdaptiveGrid computes, as walkUniformGrid does; all float):
//   invD = 1 / d,  invSub = vec3(lattice) / (box.hi − box.lo),  subSize = (box.hi − box.lo) / vec3(lattice)
//   clip:   per axis with d != 0: t0 = (box.lo − o)·invD, t1 = (box.hi − o)·invD,
//           tEnter = max(tMin, min(t0, t1)), tLeave = min(tMax, max(t0, t1)); an axis with
//           d == ±0 only rejects o outside [box.lo, box.hi]; no walk unless tEnter <= tLeave.
//   entry:  p = o + d·tEnter, c = clamp(int(floor((p − box.lo)·invSub)), 0, lattice − 1)
//   exit:   tx = (box.lo + float(d > 0 ? vhi : vlo)·subSize − o)·invD (+inf where d == ±0),
//           axis a = (tx < ty) ? ((tx < tz) ? 0 : 2) : ((ty < tz) ? 1 : 2)
//   step:   visit(V, tExit); stop if it returns true, or if tExit >= tLeave (segment end, so
//           tMax works as in the uniform walk); q = o + d·tExit, other axes
//           f = clamp(int(floor((q[b] − box.lo[b])·invSub[b])), vlo[b], vhi[b] − 1),
//           c[b] = d[b] > 0 ? max(f, c[b]) : min(f, c[b]).
//
// The region box is the uniform grid's (the scene bounds padded by the same rule), so both
// grids cover the same box.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "accel/grid_common.h"
#include "accel/uniform_grid_dda.h"
#include "scene/scene.h"
#include "shared/layout.h"
#include "util/bounds.h"

namespace gt {

struct AdaptiveBuildOptions {
    uint32_t maxPerVoxel = 6;          // K
    // Refinement below K (0 = off): a voxel holding 2..K triangles is split too where the split
    // lowers its surface-area cost, i.e. refineStepCost + (A_L·n_L + A_R·n_R) / A < n (A: box
    // surface areas, n: triangle counts, the step priced in triangle tests). Splits that only
    // repeat the same triangles in both halves never pass, so dense knots do not explode.
    double refineStepCost = 0.0;
    // Lattice (see adaptiveLatticeResolution): at least the uniform-grid heuristic for
    // latticeLambda · N sub-voxels, and fine enough that subVoxelsPerTriangle sub-voxels span a
    // triangle of the triangleSizeQuantile-quantile size (0.5: a sub-voxel spans two); at most
    // maxLatticePerAxis per axis.
    double latticeLambda = 8.0;
    double subVoxelsPerTriangle = 0.5;
    double triangleSizeQuantile = 0.1;
    uint32_t maxLatticePerAxis = 1u << 16;  // clamped to 2^16 (the tree's planes and float voxel faces)
    uint64_t maxMapSubVoxels = 1u << 22;    // build voxelMap (4 bytes a sub-voxel) only up to this many
    uint32_t maxVoxels = 1u << 22;     // budget: stop splitting beyond this many voxels (and 8·N + 2^16)
    uint32_t maxTreeDepth = 63;        // voxels at this depth are not split: a descent reads <= 64 nodes (at most 63)
    // The first (unlimited) attempt is given up once its finished voxels, holding a share s >=
    // 1/32 of the root's list, extrapolate to more than 1 + (F − 1)/(32 s) times the voxel or
    // reference budget, F this value (0 = never: it runs into the budget). Only the build time
    // depends on it.
    double budgetForecast = 1.25;
    // Voxel expansion (hagrid's cell expansion, Perard-Gayot et al. 2017), 0 = off: up to this many
    // rounds, each growing every voxel's walk box by one lattice layer on each of its six faces
    // where every voxel meeting that layer lists only triangles the voxel lists too (empty
    // voxels: only empty neighbours). A walk then crosses the whole walk box in one step: a
    // triangle hit inside it lies in a voxel there, whose triangles the voxel tests, so the first
    // hit within the walk box is still the nearest.
    uint32_t expandLayers = 16;
    // Voxel merging before the expansion (hagrid's merge), 0 = off: neighbouring voxels whose
    // shared face is a whole face of both are merged into one (the union of their boxes and
    // lists) where the surface-area cost A·(n + mergeStepCost) of the merged voxel is at most the
    // sum of the two (the step priced in triangle tests); see VoxelMerger in adaptive_grid.cpp.
    // Fewer, larger voxels: fewer steps a ray, maybe more triangles tested; the same hits.
    double mergeStepCost = 0.0;
    // Insertion enlargement (see "Insertion" above): enlarge[k] = max(cellEnlargement · subSize[k],
    // enlargementUlps · 2^-23 · M). Both 0 = the exact voxel boxes (measured by `gridtrace accuracy`).
    double cellEnlargement = 1e-4;
    double enlargementUlps = 4.0;
    unsigned threads = 0;              // 0 = hardware concurrency
    // Absolute limit on the memory the build holds, in bytes (0 = none: the caller decides, e.g.
    // defaultBuildByteLimit() in util/memory.h or --max-build-mb); passing it throws gt::Error.
    uint64_t maxBuildBytes = 0;
};

// The merge step cost benchmarks compare against no merging: a step priced as one triangle test.
inline constexpr double kMergeStepCost = 1.0;

// Largest lattice resolution per axis the build accepts.
constexpr uint32_t kAdaptiveMaxLatticePerAxis = 1u << 16;

struct AdaptiveStats {
    glm::uvec3 lattice{0};
    uint32_t voxels = 0;
    uint32_t treeNodes = 0;
    uint32_t treeDepth = 0;            // deepest leaf (root = 0): a tree lookup reads treeDepth + 1 nodes
    uint32_t minPerVoxel = 0, maxPerVoxel = 0;
    double meanPerVoxel = 0;           // over all voxels
    double meanPerNonEmptyVoxel = 0;
    double emptyFraction = 0;          // of voxels
    double refsPerTriangle = 0;
    std::vector<uint32_t> histogram;   // voxels by triangle count: [0], [1], [2-3], [4-7], [8-15], ... powers of two
    uint64_t bytesVoxels = 0, bytesRefs = 0, bytesMap = 0, bytesTree = 0;  // bytesMap = 0: no map
    double expandedVoxels = 0;         // fraction of voxels whose walk box grew (expandLayers)
    double walkVolumeRatio = 1;        // mean walk-box volume / voxel volume
    uint32_t mergedVoxels = 0;         // voxels removed by merging (mergeStepCost); tree leaves = voxels + this
    bool precisionCapped = false;      // the lattice was reduced: sub-voxels >= kMinCellUlps float ulps wide
    bool budgetLimited = false;        // the voxel or reference budget stopped splitting (adaptiveBudgets)
    uint64_t peakBuildBytes = 0;       // the most the build held at once, by its own accounting
    double buildMs = 0;
    std::vector<BuildPhase> phases;    // build phases in order (grid_common.h)
    std::string summary() const;       // multi-line, human readable (includes the histogram)
};

// One voxel: its lattice box [lo, hi), the box the walk uses [walkLo, walkHi) (the voxel's
// box expanded over neighbours whose triangles it lists, see AdaptiveBuildOptions::expandLayers;
// the voxel's own box without expansion) and its range in refs. The GPU layout
// (gpu::AdaptiveVoxel) packs the walk box.
struct AdaptiveVoxel {
    glm::uvec3 lo, hi;
    uint32_t refStart, refCount;
    glm::uvec3 walkLo{0}, walkHi{0};
};

// Split tree node, 8 bytes. Inner: axis 0..2, plane = lattice coordinate of the split (left
// child holds coordinates < plane, right >= plane), left child = index + 1, right child =
// `right`. Leaf: axis = 3, `right` = voxel index (after merging, mergeStepCost, several leaves
// may name one voxel, whose box holds theirs).
struct AdaptiveNode {
    uint32_t axisPlane;  // bits 0-1 axis (3 = leaf), bits 2-31 plane
    uint32_t right;      // inner: right child index; leaf: voxel index
};

struct AdaptiveGrid {
    Bounds box;                 // region box (padded like the uniform grid's)
    glm::uvec3 lattice{1};      // sub-voxels per axis (each <= 2^16)
    glm::vec3 subSize{1};       // box extent / lattice
    glm::dvec3 enlarge{0};      // world enlargement of voxel boxes per side used for insertion
    HugeVector<AdaptiveVoxel> voxels;
    HugeVector<uint32_t> refs;           // triangle indices, sorted ascending within a voxel
    HugeVector<uint32_t> voxelMap;       // per sub-voxel: voxel index (x fastest); empty for large lattices
    HugeVector<AdaptiveNode> tree;       // depth-first, root = 0
    AdaptiveStats stats;

    bool hasMap() const { return !voxelMap.empty(); }
    uint64_t latticeCount() const { return uint64_t(lattice.x) * lattice.y * lattice.z; }
    // Map index and lookup: only where hasMap().
    uint32_t latticeIndex(glm::uvec3 c) const { return c.x + lattice.x * (c.y + lattice.y * c.z); }
    uint32_t lookupMap(glm::uvec3 c) const { return voxelMap[latticeIndex(c)]; }
    uint32_t lookupTree(glm::uvec3 c) const;      // descent of the split tree
    uint32_t lookup(glm::uvec3 c) const { return hasMap() ? lookupMap(c) : lookupTree(c); }
    Boundsd voxelBounds(uint32_t v) const;        // world box in double
};

// The lattice the build lays over the scene (rule in the header comment, then the precision
// cap; *precisionCapped, where given, says whether the cap bound).
glm::uvec3 adaptiveLatticeResolution(const Scene& scene, const AdaptiveBuildOptions& options = {},
                                     bool* precisionCapped = nullptr);

// Bounded builds: the most voxels and references the build makes for a scene of `triangles`
// (header comment), and the most bytes it then holds at once by its own accounting
// (stats.peakBuildBytes never exceeds it).
inline constexpr uint64_t kAdaptiveVoxelsPerTriangle = 8, kAdaptiveVoxelFloor = uint64_t(1) << 16;
inline constexpr uint64_t kAdaptiveRefsPerTriangle = 32, kAdaptiveRefFloor = uint64_t(1) << 20;
struct AdaptiveBudgets {
    uint64_t voxels = 0, refs = 0;
};
AdaptiveBudgets adaptiveBudgets(size_t triangles, const AdaptiveBuildOptions& options = {});
uint64_t adaptiveBuildByteBound(size_t triangles, const AdaptiveBuildOptions& options = {});

AdaptiveGrid buildAdaptiveGrid(const Scene& scene, const AdaptiveBuildOptions& options = {});

// Walks voxels along the ray per the rules above: visit(voxel, tExit) for each, until it returns
// true or the ray leaves. Returns voxels visited.
uint32_t walkAdaptiveGrid(const AdaptiveGrid& grid, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax,
                          const std::function<bool(uint32_t voxel, float tExit)>& visit);

inline uint32_t adaptiveGridStepBound(const AdaptiveGrid& g) { return g.lattice.x + g.lattice.y + g.lattice.z + 3; }

// Nearest hit (or any hit) through the adaptive grid, as traceUniformCpu does for the uniform
// grid: the triangles of each voxel walked are tested with intersectTriangle (triangle.h), and the walk
// stops at the first voxel whose exit distance is not below the best hit. cellsVisited counts
// voxels.
CpuHit traceAdaptiveCpu(const Scene& scene, const AdaptiveGrid& grid, const glm::vec3& o, const glm::vec3& d,
                        float tMin = 0.0f, float tMax = std::numeric_limits<float>::infinity(), bool anyHit = false,
                        uint32_t skipPrim = 0xFFFFFFFFu);

}  // namespace gt
