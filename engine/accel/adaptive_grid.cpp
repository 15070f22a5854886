#include "accel/adaptive_grid.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <queue>
#include <thread>

#include "accel/grid_common.h"
#include "accel/tri_box.h"
#include "accel/triangle.h"
#include "accel/uniform_grid.h"
#include "util/error.h"

namespace gt {

// Node layout is uploaded as it is (2 words); voxels are packed to gpu::AdaptiveVoxel by the
// renderer.
static_assert(sizeof(AdaptiveVoxel) == 56);
static_assert(sizeof(AdaptiveNode) == 8);

namespace {

constexpr uint32_t kLeafAxis = 3;
constexpr uint32_t kAdaptiveMaxTreeDepth = 63;  // the options' maxTreeDepth is clamped to it
// Voxel expansion keeps occupancy bits of the lattice where they take at most this many bytes a
// triangle (or kExpandBitsMinBytes): 16 sub-voxels a triangle and more, twice the lattice's floor.
constexpr uint64_t kExpandBitsBytesPerTriangle = 32;
constexpr uint64_t kExpandBitsMinBytes = uint64_t(16) << 20;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Insertion enlargement: relative to the sub-voxel, and in float ulps of the region's largest
// coordinate magnitude (header comment).
constexpr double kSubVoxelEpsilon = 1e-4;
constexpr double kUlpsOfMagnitude = 4.0;

// Candidate split planes per voxel (63 = the middle plane is one of them).
constexpr uint32_t kSplitCandidates = 63;




// A voxel while the build runs: its lattice box, its triangle list (ascending) and, once split,
// its plane and children. Lists of split voxels are released.
struct BuildNode {
    glm::uvec3 lo, hi;
    std::vector<uint32_t> tris;
    uint32_t count = 0;  // tris.size(), kept after the list moves to the output
    uint32_t id = 0;     // creation order (the priority queue's tie rule)
    uint32_t depth = 0;  // root = 0
    uint32_t axis = kLeafAxis, plane = 0;
    bool final = false;  // a refinement split was tried and rejected: stays a leaf
    BuildNode* left = nullptr;
    BuildNode* right = nullptr;
};

// Scratch space of one thread.
struct SplitScratch {
    std::vector<double> planeX;
    std::vector<uint32_t> planes, loHist, hiHist;
};

// Split axis and plane choice and the children's lists (header comment).
class Splitter {
public:
    Splitter(const Scene& scene, const AdaptiveGrid& g, uint32_t maxPerVoxel, uint32_t maxDepth, double refineStepCost)
        : scene_(scene), origin_(g.box.lo), sub_(g.subSize), eps_(g.enlarge), k_(maxPerVoxel), maxDepth_(maxDepth),
          refine_(refineStepCost) {
        const size_t n = scene.triangleCount();
        blo_.resize(n);
        bhi_.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const glm::uvec3 t = scene.triangles[i];
            const glm::vec3 a = scene.vertices[t.x], b = scene.vertices[t.y], c = scene.vertices[t.z];
            blo_[i] = glm::min(a, glm::min(b, c));
            bhi_[i] = glm::max(a, glm::max(b, c));
        }
    }

    double coord(int k, uint32_t c) const { return origin_[k] + double(c) * sub_[k]; }

    // Longest axis in world units among those more than one sub-voxel wide (ties: the lower);
    // -1 for a single sub-voxel.
    int splitAxis(const glm::uvec3& lo, const glm::uvec3& hi) const {
        int axis = -1;
        double best = -1.0;
        for (int k = 0; k < 3; ++k) {
            if (hi[k] - lo[k] < 2) continue;
            const double w = double(hi[k] - lo[k]) * sub_[k];
            if (w > best) {
                best = w;
                axis = k;
            }
        }
        return axis;
    }

    // Smallest count the build still splits: K + 1, or 2 with refinement.
    uint32_t splitFloor() const { return refine_ > 0.0 ? std::min(2u, k_ + 1u) : k_ + 1u; }

    bool wantsSplit(const BuildNode& n) const {
        return n.count >= splitFloor() && !n.final && n.depth < maxDepth_ && splitAxis(n.lo, n.hi) >= 0;
    }

