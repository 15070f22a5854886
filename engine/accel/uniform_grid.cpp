#include "accel/uniform_grid.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>

#include "accel/grid_common.h"
#include "accel/tri_box.h"
#include "accel/triangle.h"
#include "util/error.h"

namespace gt {

namespace {

constexpr uint64_t kMaxCells = uint64_t(1) << 31;
constexpr uint64_t kMaxRefs = 0xFFFFFFFFull;



// Post-increment of a per-cell counter; atomic only when several threads share the array.
inline uint32_t fetchAdd(uint32_t& x, bool concurrent) {
    if (concurrent) return std::atomic_ref<uint32_t>(x).fetch_add(1, std::memory_order_relaxed);
    return x++;
}



// Cells of one axis whose enlarged extent [lo - eps, hi + eps] overlaps [a, b], using the same
// double formula as cellBounds(); clamped to the grid.
void cellRange(double origin, double size, double eps, uint32_t res, double a, double b, uint32_t& first,
               uint32_t& last) {
    auto cellLo = [&](int64_t i) { return origin + double(i) * size - eps; };
    auto cellHi = [&](int64_t i) { return origin + double(i + 1) * size + eps; };
    const int64_t maxI = int64_t(res) - 1;
    // Initial guesses from the division, then fixed up against the exact comparisons.
    int64_t i0 = std::clamp<int64_t>(int64_t(std::floor((a - origin) / size)), 0, maxI);
    int64_t i1 = std::clamp<int64_t>(int64_t(std::floor((b - origin) / size)), 0, maxI);
    while (i0 > 0 && cellHi(i0 - 1) >= a) --i0;
    while (i0 < maxI && cellHi(i0) < a) ++i0;
    while (i1 < maxI && cellLo(i1 + 1) <= b) ++i1;
    while (i1 > 0 && cellLo(i1) > b) --i1;
    first = uint32_t(i0);
    last = uint32_t(std::max(i0, i1));
}

// Calls visit(cellIndex) for every cell triangle `tri` goes into.
template <typename Visit>
void forEachCell(const UniformGrid& g, const Scene& scene, uint32_t tri, bool exact, Visit&& visit) {
    const glm::uvec3 t = scene.triangles[tri];
    const glm::dvec3 a(scene.vertices[t.x]), b(scene.vertices[t.y]), c(scene.vertices[t.z]);
    const glm::dvec3 tmin = glm::min(a, glm::min(b, c));
    const glm::dvec3 tmax = glm::max(a, glm::max(b, c));
    const glm::dvec3 origin(g.box.lo), size(g.cellSize);

    // Candidate cells: those whose (enlarged) box overlaps the triangle's bounding box.
    glm::uvec3 c0, c1;
    for (int k = 0; k < 3; ++k) cellRange(origin[k], size[k], g.enlarge[k], g.res[k], tmin[k], tmax[k], c0[k], c1[k]);

    // A triangle whose candidates are a single cell lies inside that (enlarged) cell: the
    // candidates cover its bounding box, so the SAT test would only confirm it.
    if (c0 == c1) exact = false;

    const glm::dvec3 half = 0.5 * size + g.enlarge;
    for (uint32_t z = c0.z; z <= c1.z; ++z)
        for (uint32_t y = c0.y; y <= c1.y; ++y)
            for (uint32_t x = c0.x; x <= c1.x; ++x) {
                if (exact) {
                    const Boundsd cb = g.cellBounds({x, y, z});
                    if (!triangleOverlapsBox(cb.center(), half, a, b, c)) continue;
                }
                visit(g.cellIndex({x, y, z}));
            }
}

}  // namespace

Boundsd UniformGrid::cellBounds(glm::uvec3 c) const {
    Boundsd b;
    const glm::dvec3 origin(box.lo), size(cellSize), ci(c);
    b.lo = origin + ci * size;
    b.hi = origin + (ci + 1.0) * size;
    return b;
}

glm::uvec3 gridResolution(const Bounds& box, size_t triangles, double lambda, uint32_t maxPerAxis) {
    const uint32_t cap = std::max<uint32_t>(1, maxPerAxis);
    if (triangles == 0 || box.empty() || !(lambda > 0.0)) return glm::uvec3(1);
    const glm::dvec3 e(box.extent());
    const double target = lambda * double(triangles);

    // Axes of zero extent get one cell; the others share the target cell count, cell edge
    // 1/k with k = (target / V)^(1/d) over the d active axes. An axis that would round to zero
    // cells is also set to one cell and the rest redistributed (this only differs from the
    // plain cbrt formula where that formula would clamp an axis up to one cell).
    bool active[3];
    for (int k = 0; k < 3; ++k) active[k] = e[k] > 0.0;
    double scale = 0.0;
    for (int iter = 0; iter < 3; ++iter) {
        int d = 0;
        double logV = 0.0;
        for (int k = 0; k < 3; ++k)
            if (active[k]) {
                ++d;
                logV += std::log(e[k]);
            }
        if (d == 0) return glm::uvec3(1);
        scale = std::exp((std::log(target) - logV) / d);  // in logs: no overflow for odd boxes
        bool changed = false;
        for (int k = 0; k < 3; ++k)
            if (active[k] && e[k] * scale < 0.5) {
                active[k] = false;
                changed = true;
            }
        if (!changed) break;
    }
    glm::uvec3 res(1);
    for (int k = 0; k < 3; ++k) {
        if (!active[k]) continue;
        const double n = std::round(e[k] * scale);
        res[k] = uint32_t(std::clamp(n, 1.0, double(cap)));
    }
    return res;
}

namespace {

// Step 1: the grid box (from the unpadded scene bounds, so flat axes get one cell), the
// resolution for lambda·N cells (N: triangles with area; zero-area ones, which real files hold
// by the ten thousand, are listed where they overlap but do not make the grid finer), capped
// for precision, and the insertion enlargement.
void layGrid(UniformGrid& g, const Scene& scene, const GridBuildOptions& options) {
    const Bounds sceneBox = scene.localBounds();
    if (!sceneBox.empty() && !(allFinite(sceneBox.lo) && allFinite(sceneBox.hi)))
        throw Error("grid build: scene has non-finite vertex coordinates");
    size_t withArea = 0;
    for (const glm::uvec3& t : scene.triangles)
        withArea += !hasZeroArea(scene.vertices[t.x], scene.vertices[t.y], scene.vertices[t.z]);
    g.box = gridRegionBox(sceneBox);
    g.res = capResolutionForPrecision(gridResolution(sceneBox, withArea, options.lambda, options.maxResPerAxis), g.box,
                                      g.stats.precisionCapped);
    g.cellSize = (g.box.hi - g.box.lo) / glm::vec3(g.res);
    const double magnitude = coordinateMagnitude(g.box);
    for (int k = 0; k < 3; ++k)
        g.enlarge[k] = std::max(options.cellEnlargement * double(g.cellSize[k]), floatUlps(magnitude, options.enlargementUlps));
    if (g.cellCount() > kMaxCells)
        throw Error("grid build: " + std::to_string(g.cellCount()) + " cells exceed the limit of 2^31");
}

// What pass 1 finds: each thread's cells, triangle after triangle, with the count per triangle.
struct FoundCells {
    std::vector<std::vector<uint32_t>> perThread;
    std::vector<uint32_t> perTriangle;
    HugeVector<uint32_t> counts;  // references per cell
    uint64_t refs = 0;
};

// Step 2 (pass 1): each triangle's cells, found once (the SAT tests are the expensive part) and
// kept per thread for pass 3, counted per cell with atomic counters. The memory held meanwhile
// (fixedBytes, the lists' capacity and, later, the reference array) is checked against the
// limit as it grows; a thread that sees it passed stops them all.
void findCells(FoundCells& f, const UniformGrid& g, const Scene& scene, const GridBuildOptions& options,
               unsigned threads, uint64_t fixedBytes, uint64_t& peakBytes) {
    const size_t numTris = scene.triangleCount();
    const uint64_t limit = options.maxBuildBytes;
    const bool concurrent = std::min<size_t>(threads, numTris) > 1;  // else plain increments
    f.counts.assign(g.cellCount(), 0);
    f.perTriangle.assign(numTris, 0);
    f.perThread.resize(threads);
    std::atomic<uint64_t> listBytes{0}, refsFound{0};
    std::atomic<bool> overLimit{false};
    parallelRanges(numTris, threads, [&](unsigned t, size_t begin, size_t end) {
        std::vector<uint32_t>& list = f.perThread[t];
        for (size_t i = begin; i < end && !overLimit.load(std::memory_order_relaxed); ++i) {
            const glm::uvec3 tri = scene.triangles[i];
            if (hasRepeatedVertex(scene.vertices[tri.x], scene.vertices[tri.y], scene.vertices[tri.z])) continue;
            const size_t before = list.size(), capacity = list.capacity();
            forEachCell(g, scene, uint32_t(i), options.exactInsertion, [&](uint32_t cell) {
                fetchAdd(f.counts[cell], concurrent);
                list.push_back(cell);
            });
            const uint64_t added = list.size() - before, grown = 4 * uint64_t(list.capacity() - capacity);
            f.perTriangle[i] = uint32_t(added);
            if (limit != 0) {
                const uint64_t found = refsFound.fetch_add(added, std::memory_order_relaxed) + added;
                const uint64_t held = listBytes.fetch_add(grown, std::memory_order_relaxed) + grown;
                if (overBuildLimit(fixedBytes + held + 4 * found, limit)) overLimit.store(true);
            }
        }
    });
    uint64_t listCapacity = 0;
    for (const std::vector<uint32_t>& list : f.perThread) {
        f.refs += list.size();
        listCapacity += list.capacity();
    }
    peakBytes = fixedBytes + 4 * listCapacity + 4 * f.refs;
    if (overLimit.load() || overBuildLimit(peakBytes, limit))
        throwBuildLimit("uniform grid build", limit,
                        std::string(overLimit.load() ? "more than " : "") + std::to_string(f.refs) + " references in " +
                            std::to_string(g.cellCount()) + " cells");
    if (f.refs > kMaxRefs) throw Error("grid build: " + std::to_string(f.refs) + " references exceed 2^32-1");
}

// Step 3 (pass 2): exclusive prefix sum of the counts into cellStart (numCells + 1 entries).
void prefixSum(UniformGrid& g, const HugeVector<uint32_t>& counts) {
    const uint64_t numCells = g.cellCount();
    g.cellStart.resize(numCells + 1);
    uint64_t running = 0;
    for (uint64_t c = 0; c < numCells; ++c) {
        g.cellStart[c] = uint32_t(running);
        running += counts[c];
    }
    g.cellStart[numCells] = uint32_t(running);
}

// Step 4 (pass 3): triangle indices written through per-cell atomic cursors (reusing the
// counts), replaying the cell lists of pass 1 (the same split of triangles over threads).
void insertRefs(UniformGrid& g, FoundCells& f, unsigned threads) {
    const size_t numTris = f.perTriangle.size();
    const bool concurrent = std::min<size_t>(threads, numTris) > 1;
    for (uint64_t c = 0; c < g.cellCount(); ++c) f.counts[c] = g.cellStart[c];
    g.refs.resize(f.refs);
    parallelRanges(numTris, threads, [&](unsigned t, size_t begin, size_t end) {
        const std::vector<uint32_t>& list = f.perThread[t];
        size_t k = 0;
        for (size_t i = begin; i < end; ++i)
            for (uint32_t n = 0; n < f.perTriangle[i]; ++n) {
                const uint32_t cell = list[k++];
                g.refs[fetchAdd(f.counts[cell], concurrent)] = uint32_t(i);
            }
        std::vector<uint32_t>().swap(f.perThread[t]);  // free early
    });
    f = FoundCells{};
}

// Step 6: statistics.
void fillStats(UniformGrid& g, size_t numTris) {
    GridStats& s = g.stats;
    const uint64_t numCells = g.cellCount();
    uint64_t nonEmpty = 0;
    uint32_t maxPerCell = 0;
    for (uint64_t c = 0; c < numCells; ++c) {
        const uint32_t n = g.cellStart[c + 1] - g.cellStart[c];
        maxPerCell = std::max(maxPerCell, n);
        nonEmpty += n != 0;
    }
    const double refs = double(g.refs.size());
    s.res = g.res;
    s.cells = numCells;
    s.emptyFraction = double(numCells - nonEmpty) / double(numCells);
    s.refsPerTriangle = numTris ? refs / double(numTris) : 0.0;
    s.maxPerCell = maxPerCell;
    s.meanPerNonEmptyCell = nonEmpty ? refs / double(nonEmpty) : 0.0;
    s.bytes = (g.cellStart.size() + g.refs.size()) * sizeof(uint32_t) + buildOccupancy(g, 0).words.size() * sizeof(uint32_t);
}

}  // namespace

UniformGridEstimate estimateUniformGrid(const Scene& scene, const GridBuildOptions& options, size_t samples) {
    UniformGridEstimate e;
    UniformGrid g;
    layGrid(g, scene, options);
    e.res = g.res;
    e.cells = g.cellCount();
    const size_t n = scene.triangleCount();
    if (n == 0) return e;
    // Every triangle's candidate cells (its bounding box's, no SAT: cheap). Triangles with more
    // than 16 times the mean (the heavy tail: a floor under a million small triangles) are
    // counted exactly; the rest are scaled by the ratio of listed to candidate cells on about
    // `samples` of them spread over the file's order, counted as the build counts them.
    const glm::dvec3 origin(g.box.lo), size(g.cellSize);
    auto candidateCells = [&](size_t i) {
        const glm::uvec3 t = scene.triangles[i];
        if (hasRepeatedVertex(scene.vertices[t.x], scene.vertices[t.y], scene.vertices[t.z])) return 0.0;  // as findCells
        const glm::dvec3 a(scene.vertices[t.x]), b(scene.vertices[t.y]), c(scene.vertices[t.z]);
        const glm::dvec3 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
        double cells = 1;
        for (int k = 0; k < 3; ++k) {
            uint32_t first, last;
            cellRange(origin[k], size[k], g.enlarge[k], g.res[k], lo[k], hi[k], first, last);
            cells *= double(last - first + 1);
        }
        return cells;
    };
    double total = 0;
    for (size_t i = 0; i < n; ++i) total += candidateCells(i);
    const double heavy = 16.0 * total / double(n);
    const size_t stride = std::max<size_t>(1, n / std::max<size_t>(samples, 1));
    double rest = 0, sampledCandidates = 0, sampledListed = 0, exact = 0;
    auto listed = [&](size_t i) {
        double found = 0;
        forEachCell(g, scene, uint32_t(i), options.exactInsertion, [&](uint32_t) { found += 1; });
        return found;
    };
    for (size_t i = 0; i < n; ++i) {
        const double cells = candidateCells(i);
        if (cells > heavy) {
            exact += listed(i);
            continue;
        }
        rest += cells;
        if (i % stride == 0 && cells > 0) {
            sampledCandidates += cells;
            sampledListed += listed(i);
        }
    }
    const double ratio = sampledCandidates > 0 ? sampledListed / sampledCandidates : 1.0;
    e.refs = uint64_t(exact + rest * ratio + 0.5);
    e.refsPerTriangle = double(e.refs) / double(n);
    return e;
}

UniformGrid buildUniformGrid(const Scene& scene, const GridBuildOptions& options) {
    PhaseClock clock;
    const size_t numTris = scene.triangleCount();
    if (numTris > kMaxRefs) throw Error("grid build: too many triangles (" + std::to_string(numTris) + ")");
    const unsigned threads = resolveThreads(options.threads);
    UniformGrid g;

    // 1. Box, resolution, enlargement.
    layGrid(g, scene, options);

    // 2. Memory: counts and cellStart (4 bytes a cell each) and a count per triangle, checked
    //    before any of it is allocated; the references as they are found.
    const uint64_t limit = options.maxBuildBytes;
    const uint64_t fixedBytes = 8 * g.cellCount() + 4 + 4 * uint64_t(numTris);
    if (overBuildLimit(fixedBytes, limit))
        throwBuildLimit("uniform grid build", limit,
                        std::to_string(g.res.x) + " x " + std::to_string(g.res.y) + " x " + std::to_string(g.res.z) +
                            " cells (" + mebibytes(fixedBytes) + ")");
    FoundCells found;
    findCells(found, g, scene, options, threads, fixedBytes, g.stats.peakBuildBytes);
    clock.mark("count");

    // 3. Cell starts.
    prefixSum(g, found.counts);
    clock.mark("prefix sum");

    // 4. References.
    insertRefs(g, found, threads);
    clock.mark("insert");

    // 5. Each cell sorted, so the output does not depend on thread interleaving.
    parallelRanges(g.cellCount(), threads, [&](unsigned, size_t begin, size_t end) {
        for (size_t c = begin; c < end; ++c)
            if (g.cellStart[c + 1] - g.cellStart[c] > 1)
                std::sort(g.refs.begin() + g.cellStart[c], g.refs.begin() + g.cellStart[c + 1]);
    });
    clock.mark("sort");

    // 6. Statistics.
    fillStats(g, numTris);
    clock.mark("statistics");
    g.stats.phases = std::move(clock.phases);
    g.stats.buildMs = clock.totalMs();
    return g;
}

std::string GridStats::summary() const {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "grid resolution   %u x %u x %u (%llu cells)\n"
                  "empty cells       %.1f %%\n"
                  "refs per triangle %.3f\n"
                  "max refs per cell %u\n"
                  "mean refs per non-empty cell %.3f\n"
                  "memory            %.3f MiB\n"
                  "build time        %.2f ms\n",
                  res.x, res.y, res.z, (unsigned long long)cells, 100.0 * emptyFraction,
                  refsPerTriangle, maxPerCell, meanPerNonEmptyCell, double(bytes) / (1024.0 * 1024.0),
                  buildMs);
    std::string out = buf;
    if (precisionCapped)
        out += "precision cap     resolution reduced: cells no narrower than " + std::to_string(int(kMinCellUlps)) +
               " float ulps of the largest coordinate\n";
    return out;
}