    // Splits n (which wantsSplit) into l and r: boxes, lists, counts; sets n's axis and plane.
    // A refinement split (n holds <= K) that does not lower the surface-area cost is undone:
    // n stays a leaf (final) with its list, and false is returned.
    bool split(BuildNode& n, BuildNode& l, BuildNode& r, SplitScratch& s) const {
        const int axis = splitAxis(n.lo, n.hi);
        const uint32_t plane = choosePlane(n, axis, s);
        n.axis = uint32_t(axis);
        n.plane = plane;
        l.lo = n.lo;
        l.hi = n.hi;
        l.hi[axis] = plane;
        r.lo = n.lo;
        r.lo[axis] = plane;
        r.hi = n.hi;
        l.depth = r.depth = n.depth + 1;

        // Enlarged child boxes for the SAT, and the plane's ±eps band.
        const double xp = coord(axis, plane), e = eps_[axis];
        const double bandLo = xp - e, bandHi = xp + e;
        glm::dvec3 lc, lh, rc, rh;
        boxOf(l.lo, l.hi, lc, lh);
        boxOf(r.lo, r.hi, rc, rh);
        l.tris.clear();
        r.tris.clear();
        for (uint32_t t : n.tris) {
            const double tlo = blo_[t][axis], thi = bhi_[t][axis];
            // t overlaps n's enlarged box; wholly on one side of the band's far edge, it overlaps
            // that child's enlarged box (n's box restricted there), no test needed.
            bool inL, inR;
            if (thi <= bandHi) inL = true;
            else if (tlo > bandHi) inL = false;
            else inL = overlaps(t, lc, lh);
            if (tlo >= bandLo) inR = true;
            else if (thi < bandLo) inR = false;
            else inR = overlaps(t, rc, rh);
            if (inL) l.tris.push_back(t);
            if (inR) r.tris.push_back(t);
        }
        l.count = uint32_t(l.tris.size());
        r.count = uint32_t(r.tris.size());
        if (n.count <= k_ && !lowersCost(n, l, r)) {
            n.axis = kLeafAxis;
            n.plane = 0;
            n.final = true;
            return false;
        }
        std::vector<uint32_t>().swap(n.tris);
        return true;
    }

private:
    double area(const glm::uvec3& lo, const glm::uvec3& hi) const {
        const double x = double(hi.x - lo.x) * sub_.x, y = double(hi.y - lo.y) * sub_.y, z = double(hi.z - lo.z) * sub_.z;
        return x * y + y * z + z * x;
    }

    bool lowersCost(const BuildNode& n, const BuildNode& l, const BuildNode& r) const {
        const double a = area(n.lo, n.hi);
        if (!(a > 0.0)) return false;
        return refine_ + (area(l.lo, l.hi) * l.count + area(r.lo, r.hi) * r.count) / a < double(n.count);
    }

    void boxOf(const glm::uvec3& lo, const glm::uvec3& hi, glm::dvec3& centre, glm::dvec3& half) const {
        for (int k = 0; k < 3; ++k) {
            const double a = coord(k, lo[k]), b = coord(k, hi[k]);
            centre[k] = 0.5 * (a + b);
            half[k] = 0.5 * (b - a) + eps_[k];
        }
    }

    bool overlaps(uint32_t t, const glm::dvec3& centre, const glm::dvec3& half) const {
        const glm::uvec3 v = scene_.triangles[t];
        return triangleOverlapsBox(centre, half, glm::dvec3(scene_.vertices[v.x]), glm::dvec3(scene_.vertices[v.y]),
                                   glm::dvec3(scene_.vertices[v.z]));
    }

    // The candidate plane that best balances bounding-box counts (header comment).
    uint32_t choosePlane(const BuildNode& n, int axis, SplitScratch& s) const {
        const uint32_t a = n.lo[axis], b = n.hi[axis], width = b - a;
        const uint32_t m = std::min(width - 1, kSplitCandidates);
        s.planes.resize(m);
        s.planeX.resize(m);
        const bool all = width - 1 <= kSplitCandidates;
        for (uint32_t j = 0; j < m; ++j) {
            s.planes[j] = all ? a + 1 + j : a + uint32_t(uint64_t(j + 1) * width / (kSplitCandidates + 1));
            s.planeX[j] = coord(axis, s.planes[j]);
        }
        // loHist[i]: triangles whose box starts above exactly i planes (left of planes >= i);
        // hiHist[i]: triangles whose box ends above exactly i planes (right of planes < i).
        s.loHist.assign(m + 1, 0);
        s.hiHist.assign(m + 1, 0);
        const double* px = s.planeX.data();
        for (uint32_t t : n.tris) {
            const double tlo = blo_[t][axis], thi = bhi_[t][axis];
            ++s.loHist[std::upper_bound(px, px + m, tlo) - px];
            ++s.hiHist[std::lower_bound(px, px + m, thi) - px];
        }
        uint32_t best = s.planes[0];
        uint64_t bestImbalance = ~uint64_t(0), bestDist = ~uint64_t(0);
        uint64_t left = 0, rightEnded = 0;
        const uint64_t total = n.tris.size(), mid2 = uint64_t(a) + b;
        for (uint32_t j = 0; j < m; ++j) {
            left += s.loHist[j];
            rightEnded += s.hiHist[j];
            const uint64_t right = total - rightEnded;
            const uint64_t imbalance = left > right ? left - right : right - left;
            const uint64_t twiceP = 2 * uint64_t(s.planes[j]);
            const uint64_t dist = twiceP > mid2 ? twiceP - mid2 : mid2 - twiceP;  // doubled
            if (imbalance < bestImbalance || (imbalance == bestImbalance && dist < bestDist)) {
                best = s.planes[j];
                bestImbalance = imbalance;
                bestDist = dist;
            }
        }
        return best;
    }

    const Scene& scene_;
    glm::dvec3 origin_, sub_, eps_;
    uint32_t k_, maxDepth_;
    double refine_;
    std::vector<glm::vec3> blo_, bhi_;
};

// Depth-first build of the whole tree on a pool of threads: every voxel that wantsSplit is
// split. Returns false (tree incomplete, to be discarded) if it would exceed maxVoxels.
// Nodes live in per-thread deques (stable addresses); idle threads take work from a shared
// stack that busy threads feed while someone is waiting.
bool buildParallel(const Splitter& sp, BuildNode* root, unsigned threads, uint32_t maxVoxels,
                   std::vector<std::deque<BuildNode>>& store) {
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<BuildNode*> shared{root};
    unsigned active = 0, waiting = 0;
    std::atomic<unsigned> waitingHint{0};
    std::atomic<bool> abort{false};
    std::atomic<uint64_t> splits{0};
    store.assign(threads, {});

    auto worker = [&](unsigned t) {
        SplitScratch scratch;
        std::vector<BuildNode*> local;
        std::deque<BuildNode>& mine = store[t];
        for (;;) {
            {
                std::unique_lock<std::mutex> lock(mutex);
                ++waiting;
                waitingHint.store(waiting, std::memory_order_relaxed);
                cv.wait(lock, [&] { return !shared.empty() || active == 0 || abort.load(); });
                --waiting;
                waitingHint.store(waiting, std::memory_order_relaxed);
                if (shared.empty() || abort.load()) {
                    cv.notify_all();
                    return;
                }
                local.push_back(shared.back());
                shared.pop_back();
                ++active;
            }
            while (!local.empty() && !abort.load(std::memory_order_relaxed)) {
                BuildNode* n = local.back();
                local.pop_back();
                while (sp.wantsSplit(*n)) {
                    if (splits.fetch_add(1, std::memory_order_relaxed) + 2 > maxVoxels) {
                        abort.store(true);
                        break;
                    }
                    mine.emplace_back();
                    BuildNode* l = &mine.back();
                    mine.emplace_back();
                    BuildNode* r = &mine.back();
                    if (!sp.split(*n, *l, *r, scratch)) {  // refinement rejected: n stays a leaf
                        mine.pop_back();
                        mine.pop_back();
                        splits.fetch_sub(1, std::memory_order_relaxed);
                        break;
                    }
                    n->left = l;
                    n->right = r;
                    if (waitingHint.load(std::memory_order_relaxed) != 0) {
                        std::lock_guard<std::mutex> lock(mutex);
                        shared.push_back(r);
                        cv.notify_one();
                    } else {
                        local.push_back(r);
                    }
                    n = l;
                }
            }
            local.clear();
            std::lock_guard<std::mutex> lock(mutex);
            --active;
            if (active == 0 || abort.load()) cv.notify_all();
        }
    };
    if (threads <= 1) {
        worker(0);
    } else {
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker, t);
        for (std::thread& th : pool) th.join();
    }
    return !abort.load();
}

// The sequential rule: a max-priority queue on the triangle count (equal counts: the earlier
// created voxel first); every split adds one voxel, so the budget is checked there.
void buildPriority(const Splitter& sp, BuildNode* root, uint32_t maxVoxels,
                   std::deque<BuildNode>& store) {
    auto key = [](uint32_t count, uint32_t id) { return (uint64_t(count) << 32) | uint32_t(~id); };
    std::vector<BuildNode*> byId{root};
    std::priority_queue<uint64_t> queue;
    queue.push(key(root->count, 0));
    uint32_t numVoxels = 1;
    SplitScratch scratch;
    while (!queue.empty()) {
        BuildNode* n = byId[~uint32_t(queue.top())];
        if (n->count < sp.splitFloor()) break;  // the rest hold fewer: all leaves
        queue.pop();
        if (!sp.wantsSplit(*n)) continue;     // one sub-voxel (or the depth limit): stays a leaf
        if (numVoxels >= maxVoxels) break;    // budget spent: the rest stay leaves
        store.emplace_back();
        BuildNode* l = &store.back();
        store.emplace_back();
        BuildNode* r = &store.back();
        l->id = uint32_t(byId.size());
        r->id = l->id + 1;
        if (!sp.split(*n, *l, *r, scratch)) {  // refinement rejected: n stays a leaf
            store.pop_back();
            store.pop_back();
            continue;
        }
        n->left = l;
        n->right = r;
        byId.push_back(l);
        byId.push_back(r);
        queue.push(key(l->count, l->id));
        queue.push(key(r->count, r->id));
        ++numVoxels;
    }
}

// Histogram bin of a voxel count: [0], [1], [2-3], [4-7], ...
size_t histogramBin(uint32_t n) {
    size_t bin = 0;
    while (n != 0) {
        ++bin;
        n >>= 1;
    }
    return bin;
}

}  // namespace

uint32_t AdaptiveGrid::lookupTree(glm::uvec3 c) const {
    uint32_t n = 0;
    for (;;) {
        const AdaptiveNode node = tree[n];
        const uint32_t axis = node.axisPlane & 3u;
        if (axis == kLeafAxis) return node.right;
        n = c[axis] < (node.axisPlane >> 2) ? n + 1 : node.right;
    }
}

Boundsd AdaptiveGrid::voxelBounds(uint32_t v) const {
    Boundsd b;
    const glm::dvec3 origin(box.lo), size(subSize);
    b.lo = origin + glm::dvec3(voxels[v].lo) * size;
    b.hi = origin + glm::dvec3(voxels[v].hi) * size;
    return b;
}