void addEmptyRadii(Occupancy& occ) {
    const glm::ivec3 n(occ.blocks);
    const size_t total = size_t(n.x) * n.y * n.z;
    std::vector<uint8_t> r(total, 255);
    std::vector<uint32_t> queue;
    queue.reserve(total);
    for (size_t i = 0; i < total; ++i)
        if (gpu::occupancyBit(occ.words[gpu::occupancyWord(uint32_t(i))], uint32_t(i))) {
            r[i] = 0;
            queue.push_back(uint32_t(i));
        }
    // Multi-source breadth-first search: one step to any of the 26 neighbours changes each
    // coordinate by at most one, so the step count is the Chebyshev distance. Radii stop at 255
    // (a block left at 255 is at least that far from any occupied one, so 255 is still safe).
    for (size_t head = 0; head < queue.size(); ++head) {
        const uint32_t i = queue[head];
        if (r[i] >= 254) continue;
        const glm::ivec3 c(int(i % uint32_t(n.x)), int((i / uint32_t(n.x)) % uint32_t(n.y)),
                           int(i / (uint32_t(n.x) * uint32_t(n.y))));
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const glm::ivec3 q = c + glm::ivec3(dx, dy, dz);
                    if (glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, n))) continue;
                    const size_t j = size_t(q.x) + size_t(n.x) * (size_t(q.y) + size_t(n.y) * q.z);
                    if (r[j] != 255) continue;  // occupied (0) or reached already
                    r[j] = uint8_t(r[i] + 1);
                    queue.push_back(uint32_t(j));
                }
    }
    occ.radii.assign((total + 3) / 4, 0u);
    for (uint32_t i = 0; i < total; ++i) occ.radii[gpu::radiusWord(i)] |= uint32_t(r[i]) << gpu::radiusShift(i);
}