glm::uvec3 adaptiveLatticeResolution(const Scene& scene, const AdaptiveBuildOptions& options) {
    const uint32_t cap = std::clamp<uint32_t>(options.maxLatticePerAxis, 1, kAdaptiveMaxLatticePerAxis);
    const Bounds sceneBox = scene.localBounds();
    const size_t n = scene.triangleCount();
    glm::uvec3 res = gridResolution(sceneBox, n, options.latticeLambda, cap);
    if (n == 0 || sceneBox.empty() || !(options.subVoxelsPerTriangle > 0.0)) return res;

    // Triangle size quantile (bounding box's largest extent; zero-size triangles ignored).
    std::vector<float> sizes;
    sizes.reserve(n);
    for (const glm::uvec3& t : scene.triangles) {
        const glm::vec3 a = scene.vertices[t.x], b = scene.vertices[t.y], c = scene.vertices[t.z];
        const glm::vec3 e = glm::max(a, glm::max(b, c)) - glm::min(a, glm::min(b, c));
        const float s = std::max({e.x, e.y, e.z});
        if (s > 0.0f) sizes.push_back(s);
    }
    if (sizes.empty()) return res;
    const double q = std::clamp(options.triangleSizeQuantile, 0.0, 1.0);
    const size_t idx = std::min(sizes.size() - 1, size_t(q * double(sizes.size() - 1)));
    std::nth_element(sizes.begin(), sizes.begin() + idx, sizes.end());
    const double h = double(sizes[idx]) / options.subVoxelsPerTriangle;
    const glm::dvec3 ext(sceneBox.extent());
    for (int k = 0; k < 3; ++k) {
        if (!(ext[k] > 0.0)) continue;  // flat axis: one sub-voxel
        const double want = std::ceil(ext[k] / h);
        res[k] = std::max(res[k], uint32_t(std::clamp(want, 1.0, double(cap))));
    }
    return res;
}

namespace {

// Which sub-voxels lie in voxels that list triangles, one bit each, stored twice: in rows along
// x (for layers across y or z) and in rows along y (for layers across x), so that testing a
// layer for any such sub-voxel reads whole 64-bit words along its rows.
class OccupiedBits {
public:
    static uint64_t bytesFor(glm::uvec3 l) {
        return 8 * (uint64_t(words(l.x)) * l.y * l.z + uint64_t(words(l.y)) * l.z * l.x);
    }

    explicit OccupiedBits(const AdaptiveGrid& g) : l_(g.lattice), wx_(words(l_.x)), wy_(words(l_.y)) {
        reserveHuge(alongX_, size_t(wx_) * l_.y * l_.z);
        reserveHuge(alongY_, size_t(wy_) * l_.z * l_.x);
        alongX_.assign(size_t(wx_) * l_.y * l_.z, 0);
        alongY_.assign(size_t(wy_) * l_.z * l_.x, 0);
        for (const AdaptiveVoxel& v : g.voxels) {
            if (v.refCount == 0) continue;
            for (uint32_t z = v.lo.z; z < v.hi.z; ++z) {
                for (uint32_t y = v.lo.y; y < v.hi.y; ++y) set(&alongX_[rowX(y, z)], v.lo.x, v.hi.x);
                for (uint32_t x = v.lo.x; x < v.hi.x; ++x) set(&alongY_[rowY(z, x)], v.lo.y, v.hi.y);
            }
        }
    }

    // Any occupied sub-voxel in the layer [lo, hi) across `axis` (hi[axis] = lo[axis] + 1)?
    bool any(const glm::uvec3& lo, const glm::uvec3& hi, int axis) const {
        if (axis == 0) {
            for (uint32_t z = lo.z; z < hi.z; ++z)
                if (test(&alongY_[rowY(z, lo.x)], lo.y, hi.y)) return true;
        } else if (axis == 1) {
            for (uint32_t z = lo.z; z < hi.z; ++z)
                if (test(&alongX_[rowX(lo.y, z)], lo.x, hi.x)) return true;
        } else {
            for (uint32_t y = lo.y; y < hi.y; ++y)
                if (test(&alongX_[rowX(y, lo.z)], lo.x, hi.x)) return true;
        }
        return false;
    }

private:
    static uint32_t words(uint32_t n) { return (n + 63) / 64; }
    size_t rowX(uint32_t y, uint32_t z) const { return (size_t(z) * l_.y + y) * wx_; }
    size_t rowY(uint32_t z, uint32_t x) const { return (size_t(x) * l_.z + z) * wy_; }
    // Bits [a, b) of a row, a < b.
    static uint64_t mask(uint32_t a, uint32_t b) {  // within one word: 0 <= a < b <= 64
        return (b == 64 ? ~0ull : (1ull << b) - 1) & ~((1ull << a) - 1);
    }
    static void set(uint64_t* row, uint32_t a, uint32_t b) {
        for (uint32_t w = a / 64; w <= (b - 1) / 64; ++w)
            row[w] |= mask(w == a / 64 ? a % 64 : 0, w == (b - 1) / 64 ? (b - 1) % 64 + 1 : 64);
    }
    static bool test(const uint64_t* row, uint32_t a, uint32_t b) {
        for (uint32_t w = a / 64; w <= (b - 1) / 64; ++w)
            if (row[w] & mask(w == a / 64 ? a % 64 : 0, w == (b - 1) / 64 ? (b - 1) % 64 + 1 : 64)) return true;
        return false;
    }

    glm::uvec3 l_;
    uint32_t wx_, wy_;
    std::vector<uint64_t> alongX_, alongY_;
};

// A split-tree node with its lattice box (boxes follow from the planes on the way down).
struct NodeBox {
    uint32_t node;
    glm::uvec3 lo, hi;
};

// Voxel expansion (AdaptiveBuildOptions::expandLayers): per voxel, rounds of one-layer growth
// of its walk box on each face in turn (-x, +x, -y, +y, -z, +z) while every voxel meeting the
// new layer lists a subset of the voxel's triangles. Each voxel grows on its own from the
// voxels' own boxes and lists, so the result does not depend on the order or the threads.
//
// How a layer is tested (each shortcut gives the answer the full test gives):
//   - a face that fails once fails for good: its coordinate stays, and the layer across it only
//     widens as the other faces grow, so it still meets the voxel that failed;
//   - with the occupancy bits (lattices up to kExpandBitsBytesPerTriangle bytes a triangle): a
//     layer of empty sub-voxels passes for every voxel, and any occupied sub-voxel fails it for
//     an empty voxel;
//   - otherwise the voxels meeting the layer are checked one by one, found through the map
//     (one lookup per voxel along a row, rows skipped up to the lowest far side among the
//     voxels met) or through a range query of the tree started at the deepest node on the
//     voxel's own path whose box holds the layer; both stop at the first voxel that lists
//     another triangle.
void expandWalkBoxes(AdaptiveGrid& g, uint32_t rounds, unsigned threads, const OccupiedBits* bits) {
    auto listed = [&](uint32_t w, uint32_t v) {
        const AdaptiveVoxel& a = g.voxels[w];
        const AdaptiveVoxel& b = g.voxels[v];
        if (a.refCount == 0) return true;
        if (a.refCount > b.refCount) return false;
        const auto ab = g.refs.begin() + a.refStart, bb = g.refs.begin() + b.refStart;
        return std::includes(bb, bb + b.refCount, ab, ab + a.refCount);  // refs ascend within a voxel
    };
    auto layerListedMap = [&](uint32_t v, glm::uvec3 lo, glm::uvec3 hi, int axis) {
        const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
        glm::uvec3 c;
        c[axis] = lo[axis];
        for (c[a2] = lo[a2]; c[a2] < hi[a2];) {
            uint32_t rowEnd = hi[a2];
            for (c[a1] = lo[a1]; c[a1] < hi[a1];) {
                const uint32_t w = g.lookupMap(c);
                if (!listed(w, v)) return false;
                c[a1] = g.voxels[w].hi[a1];
                rowEnd = std::min(rowEnd, g.voxels[w].hi[a2]);
            }
            c[a2] = rowEnd;
        }
        return true;
    };
    auto layerListedTree = [&](uint32_t v, const NodeBox& from, glm::uvec3 lo, glm::uvec3 hi) {
        uint32_t stack[kAdaptiveMaxTreeDepth + 2];
        uint32_t top = 0;
        stack[top++] = from.node;
        while (top != 0) {
            uint32_t n = stack[--top];
            for (;;) {
                const AdaptiveNode node = g.tree[n];
                const uint32_t axis = node.axisPlane & 3u;
                if (axis == kLeafAxis) {
                    if (!listed(node.right, v)) return false;
                    break;
                }
                const uint32_t plane = node.axisPlane >> 2;
                const bool left = lo[axis] < plane, right = hi[axis] > plane;
                if (left && right) stack[top++] = node.right;
                n = left ? n + 1 : node.right;
            }
        }
        return true;
    };
    // Chunks are taken in turn (big empty voxels cost far more than small ones); each voxel's
    // walk box is written in place, as growth reads only the voxels' own boxes and lists.
    parallelChunks(g.voxels.size(), 64, threads, [&](size_t begin, size_t end) {
        NodeBox path[kAdaptiveMaxTreeDepth + 1];
        for (size_t vi = begin; vi < end; ++vi) {
            const uint32_t v = uint32_t(vi);
            const bool empty = g.voxels[v].refCount == 0;
            glm::uvec3 lo = g.voxels[v].lo, hi = g.voxels[v].hi;
            uint32_t depth = ~0u;  // the path to the voxel's leaf, found on first use
            auto findPath = [&] {
                depth = 0;
                path[0] = {0, glm::uvec3(0), g.lattice};
                for (;;) {
                    const NodeBox& e = path[depth];
                    const AdaptiveNode node = g.tree[e.node];
                    const uint32_t axis = node.axisPlane & 3u;
                    if (axis == kLeafAxis) break;
                    const uint32_t plane = node.axisPlane >> 2;
                    NodeBox c = e;
                    if (g.voxels[v].lo[axis] < plane) {
                        c.node = e.node + 1;
                        c.hi[axis] = plane;
                    } else {
                        c.node = node.right;
                        c.lo[axis] = plane;
                    }
                    path[++depth] = c;
                }
            };
            auto layerListed = [&](const glm::uvec3& llo, const glm::uvec3& lhi, int axis) {
                if (bits) {
                    if (!bits->any(llo, lhi, axis)) return true;
                    if (empty) return false;
                }
                if (g.hasMap()) return layerListedMap(v, llo, lhi, axis);
                if (depth == ~0u) findPath();
                uint32_t j = depth;
                while (!(glm::all(glm::greaterThanEqual(llo, path[j].lo)) && glm::all(glm::lessThanEqual(lhi, path[j].hi))))
                    --j;
                return layerListedTree(v, path[j], llo, lhi);
            };
            uint32_t dead = 0;  // faces that failed: bit 2·axis + positive
            for (uint32_t r = 0; r < rounds && dead != 0x3F; ++r) {
                for (int axis = 0; axis < 3; ++axis)
                    for (int positive = 0; positive < 2; ++positive) {
                        const uint32_t bit = 1u << (2 * axis + positive);
                        if (dead & bit) continue;
                        if (positive ? hi[axis] >= g.lattice[axis] : lo[axis] == 0) {
                            dead |= bit;
                            continue;
                        }
                        glm::uvec3 llo = lo, lhi = hi;
                        if (positive) {
                            llo[axis] = hi[axis];
                            lhi[axis] = hi[axis] + 1;
                        } else {
                            llo[axis] = lo[axis] - 1;
                            lhi[axis] = lo[axis];
                        }
                        if (!layerListed(llo, lhi, axis)) {
                            dead |= bit;
                            continue;
                        }
                        if (positive) hi[axis] = lhi[axis];
                        else lo[axis] = llo[axis];
                    }
            }
            g.voxels[v].walkLo = lo;
            g.voxels[v].walkHi = hi;
        }
    });
}

}  // namespace