Occupancy buildOccupancy(const UniformGrid& grid, uint32_t maxWords, uint32_t minShift) {
    // Blocks per axis and 32-bit words for a given shift.
    auto blocksFor = [&](uint32_t shift) {
        const uint32_t edge = 1u << shift;
        return (grid.res + glm::uvec3(edge - 1)) / glm::uvec3(edge);
    };
    auto wordsFor = [&](glm::uvec3 b) { return (uint64_t(b.x) * b.y * b.z + 31) / 32; };

    // Smallest shift whose mask fits maxWords (a single block always fits one word).
    Occupancy occ;
    occ.shift = std::min(minShift, 31u);
    if (maxWords != 0)
        while (wordsFor(blocksFor(occ.shift)) > maxWords && occ.shift < 31) ++occ.shift;
    occ.blocks = blocksFor(occ.shift);
    occ.words.assign(wordsFor(occ.blocks), 0u);

    // One bit per block with at least one non-empty cell.
    const bool haveCells = grid.cellStart.size() == grid.cellCount() + 1;
    if (!haveCells) return occ;
    for (uint32_t z = 0; z < grid.res.z; ++z)
        for (uint32_t y = 0; y < grid.res.y; ++y)
            for (uint32_t x = 0; x < grid.res.x; ++x) {
                const uint32_t c = grid.cellIndex({x, y, z});
                if (grid.cellStart[c + 1] == grid.cellStart[c]) continue;
                const uint32_t bit = occ.index(glm::uvec3(x, y, z) >> occ.shift);
                occ.words[gpu::occupancyWord(bit)] |= 1u << gpu::occupancyShift(bit);
            }
    return occ;
}

}  // namespace gt