AdaptiveGrid buildAdaptiveGrid(const Scene& scene, const AdaptiveBuildOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    std::vector<std::pair<std::string, double>> phases;
    auto mark = [&](const char* name) {
        const auto now = std::chrono::steady_clock::now();
        phases.emplace_back(name, std::chrono::duration<double, std::milli>(now - last).count());
        last = now;
    };
    const size_t numTris = scene.triangleCount();
    if (numTris > 0xFFFFFFFFull) throw Error("adaptive grid build: too many triangles");
    const Bounds sceneBox = scene.localBounds();
    if (!sceneBox.empty() && !(allFinite(sceneBox.lo) && allFinite(sceneBox.hi)))
        throw Error("adaptive grid build: scene has non-finite vertex coordinates");

    // Region, implicit lattice and insertion enlargement.
    AdaptiveGrid g;
    g.box = gridRegionBox(sceneBox);
    g.lattice = adaptiveLatticeResolution(scene, options);
    g.subSize = (g.box.hi - g.box.lo) / glm::vec3(g.lattice);
    double magnitude = 0.0;
    for (int k = 0; k < 3; ++k)
        magnitude = std::max({magnitude, std::abs(double(g.box.lo[k])), std::abs(double(g.box.hi[k]))});
    for (int k = 0; k < 3; ++k)
        g.enlarge[k] = std::max(kSubVoxelEpsilon * double(g.subSize[k]), kUlpsOfMagnitude * 0x1p-23 * magnitude);
    mark("lattice");

    // Split phase. The root lists every triangle (all lie inside the padded box).
    const Splitter sp(scene, g, options.maxPerVoxel, std::min(options.maxTreeDepth, kAdaptiveMaxTreeDepth),
                      options.refineStepCost);
    const uint32_t maxVoxels = std::max<uint32_t>(1, options.maxVoxels);
    const unsigned threads = resolveThreads(options.threads);
    mark("triangle boxes");
    auto makeRoot = [&] {
        BuildNode root;
        root.lo = glm::uvec3(0);
        root.hi = g.lattice;
        root.tris.resize(numTris);
        for (size_t i = 0; i < numTris; ++i) root.tris[i] = uint32_t(i);
        root.count = uint32_t(numTris);
        return root;
    };
    BuildNode root = makeRoot();
    std::vector<std::deque<BuildNode>> store;
    if (!buildParallel(sp, &root, threads, maxVoxels, store)) {
        store.assign(1, {});
        root = makeRoot();
        buildPriority(sp, &root, maxVoxels, store[0]);
    }
    mark("splits");

    // Flatten the tree depth first (left subtree right after its parent, the right child's
    // index patched in once it is emitted); leaves become voxels in that order, taking their
    // lists (ascending: each list is a filtered copy of its parent's).
    struct Pending {
        BuildNode* node;
        uint32_t parent;  // tree index whose `right` is this node, or ~0u
        uint32_t depth;
    };
    size_t nodes = 1;
    for (const std::deque<BuildNode>& d : store) nodes += d.size();
    reserveHuge(g.tree, nodes);
    std::vector<Pending> stack{{&root, ~0u, 0}};
    std::vector<BuildNode*> leaves;
    leaves.reserve(nodes / 2 + 1);
    uint32_t depth = 0;
    uint64_t totalRefs = 0;
    while (!stack.empty()) {
        const Pending p = stack.back();
        stack.pop_back();
        const uint32_t index = uint32_t(g.tree.size());
        if (p.parent != ~0u) g.tree[p.parent].right = index;
        BuildNode& v = *p.node;
        if (v.left == nullptr) {
            g.tree.push_back({kLeafAxis, uint32_t(leaves.size())});
            leaves.push_back(&v);
            totalRefs += v.tris.size();
            depth = std::max(depth, p.depth);
        } else {
            g.tree.push_back({v.axis | (v.plane << 2), 0});
            stack.push_back({v.right, index, p.depth + 1});
            stack.push_back({v.left, ~0u, p.depth + 1});
        }
    }
    if (totalRefs > 0xFFFFFFFFull) throw Error("adaptive grid build: references exceed 2^32-1");
    reserveHuge(g.voxels, leaves.size());
    g.voxels.resize(leaves.size());
    reserveHuge(g.refs, totalRefs);
    for (uint32_t vi = 0; vi < leaves.size(); ++vi) {
        BuildNode& b = *leaves[vi];
        AdaptiveVoxel& v = g.voxels[vi];
        v.lo = v.walkLo = b.lo;
        v.hi = v.walkHi = b.hi;
        v.refStart = uint32_t(g.refs.size());
        v.refCount = uint32_t(b.tris.size());
        g.refs.insert(g.refs.end(), b.tris.begin(), b.tris.end());
        std::vector<uint32_t>().swap(b.tris);
    }
    store.clear();
    mark("flatten");

    // Per-sub-voxel map, where the lattice is small enough.
    if (g.latticeCount() <= options.maxMapSubVoxels) {
        reserveHuge(g.voxelMap, g.latticeCount());
        g.voxelMap.assign(g.latticeCount(), 0u);
        for (uint32_t vi = 0; vi < g.voxels.size(); ++vi) {
            const AdaptiveVoxel& b = g.voxels[vi];
            for (uint32_t z = b.lo.z; z < b.hi.z; ++z)
                for (uint32_t y = b.lo.y; y < b.hi.y; ++y) {
                    const uint32_t row = g.latticeIndex({0, y, z});
                    std::fill(g.voxelMap.begin() + row + b.lo.x, g.voxelMap.begin() + row + b.hi.x, vi);
                }
        }
    }

    mark("map");
    if (options.expandLayers > 0) {
        const uint64_t bitsBytes = OccupiedBits::bytesFor(g.lattice);
        std::unique_ptr<OccupiedBits> bits;
        if (bitsBytes <= std::max(kExpandBitsMinBytes, kExpandBitsBytesPerTriangle * numTris))
            bits = std::make_unique<OccupiedBits>(g);
        mark("occupancy bits");
        expandWalkBoxes(g, options.expandLayers, threads, bits.get());
    }
    mark("expansion");


    // Statistics.
    AdaptiveStats& s = g.stats;
    {
        uint32_t grown = 0;
        double ratio = 0.0;
        for (const AdaptiveVoxel& v : g.voxels) {
            const glm::dvec3 own(v.hi - v.lo), walk(v.walkHi - v.walkLo);
            grown += v.walkLo != v.lo || v.walkHi != v.hi;
            ratio += (walk.x * walk.y * walk.z) / (own.x * own.y * own.z);
        }
        s.expandedVoxels = g.voxels.empty() ? 0.0 : grown / double(g.voxels.size());
        s.walkVolumeRatio = g.voxels.empty() ? 1.0 : ratio / double(g.voxels.size());
    }
    s.lattice = g.lattice;
    s.voxels = uint32_t(g.voxels.size());
    s.treeNodes = uint32_t(g.tree.size());
    s.treeDepth = depth;
    s.minPerVoxel = ~0u;
    uint32_t nonEmpty = 0;
    for (const AdaptiveVoxel& v : g.voxels) {
        s.minPerVoxel = std::min(s.minPerVoxel, v.refCount);
        s.maxPerVoxel = std::max(s.maxPerVoxel, v.refCount);
        nonEmpty += v.refCount != 0;
        const size_t bin = histogramBin(v.refCount);
        if (s.histogram.size() <= bin) s.histogram.resize(bin + 1, 0);
        ++s.histogram[bin];
    }
    const double refs = double(g.refs.size());
    s.meanPerVoxel = refs / double(s.voxels);
    s.meanPerNonEmptyVoxel = nonEmpty ? refs / double(nonEmpty) : 0.0;
    s.emptyFraction = double(s.voxels - nonEmpty) / double(s.voxels);
    s.refsPerTriangle = numTris ? refs / double(numTris) : 0.0;
    s.bytesVoxels = (g.voxels.size() + 1) * sizeof(gpu::AdaptiveVoxel);  // as uploaded, with the sentinel
    s.bytesRefs = g.refs.size() * sizeof(uint32_t);
    s.bytesMap = g.voxelMap.size() * sizeof(uint32_t);
    s.bytesTree = g.tree.size() * sizeof(AdaptiveNode);
    mark("statistics");
    s.phaseMs = std::move(phases);
    s.buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return g;
}

std::string AdaptiveStats::summary() const {
    constexpr double MiB = 1024.0 * 1024.0;
    char buf[768];
    char map[64];
    if (bytesMap != 0) std::snprintf(map, sizeof(map), "%.3f MiB", double(bytesMap) / MiB);
    else std::snprintf(map, sizeof(map), "none (tree lookups)");
    std::snprintf(buf, sizeof(buf),
                  "lattice            %u x %u x %u (%llu sub-voxels)\n"
                  "voxels             %u (tree nodes %u, depth %u)\n"
                  "empty voxels       %.1f %%\n"
                  "refs per triangle  %.3f\n"
                  "refs per voxel     min %u, max %u, mean %.3f, mean non-empty %.3f\n"
                  "memory             voxels %.3f MiB, refs %.3f MiB, map %s, tree %.3f MiB\n"
                  "expanded voxels    %.1f %% (walk box / voxel volume, mean %.2f)\n"
                  "build time         %.2f ms\n",
                  lattice.x, lattice.y, lattice.z,
                  (unsigned long long)(uint64_t(lattice.x) * lattice.y * lattice.z), voxels, treeNodes, treeDepth,
                  100.0 * emptyFraction, refsPerTriangle, minPerVoxel, maxPerVoxel, meanPerVoxel,
                  meanPerNonEmptyVoxel, double(bytesVoxels) / MiB, double(bytesRefs) / MiB, map,
                  double(bytesTree) / MiB, 100.0 * expandedVoxels,
                  walkVolumeRatio, buildMs);
    std::string out = buf;
    out += "voxels by refs    ";
    for (size_t bin = 0; bin < histogram.size(); ++bin) {
        if (bin == 0) std::snprintf(buf, sizeof(buf), " [0] %u", histogram[bin]);
        else if (bin == 1) std::snprintf(buf, sizeof(buf), " [1] %u", histogram[bin]);
        else std::snprintf(buf, sizeof(buf), " [%u-%u] %u", 1u << (bin - 1), (2u << (bin - 1)) - 1, histogram[bin]);
        out += buf;
    }
    out += '\n';
    return out;
}

uint32_t walkAdaptiveGrid(const AdaptiveGrid& grid, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax,
                          const std::function<bool(uint32_t voxel, float tExit)>& visit) {
    const glm::vec3 gmin = grid.box.lo, gmax = grid.box.hi;
    const glm::ivec3 lattice(grid.lattice);
    const glm::vec3 invSub = glm::vec3(grid.lattice) / (gmax - gmin);
    const glm::vec3 ss = grid.subSize;

    // Clip to the region box.
    float tEnter, tLeave;
    glm::vec3 invD;
    if (!clipRayToBox(grid.box, o, d, tMin, tMax, tEnter, tLeave, invD)) return 0;

    // Entry sub-voxel.
    const glm::vec3 p = o + d * tEnter;
    glm::ivec3 c;
    for (int k = 0; k < 3; ++k)
        c[k] = std::clamp(int(std::floor((p[k] - gmin[k]) * invSub[k])), 0, lattice[k] - 1);

    const uint32_t bound = adaptiveGridStepBound(grid);
    uint32_t visited = 0;
    for (uint32_t i = 0; i < bound; ++i) {
        const uint32_t vi = grid.lookup(glm::uvec3(c));
        const AdaptiveVoxel& v = grid.voxels[vi];

        // Exit distance per axis through the voxel's far face; the nearest, ties to the higher axis.
        glm::vec3 tFace;
        for (int k = 0; k < 3; ++k)
            tFace[k] = d[k] == 0.0f ? kInf : (gmin[k] + float(d[k] > 0.0f ? v.walkHi[k] : v.walkLo[k]) * ss[k] - o[k]) * invD[k];
        const float tExit = std::min({tFace.x, tFace.y, tFace.z});
        ++visited;
        if (visit(vi, tExit)) break;
        if (tExit >= tLeave) break;
        const int axis = (tFace.x < tFace.y) ? ((tFace.x < tFace.z) ? 0 : 2) : ((tFace.y < tFace.z) ? 1 : 2);

        // Next sub-voxel: across the exit face on `axis`; on the other axes where the exit
        // point lies on that face, clamped into the voxel's own range.
        // ... and never behind the current coordinate (see the header).
        const glm::vec3 q = o + d * tExit;
        for (int k = 0; k < 3; ++k) {
            if (k == axis) continue;
            const int f = std::clamp(int(std::floor((q[k] - gmin[k]) * invSub[k])), int(v.walkLo[k]), int(v.walkHi[k]) - 1);
            c[k] = d[k] > 0.0f ? std::max(f, c[k]) : std::min(f, c[k]);
        }
        c[axis] = d[axis] > 0.0f ? int(v.walkHi[axis]) : int(v.walkLo[axis]) - 1;
        if (c[axis] < 0 || c[axis] >= lattice[axis]) break;
    }
    return visited;
}

CpuHit traceAdaptiveCpu(const Scene& scene, const AdaptiveGrid& grid, const glm::vec3& o, const glm::vec3& d,
                        float tMin, float tMax, bool anyHit, uint32_t skipPrim) {
    CpuHit hit;
    const RayShear sh = makeShear(d);
    hit.cellsVisited = walkAdaptiveGrid(grid, o, d, tMin, tMax, [&](uint32_t vi, float tExit) {
        const AdaptiveVoxel& v = grid.voxels[vi];
        for (uint32_t k = v.refStart; k < v.refStart + v.refCount; ++k) {
            const uint32_t tri = grid.refs[k];
            if (tri == skipPrim) continue;
            ++hit.trisTested;
            const glm::uvec3 t = scene.triangles[tri];
            float th;
            if (intersectTriangle(sh, o, scene.vertices[t.x], scene.vertices[t.y], scene.vertices[t.z], tMin,
                                   std::min(hit.t, tMax), th)) {
                hit.t = th;
                hit.prim = tri;
                if (anyHit) return true;
            }
        }
        return hit.hit() && hit.t <= tExit;
    });
    return hit;
}

}  // namespace gt
