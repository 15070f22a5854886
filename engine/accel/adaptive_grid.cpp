#include "accel/adaptive_grid.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <functional>
#include <cstdlib>
#include <new>
#include <memory>
#include <iterator>
#include <mutex>
#include <numeric>
#include <span>
#include <thread>
#include <type_traits>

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

constexpr double kUlpsOfMagnitude = 4.0;

// Candidate split planes per voxel (63 = the middle plane is one of them).
constexpr uint32_t kSplitCandidates = 63;




// ---------------------------------------------------------------------------------------------
// Build state.

// The triangles as the split phase sees them.
// One triangle's box as the split loop reads it: one cache line per triangle.
struct alignas(64) TriangleBox {
    glm::vec3 lo, hi;
    // Per axis, the lattice planes the box spans: loPlane = the last plane c whose coordinate
    // (lattice origin + c·subSize, in double) is <= lo, hiPlane = the last one < hi.
    glm::uvec3 loPlane, hiPlane;
    uint32_t weight;  // 1: has area; 0: zero area (listed where it overlaps, counts for nothing)
};

// The split phase numbers the triangles in the Z order of their boxes' centres (Morton codes,
// 10 bits an axis, ties in scene order): a voxel's list then names boxes and vertices that lie
// close together in memory, where scene order can scatter them over the whole array (triangle
// soups, merged meshes). The splits depend on no numbering, so the tree is the same; the
// output lists are mapped back to scene indices (flattenTree).
struct TriangleSet {
    HugeVector<TriangleBox> box;                   // by split-phase number
    HugeVector<std::array<glm::vec3, 3>> corners;  // the vertices, together (the SAT reads them)
    HugeVector<uint32_t> sceneIndex;               // split-phase number -> scene triangle index
    std::vector<uint32_t> listed;   // what the grid lists, ascending: all but those with a repeated vertex
    size_t size() const { return box.size(); }
    uint64_t bytes() const { return box.size() * (sizeof(TriangleBox) + 3 * sizeof(glm::vec3) + 1 + 4) + listed.size() * 4; }
};

// Scene indices in the Z order of the triangles' box centres within sceneBox (LSD radix sort of
// 30-bit Morton codes, stable: ties keep scene order).
HugeVector<uint32_t> zOrder(const Scene& scene, const Bounds& sceneBox, unsigned threads) {
    const size_t n = scene.triangleCount();
    HugeVector<uint64_t> keyed(n), tmp(n);  // huge pages: a fresh 4 KiB page faults at ~9 us on the VM measured
    const glm::vec3 lo = sceneBox.lo, ext = glm::max(sceneBox.hi - sceneBox.lo, glm::vec3(1e-30f));
    auto spread = [](uint32_t x) {  // 10 bits to every third bit
        uint64_t r = x & 0x3FF;
        r = (r | r << 16) & 0x30000FF;
        r = (r | r << 8) & 0x300F00F;
        r = (r | r << 4) & 0x30C30C3;
        return (r | r << 2) & 0x9249249;
    };
    parallelRanges(n, threads, [&](unsigned, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const glm::uvec3 t = scene.triangles[i];
            const glm::vec3 a = scene.vertices[t.x], b = scene.vertices[t.y], c = scene.vertices[t.z];
            const glm::vec3 centre = 0.5f * (glm::min(a, glm::min(b, c)) + glm::max(a, glm::max(b, c)));
            const glm::vec3 u = glm::clamp((centre - lo) / ext, 0.0f, 1.0f) * 1023.0f;
            const uint64_t code = spread(uint32_t(u.x)) | spread(uint32_t(u.y)) << 1 | spread(uint32_t(u.z)) << 2;
            keyed[i] = code << 32 | i;  // (scenes with non-finite vertices are refused before the build)
        }
    });
    for (int shift = 32; shift < 62; shift += 10) {  // three stable passes of 10 bits
        std::array<size_t, 1025> at{};
        for (uint64_t k : keyed) ++at[((k >> shift) & 0x3FF) + 1];
        for (size_t d = 1; d < at.size(); ++d) at[d] += at[d - 1];
        for (uint64_t k : keyed) tmp[at[(k >> shift) & 0x3FF]++] = k;
        keyed.swap(tmp);
    }
    HugeVector<uint32_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = uint32_t(keyed[i]);
    return order;
}

// Step 1: the triangles' boxes, vertices, weights and which are listed at all, in Z order
// within *sceneBox (scene order where none is given).
TriangleSet classifyTriangles(const Scene& scene, const Bounds* sceneBox, unsigned threads) {
    const size_t n = scene.triangleCount();
    TriangleSet ts;
    if (sceneBox) {
        ts.sceneIndex = zOrder(scene, *sceneBox, threads);
    } else {
        ts.sceneIndex.resize(n);
        std::iota(ts.sceneIndex.begin(), ts.sceneIndex.end(), 0u);
    }
    ts.box.resize(n);
    ts.corners.resize(n);
    std::vector<uint8_t> keep(n);
    parallelRanges(n, threads, [&](unsigned, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const glm::uvec3 t = scene.triangles[ts.sceneIndex[i]];
            const glm::vec3 a = scene.vertices[t.x], b = scene.vertices[t.y], c = scene.vertices[t.z];
            ts.corners[i] = {a, b, c};
            TriangleBox& tb = ts.box[i];
            tb.lo = glm::min(a, glm::min(b, c));
            tb.hi = glm::max(a, glm::max(b, c));
            tb.weight = !hasZeroArea(a, b, c);
            keep[i] = !hasRepeatedVertex(a, b, c);
        }
    });
    ts.listed.reserve(n);
    for (size_t i = 0; i < n; ++i)
        if (keep[i]) ts.listed.push_back(uint32_t(i));
    return ts;
}

// Each triangle's lattice planes (TriangleBox::loPlane, hiPlane), once the lattice is laid.
void assignLatticePlanes(TriangleSet& ts, const AdaptiveGrid& g, unsigned threads) {
    const glm::dvec3 origin(g.box.lo), sub(g.subSize);
    auto coord = [&](int k, int64_t c) { return origin[k] + double(c) * sub[k]; };
    // The last plane c in [0, lattice] with coord(c) <= x (strict: < x), from the division and
    // then checked against the exact comparisons.
    auto lastPlane = [&](int k, double x, bool strict) {
        const int64_t last = g.lattice[k];
        int64_t c = std::clamp<int64_t>(int64_t(std::floor((x - origin[k]) / sub[k])), 0, last);
        auto below = [&](int64_t q) { return strict ? coord(k, q) < x : coord(k, q) <= x; };
        while (c < last && below(c + 1)) ++c;
        while (c > 0 && !below(c)) --c;
        return uint32_t(c);
    };
    parallelRanges(ts.size(), threads, [&](unsigned, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            TriangleBox& tb = ts.box[i];
            for (int k = 0; k < 3; ++k) {
                tb.loPlane[k] = lastPlane(k, double(tb.lo[k]), false);
                tb.hiPlane[k] = lastPlane(k, double(tb.hi[k]), true);
            }
        }
    });
}

// The triangle lists of the split phase (BuildNode::tris) come from a pool per thread: a list
// of n entries takes a chunk of n entries rounded up to 4 (chunkBytes), cut from the front of a
// free chunk at least that long (the rest stays free) or else from the pool's current block (a
// list larger than a quarter of 4 MiB gets a block of its own). Free chunks wait in lists by
// size class, four a doubling; blocks go back when the pool is cleared. The build accounts the
// lists' chunks (SplitBudget); the pools' free chunks it does not count stayed below what
// malloc's own overhead and fragmentation had been (peak resident memory, docs/build-time.md).
// A malloc and a free for every list were a tenth of the split phase's time on triangle soups,
// and freeing the leaves' lists a quarter of the flattening's.
class ListPool {
public:
    // An empty list takes no chunk.
    static uint64_t chunkBytes(uint64_t n) { return n == 0 ? 0 : 4 * std::max<uint64_t>(4, (n + 3) & ~uint64_t(3)); }

    ListPool() = default;
    ListPool(const ListPool&) = delete;
    ListPool& operator=(const ListPool&) = delete;
    ListPool(ListPool&& o) noexcept { *this = std::move(o); }
    ListPool& operator=(ListPool&& o) noexcept {
        if (this != &o) {
            clear();
            free_ = o.free_;
            nonEmpty_ = o.nonEmpty_;
            blocks_ = std::move(o.blocks_);
            next_ = o.next_;
            left_ = o.left_;
            blockBytes_ = o.blockBytes_;
            o.free_.fill(nullptr);
            o.nonEmpty_ = {};
            o.blocks_.clear();
            o.next_ = nullptr;
            o.left_ = 0;
            o.blockBytes_ = kFirstBlockBytes;
        }
        return *this;
    }
    ~ListPool() { clear(); }

    // A chunk for n entries (chunkBytes(n)); null for none.
    uint32_t* allocate(uint64_t n) {
        if (n == 0) return nullptr;
        const uint64_t bytes = chunkBytes(n);
        // A chunk of the smallest class whose chunks all hold `bytes`, or of a larger class.
        if (const uint32_t c = nextNonEmpty(classAtLeast(bytes)); c < kClasses) {
            Free* f = free_[c];
            pop(c);
            if (f->bytes > bytes) push(reinterpret_cast<char*>(f) + bytes, f->bytes - bytes);
            return reinterpret_cast<uint32_t*>(f);
        }
        if (bytes > kBlockBytes / 4) return static_cast<uint32_t*>(newBlock(bytes));
        if (bytes > left_) {
            if (left_ != 0) push(next_, left_);
            while (bytes > blockBytes_) blockBytes_ *= 2;
            next_ = static_cast<char*>(newBlock(blockBytes_));
            left_ = blockBytes_;
            blockBytes_ = std::min(2 * blockBytes_, kBlockBytes);
        }
        char* p = next_;
        next_ += bytes;
        left_ -= bytes;
        return reinterpret_cast<uint32_t*>(p);
    }
    // The chunk of a list of n entries, from any pool of the same tree (whose pools are all
    // cleared together).
    void release(uint32_t* p, uint64_t n) {
        if (p != nullptr && n != 0) push(p, chunkBytes(n));
    }
    void clear() {
        for (void* b : blocks_) std::free(b);
        blocks_.clear();
        free_.fill(nullptr);
        nonEmpty_ = {};
        next_ = nullptr;
        left_ = 0;
        blockBytes_ = kFirstBlockBytes;
    }

private:
    struct Free {
        Free* next;
        uint64_t bytes;
    };
    static_assert(sizeof(Free) == 16);  // the smallest chunk, 4 entries
    // Blocks double from 64 KiB (a small scene holds little) to 4 MiB.
    static constexpr size_t kFirstBlockBytes = size_t(64) << 10, kBlockBytes = size_t(4) << 20;
    // Classes: chunks of 16, 32 and 48 bytes, then four a doubling: class c holds chunks of
    // [lower(c), lower(c + 1)) bytes, lower(3 + 4e + k) = (4 + k) 2^(e + 4) (64, 80, 96, 112, 128,
    // 160, ...).
    static constexpr uint32_t kClasses = 3 + 4 * 58;
    static uint64_t lower(uint32_t c) {
        return c < 3 ? 16 * uint64_t(c + 1) : uint64_t(4 + (c - 3) % 4) << ((c - 3) / 4 + 4);
    }
    static uint32_t classOf(uint64_t bytes) {  // the class of a chunk of `bytes` (a multiple of 16)
        if (bytes < 64) return uint32_t(bytes / 16 - 1);
        const uint32_t e = 63 - uint32_t(__builtin_clzll(bytes));  // 2^e <= bytes < 2^(e+1), e >= 6
        return 3 + 4 * (e - 6) + uint32_t((bytes >> (e - 2)) - 4);
    }
    static uint32_t classAtLeast(uint64_t bytes) {  // the first class none of whose chunks is shorter
        const uint32_t c = classOf(bytes);
        return lower(c) == bytes ? c : c + 1;
    }
    uint32_t nextNonEmpty(uint32_t c) const {
        for (uint32_t w = c / 64; w < 4; ++w) {
            const uint64_t bits = nonEmpty_[w] & (w == c / 64 ? ~uint64_t(0) << (c % 64) : ~uint64_t(0));
            if (bits != 0) return 64 * w + uint32_t(__builtin_ctzll(bits));
        }
        return kClasses;
    }
    void push(void* p, uint64_t bytes) {
        const uint32_t c = classOf(bytes);
        Free* f = static_cast<Free*>(p);
        f->next = free_[c];
        f->bytes = bytes;
        free_[c] = f;
        nonEmpty_[c / 64] |= uint64_t(1) << (c % 64);
    }
    void pop(uint32_t c) {
        free_[c] = free_[c]->next;
        if (free_[c] == nullptr) nonEmpty_[c / 64] &= ~(uint64_t(1) << (c % 64));
    }
    void* newBlock(size_t bytes) {
        void* p = allocateHuge(bytes, 64);
        blocks_.push_back(p);
        return p;
    }
    std::array<Free*, kClasses> free_{};
    std::array<uint64_t, 4> nonEmpty_{};
    std::vector<void*> blocks_;
    char* next_ = nullptr;
    size_t left_ = 0;
    size_t blockBytes_ = kFirstBlockBytes;  // the next block's
};

// A voxel while the build runs: its lattice box, its triangle list (ascending, `count` entries
// in a ListPool chunk) and, once split, its plane and children (a pair: right = left + 1).
// Lists of split voxels are released.
struct BuildNode {
    glm::uvec3 lo, hi;
    uint32_t* tris = nullptr;  // null once released
    uint32_t count = 0;   // the list's entries, kept after the list is released
    uint32_t weight = 0;  // triangles of the list that have area: what K, the cost and the threshold count
    uint32_t plane = 0;
    float share = 1.0f;   // the root's list's share below this voxel (SplitBudget::forecast)
    uint8_t depth = 0;    // root = 0
    uint8_t axis = kLeafAxis;
    bool final = false;   // a refinement split was tried and rejected: stays a leaf
    bool keepList = false;  // an extension's start leaf: its list stays until the extension is kept
    BuildNode* left = nullptr;
    BuildNode* right() const { return left + 1; }
};

static_assert(std::is_trivially_destructible_v<BuildNode>);
static_assert(sizeof(BuildNode) == 64);  // a cache line (NodeStore's blocks are 2 MiB aligned)

std::span<const uint32_t> list(const BuildNode& n) { return {n.tris, n.tris ? n.count : 0}; }

// The split nodes of one thread and its list pool: stable addresses (children point at them),
// in blocks of a few MiB advised for huge pages (as small heap blocks, the nodes' first touches
// were the largest cost of the split phase on the VM measured, docs/build-time.md). A tree's
// stores are cleared together: a list may live in any of their pools.
class NodeStore {
public:
    static constexpr size_t kBlock = ((size_t(4) << 20) / sizeof(BuildNode)) & ~size_t(1);
    NodeStore() = default;
    NodeStore(const NodeStore&) = delete;
    NodeStore& operator=(const NodeStore&) = delete;
    NodeStore(NodeStore&& o) noexcept : lists(std::move(o.lists)), blocks_(std::move(o.blocks_)), size_(o.size_) {
        o.size_ = 0;
    }
    NodeStore& operator=(NodeStore&& o) noexcept {
        clear();
        lists = std::move(o.lists);
        blocks_ = std::move(o.blocks_);
        size_ = o.size_;
        o.size_ = 0;
        return *this;
    }
    ~NodeStore() { clear(); }

    ListPool lists;

    // n's list, of `count` entries, from this store's pool.
    void allocateList(BuildNode& n) { n.tris = lists.allocate(n.count); }
    // n's list back to this store's pool (n keeps its count).
    void releaseList(BuildNode& n) {
        lists.release(n.tris, n.count);
        n.tris = nullptr;
    }

    // Two nodes, adjacent (blocks hold an even number of nodes, and nodes come and go in pairs).
    BuildNode* addPair() {
        BuildNode* l = add();
        add();
        return l;
    }
    void removePair() {  // the last pair added, their lists released
        removeLast();
        removeLast();
    }
    void truncate(size_t size) {  // the nodes added since size() was size
        while (size_ > size) removeLast();
    }
    size_t size() const { return size_; }
    void clear() {
        size_ = 0;
        for (BuildNode* b : blocks_) std::free(b);
        blocks_.clear();
        lists.clear();
    }

private:
    static_assert(kBlock % 2 == 0);
    BuildNode* add() {
        if (size_ == blocks_.size() * kBlock)
            blocks_.push_back(static_cast<BuildNode*>(allocateHuge(kBlock * sizeof(BuildNode), alignof(BuildNode))));
        BuildNode* n = new (blocks_[size_ / kBlock] + size_ % kBlock) BuildNode();
        ++size_;
        return n;
    }
    void removeLast() {
        --size_;
        releaseList(blocks_[size_ / kBlock][size_ % kBlock]);
    }

    std::vector<BuildNode*> blocks_;
    size_t size_ = 0;
};

// The build's memory, as it accounts it (adaptiveBuildByteBound): per triangle the box, the
// vertices, the listed flag and index, the root's list entry and the Z order's scene index (its
// sort's keys, 16 bytes a triangle, are freed before the boxes are made); per voxel two split
// nodes, then the output voxel, two tree nodes and the flattening's leaf pointer, and up to 3
// entries by which its list's chunk rounds up (ListPool); per reference its list entry and its
// output entry (while a threshold extension runs, the lists of its start leaves are held beside
// their children's, which the output entries' share covers).
struct BuildBytes {
    static constexpr uint64_t kPerTriangle =
        sizeof(TriangleBox) + 3 * sizeof(glm::vec3) + sizeof(uint8_t) + 3 * sizeof(uint32_t);
    static constexpr uint64_t kPerSplit = 2 * sizeof(BuildNode);
    static constexpr uint64_t kPerOutputVoxel = sizeof(AdaptiveVoxel) + 2 * sizeof(AdaptiveNode) + sizeof(void*);
    static constexpr uint64_t kPerVoxel = kPerSplit + kPerOutputVoxel + 3 * sizeof(uint32_t);
    static constexpr uint64_t kPerRef = 8;
    // Voxel merging: a pass's merged lists, rebuilt references and list scratch (each at most the
    // references there are, two lists of scratch) and its per-voxel scratch and rebuilt voxels,
    // beside the voxel-to-merged-voxel index (VoxelMerger).
    static constexpr uint64_t kMergePerRef = 16;
    static constexpr uint64_t kMergePerVoxel = sizeof(AdaptiveVoxel) + 44;
};

// What the split phase may hold (header: "Bounded builds"): voxels, references in the lists of
// unsplit voxels, and bytes (the splits' nodes and their lists' chunks). Shared by the threads;
// a split is accounted once its children's lists exist and before it is kept.
class SplitBudget {
public:
    SplitBudget(uint64_t maxVoxels, uint64_t maxRefs, uint64_t byteLimit, uint64_t bytes, uint64_t rootRefs)
        : maxVoxels_(maxVoxels), maxRefs_(maxRefs), limit_(byteLimit), voxels_(1), refs_(rootRefs), bytes_(bytes) {}

    void released(uint64_t bytes) { bytes_.fetch_sub(bytes, std::memory_order_relaxed); }  // a parent's list
    // Accounts the split of n into l and r unless it would pass the voxel or reference budget
    // (then nothing changes). One thread only.
    bool tryAdd(const BuildNode& n, const BuildNode& l, const BuildNode& r) {
        const uint64_t addRefs = refsAdded(n, l, r);
        if (voxels() + 1 > maxVoxels_ || refs() + addRefs > maxRefs_) return false;
        voxels_.fetch_add(1, std::memory_order_relaxed);
        refs_.fetch_add(addRefs, std::memory_order_relaxed);
        bytes_.fetch_add(bytesAdded(l, r), std::memory_order_relaxed);
        return true;
    }

    // One thread's accounting not yet added to the shared counts (a budget passed only discards
    // what the running buildParallel added): the shared atomics, one cache line for both
    // threads, are touched once every kFlushSplits splits or kFlushBytes bytes instead of four
    // times a split (they were half of the split loop's own samples on two threads). The
    // voxel and reference counts only grow, so a budget is passed by the counts flushed at some
    // point exactly when the exact accounting would pass it; the bytes held may pass the byte
    // limit by up to kFlushBytes a thread (plus one split) before a flush sees it.
    struct Pending {
        uint64_t voxels = 0, refs = 0;
        int64_t bytes = 0;
        uint32_t splits = 0;
        double doneShare = 0.0;  // the forecast's finished leaves (forecast())
        uint64_t doneRefs = 0, doneLeaves = 0;
    };
    static constexpr uint32_t kFlushSplits = 256;
    static constexpr int64_t kFlushBytes = int64_t(1) << 20;
    // Accounts the split of n into l and r in p; false once the flushed counts pass a budget.
    bool addSplit(Pending& p, const BuildNode& n, const BuildNode& l, const BuildNode& r) {
        p.voxels += 1;
        p.refs += refsAdded(n, l, r);
        p.bytes += int64_t(bytesAdded(l, r));
        return ++p.splits < kFlushSplits && p.bytes < kFlushBytes ? true : flush(p);
    }
    static void release(Pending& p, uint64_t bytes) { p.bytes -= int64_t(bytes); }
    static void leafDone(Pending& p, const BuildNode& n) {
        p.doneShare += double(n.share);
        p.doneRefs += n.count;
        p.doneLeaves += 1;
    }

    // The forecast (the first, unlimited attempt only): a build that will pass its budgets by
    // far is given up early instead of at the budget. Each voxel carries its share of the
    // root's list (split in proportion to the children's lists); once the finished leaves hold
    // kForecastShare of it, a flush fails if they extrapolate to more than `factor` times a
    // budget (AdaptiveBuildOptions::budgetForecast, narrowing as the share grows). A mistaken
    // forecast costs time, not the result: the budget-limited search then starts without
    // assuming that the unlimited tree passes a budget (splitVoxels).
    static constexpr double kForecastShare = 1.0 / 32;
    void forecast(double factor) {
        forecast_ = factor > 0.0;
        forecastFactor_ = factor;
    }
    bool forecastFailed() const { return forecastFailed_.load(); }
    // Adds p to the shared counts and clears it; false if they pass a budget.
    bool flush(Pending& p) {
        const uint64_t v = voxels_.fetch_add(p.voxels, std::memory_order_relaxed) + p.voxels;
        const uint64_t r = refs_.fetch_add(p.refs, std::memory_order_relaxed) + p.refs;
        const uint64_t b = bytes_.fetch_add(uint64_t(p.bytes), std::memory_order_relaxed) + uint64_t(p.bytes);
        bool ok = v <= maxVoxels_ && r <= maxRefs_ && !overBuildLimit(b, limit_);
        if (forecast_) {
            const uint64_t add = uint64_t(p.doneShare * kShareUnit);
            const double share = double(doneShare_.fetch_add(add, std::memory_order_relaxed) + add) / kShareUnit;
            const double refs = double(doneRefs_.fetch_add(p.doneRefs, std::memory_order_relaxed) + p.doneRefs);
            const double leaves = double(doneLeaves_.fetch_add(p.doneLeaves, std::memory_order_relaxed) + p.doneLeaves);
            // The margin narrows in proportion to the finished share: on random triangles the
            // extrapolation overshoots by 10-15 % at 1/32 and is within 1-2 % of the end from
            // 1/8 on (docs/build-time.md), so a build a few per cent over a budget is given up at
            // an eighth or so of its leaves instead of a half.
            const double factor = 1.0 + (forecastFactor_ - 1.0) * kForecastShare / std::max(share, kForecastShare);
            if (share >= kForecastShare && (refs > factor * share * double(maxRefs_) ||
                                            leaves > factor * share * double(maxVoxels_))) {
                forecastFailed_.store(true);
                ok = false;
            }
        }
        p = Pending{};
        return ok;
    }
    uint64_t voxels() const { return voxels_.load(); }
    uint64_t refs() const { return refs_.load(); }
    uint64_t bytes() const { return bytes_.load(); }
    bool overCounts() const { return voxels() > maxVoxels_ || refs() > maxRefs_; }
    bool overBytes() const { return overBuildLimit(bytes(), limit_); }

    // The shared counts, to return to after an extension that passed a budget (no thread runs).
    struct Counts {
        uint64_t voxels, refs, bytes;
    };
    Counts counts() const { return {voxels(), refs(), bytes()}; }
    void restore(const Counts& c) {
        voxels_.store(c.voxels);
        refs_.store(c.refs);
        bytes_.store(c.bytes);
    }

private:
    // What a split adds: references (>= 0: every listed triangle goes to a side) and bytes (the
    // two nodes and their lists' chunks).
    static uint64_t refsAdded(const BuildNode& n, const BuildNode& l, const BuildNode& r) {
        return uint64_t(l.count) + r.count - n.count;
    }
    static uint64_t bytesAdded(const BuildNode& l, const BuildNode& r) {
        return BuildBytes::kPerSplit + ListPool::chunkBytes(l.count) + ListPool::chunkBytes(r.count);
    }

    static constexpr double kShareUnit = 1099511627776.0;  // 2^40: the shares' fixed point

    uint64_t maxVoxels_, maxRefs_, limit_;
    std::atomic<uint64_t> voxels_, refs_, bytes_;
    bool forecast_ = false;
    double forecastFactor_ = 0.0;
    std::atomic<uint64_t> doneShare_{0}, doneRefs_{0}, doneLeaves_{0};
    std::atomic<bool> forecastFailed_{false};
};

// Scratch space of one thread.
struct SplitScratch {
    std::vector<uint32_t> planes, loHist, hiHist, left, right;
};

// Split axis and plane choice and the children's lists (header comment).
class Splitter {
public:
    Splitter(const TriangleSet& ts, const AdaptiveGrid& g, uint32_t maxPerVoxel, uint32_t maxDepth, double refineStepCost)
        : ts_(ts), origin_(g.box.lo), sub_(g.subSize), eps_(g.enlarge), k_(maxPerVoxel),
          maxDepth_(maxDepth), refine_(refineStepCost) {}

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

    // Smallest weight the build still splits: K + 1, or 2 with refinement.
    uint32_t splitFloor() const { return refine_ > 0.0 ? std::min(2u, k_ + 1u) : k_ + 1u; }

    bool wantsSplit(const BuildNode& n) const {
        return n.weight >= splitFloor() && !n.final && n.depth < maxDepth_ && splitAxis(n.lo, n.hi) >= 0;
    }

    // Splits n (which wantsSplit) into l and r: boxes, lists (sized exactly), counts; sets n's
    // axis and plane. A refinement split (n weighs <= K) that does not lower the surface-area
    // cost is undone: n stays a leaf (final), and false is returned. n keeps its list until
    // commit() (the caller may still undo() the split for a budget).
    bool split(BuildNode& n, BuildNode& l, BuildNode& r, SplitScratch& s, NodeStore& store) const {
        const int axis = splitAxis(n.lo, n.hi);
        const uint32_t plane = choosePlane(n, axis, s);
        n.axis = uint8_t(axis);
        n.plane = plane;
        l.lo = n.lo;
        l.hi = n.hi;
        l.hi[axis] = plane;
        r.lo = n.lo;
        r.lo[axis] = plane;
        r.hi = n.hi;
        l.depth = r.depth = uint8_t(n.depth + 1);

        // Enlarged child boxes for the SAT, and the plane's ±eps band.
        const double xp = coord(axis, plane), e = eps_[axis];
        const double bandLo = xp - e, bandHi = xp + e;
        glm::dvec3 lc, lh, rc, rh;
        boxOf(l.lo, l.hi, lc, lh);
        boxOf(r.lo, r.hi, rc, rh);
        // n's enlarged box on the other two axes (the children's too).
        const int b1 = axis == 0 ? 1 : 0, b2 = axis == 2 ? 1 : 2;
        const double lo1 = lc[b1] - lh[b1], hi1 = lc[b1] + lh[b1], lo2 = lc[b2] - lh[b2], hi2 = lc[b2] + lh[b2];
        // The lists are written branch-free (each triangle's sides are data-dependent, and
        // mispredicted branches were most of this loop's time on triangle soups).
        if (s.left.size() < n.count) {
            s.left.resize(n.count);
            s.right.resize(n.count);
        }
        uint32_t* outL = s.left.data();
        uint32_t* outR = s.right.data();
        uint32_t nl = 0, nr = 0, wl = 0, wr = 0;
        for (const uint32_t t : list(n)) {
            const TriangleBox& tb = ts_.box[t];
            const double tlo = tb.lo[axis], thi = tb.hi[axis];
            // t overlaps n's enlarged box; wholly on one side of the band's far edge, it overlaps
            // that child's enlarged box (n's box restricted there), no test needed. Neither is
            // one needed where t's bounding box lies within n's enlarged box on the other two
            // axes: t reaches every coordinate between tlo and thi on the split axis, and so a
            // point of each child's enlarged box it reaches the range of.
            const bool within = (double(tb.lo[b1]) >= lo1) & (double(tb.hi[b1]) <= hi1) & (double(tb.lo[b2]) >= lo2) &
                                (double(tb.hi[b2]) <= hi2);
            const bool sideL = thi <= bandHi, sideR = tlo >= bandLo;
            const bool testL = !sideL & !(tlo > bandHi), testR = !sideR & !(thi < bandLo);
            bool inL = sideL | (testL & within), inR = sideR | (testR & within);
            // Nor is one where t crosses the split plane inside n's enlarged box: that crossing
            // lies in both children's enlarged boxes (the common case of a triangle larger
            // than the voxel, whose two SATs would have to pass all thirteen axes). And t meets
            // n's enlarged box, which the children's enlarged boxes cover: outside the left one,
            // it meets the right one.
            if ((testL | testR) & !within) {
                const bool both = crossesFace(t, axis, xp, lo1, hi1, lo2, hi2);
                inL = testL ? both || overlaps(t, lc, lh) : inL;
                inR = testR ? both || !inL || overlaps(t, rc, rh) : inR;
            }
            outL[nl] = t;
            outR[nr] = t;
            nl += inL;
            nr += inR;
            wl += inL ? tb.weight : 0;
            wr += inR ? tb.weight : 0;
        }
        l.count = nl;
        r.count = nr;
        const float total = float(l.count) + float(r.count);
        l.share = total > 0.0f ? n.share * (float(l.count) / total) : 0.0f;
        r.share = n.share - l.share;
        l.weight = wl;
        r.weight = wr;
        if (n.weight <= k_ && !lowersCost(n, l, r)) {
            undo(n);
            n.final = true;
            return false;
        }
        store.allocateList(l);
        store.allocateList(r);
        std::copy(outL, outL + nl, l.tris);
        std::copy(outR, outR + nr, r.tris);
        return true;
    }
    static void undo(BuildNode& n) {
        n.axis = kLeafAxis;
        n.plane = 0;
    }
    // The split is kept: n's list goes back to `store`'s pool; returns its chunk's bytes.
    static uint64_t commit(BuildNode& n, NodeStore& store) {
        const uint64_t bytes = n.tris ? ListPool::chunkBytes(n.count) : 0;
        store.releaseList(n);
        return bytes;
    }

private:
    double area(const glm::uvec3& lo, const glm::uvec3& hi) const {
        const double x = double(hi.x - lo.x) * sub_.x, y = double(hi.y - lo.y) * sub_.y, z = double(hi.z - lo.z) * sub_.z;
        return x * y + y * z + z * x;
    }

    bool lowersCost(const BuildNode& n, const BuildNode& l, const BuildNode& r) const {
        const double a = area(n.lo, n.hi);
        if (!(a > 0.0)) return false;
        return refine_ + (area(l.lo, l.hi) * l.weight + area(r.lo, r.hi) * r.weight) / a < double(n.weight);
    }

    void boxOf(const glm::uvec3& lo, const glm::uvec3& hi, glm::dvec3& centre, glm::dvec3& half) const {
        for (int k = 0; k < 3; ++k) {
            const double a = coord(k, lo[k]), b = coord(k, hi[k]);
            centre[k] = 0.5 * (a + b);
            half[k] = 0.5 * (b - a) + eps_[k];
        }
    }

    // True if triangle t meets the plane x_axis = xp in the rectangle [lo1, hi1] x [lo2, hi2] of
    // the other two axes (in axis order); false where it does not or a vertex lies on the plane
    // (left to the SAT). Its crossing is the segment between two edges' crossings, tested
    // against the rectangle on the rectangle's axes and the segment's normal.
    bool crossesFace(uint32_t t, int axis, double xp, double lo1, double hi1, double lo2, double hi2) const {
        const std::array<glm::vec3, 3>& v = ts_.corners[t];
        const int b1 = axis == 0 ? 1 : 0, b2 = axis == 2 ? 1 : 2;
        const double s[3] = {double(v[0][axis]) - xp, double(v[1][axis]) - xp, double(v[2][axis]) - xp};
        const bool neg[3] = {s[0] < 0.0, s[1] < 0.0, s[2] < 0.0};
        if ((s[0] == 0.0) | (s[1] == 0.0) | (s[2] == 0.0) | ((neg[0] == neg[1]) & (neg[1] == neg[2]))) return false;
        // The vertex alone on its side is k; the crossing edges (edge i runs from vertex i to
        // i + 1) are the two at k, taken in edge order.
        const int k = neg[0] == neg[1] ? 2 : (neg[0] == neg[2] ? 1 : 0);
        static constexpr int kFirst[3] = {0, 0, 1}, kSecond[3] = {2, 1, 2};
        double p[2][2];
        for (int e = 0; e < 2; ++e) {
            const int i = e == 0 ? kFirst[k] : kSecond[k], j = i == 2 ? 0 : i + 1;
            const double f = s[i] / (s[i] - s[j]);
            p[e][0] = double(v[i][b1]) + f * (double(v[j][b1]) - double(v[i][b1]));
            p[e][1] = double(v[i][b2]) + f * (double(v[j][b2]) - double(v[i][b2]));
        }
        const bool inRect = (std::min(p[0][0], p[1][0]) <= hi1) & (std::max(p[0][0], p[1][0]) >= lo1) &
                            (std::min(p[0][1], p[1][1]) <= hi2) & (std::max(p[0][1], p[1][1]) >= lo2);
        const double n1 = p[0][1] - p[1][1], n2 = p[1][0] - p[0][0];
        const double c1 = 0.5 * (lo1 + hi1), c2 = 0.5 * (lo2 + hi2);
        const double r = 0.5 * (hi1 - lo1) * std::abs(n1) + 0.5 * (hi2 - lo2) * std::abs(n2);
        return inRect & (std::abs(n1 * (c1 - p[0][0]) + n2 * (c2 - p[0][1])) <= r);
    }

    bool overlaps(uint32_t t, const glm::dvec3& centre, const glm::dvec3& half) const {
        const std::array<glm::vec3, 3>& v = ts_.corners[t];
        return triangleOverlapsBox(centre, half, glm::dvec3(v[0]), glm::dvec3(v[1]), glm::dvec3(v[2]));
    }

    // The candidate plane that best balances bounding-box counts of the triangles with area
    // (header comment).
    uint32_t choosePlane(const BuildNode& n, int axis, SplitScratch& s) const {
        const uint32_t a = n.lo[axis], b = n.hi[axis], width = b - a;
        const uint32_t m = std::min(width - 1, kSplitCandidates);
        s.planes.resize(m);
        const bool all = width - 1 <= kSplitCandidates;
        for (uint32_t j = 0; j < m; ++j)
            s.planes[j] = all ? a + 1 + j : a + uint32_t(uint64_t(j + 1) * width / (kSplitCandidates + 1));
        // loHist[i]: triangles whose box starts above exactly i planes (left of planes >= i);
        // hiHist[i]: triangles whose box ends above exactly i planes (right of planes < i).
        // Candidates at or below lattice plane c: c − a of them when all interior planes are
        // candidates, else the j with a + floor((j + 1)·width / 64) <= c, i.e. (j + 1)·width <
        // 64·(c − a + 1). (The same counts as searching the planes' coordinates.)
        s.loHist.assign(m + 1, 0);
        s.hiHist.assign(m + 1, 0);
        auto planesUpTo = [&](uint32_t c) -> uint32_t {
            if (c <= a) return 0;
            const uint64_t k = c - a;
            if (all) return uint32_t(std::min<uint64_t>(k, m));
            return uint32_t(std::min<uint64_t>(m, ((kSplitCandidates + 1) * (k + 1) - 1) / width));
        };
        for (const uint32_t t : list(n)) {
            const TriangleBox& tb = ts_.box[t];
            if (!tb.weight) continue;
            ++s.loHist[planesUpTo(tb.loPlane[axis])];
            ++s.hiHist[planesUpTo(tb.hiPlane[axis])];
        }
        uint32_t best = s.planes[0];
        uint64_t bestImbalance = ~uint64_t(0), bestDist = ~uint64_t(0);
        uint64_t left = 0, rightEnded = 0;
        const uint64_t total = n.weight, mid2 = uint64_t(a) + b;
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

    const TriangleSet& ts_;
    glm::dvec3 origin_, sub_, eps_;
    uint32_t k_, maxDepth_;
    double refine_;
};

// Depth-first build on a pool of threads below the given leaves: every voxel that wantsSplit and
// weighs at least minWeight is split (the start leaves' lists are kept where keepList is set).
// Returns false (the new nodes incomplete, to be discarded) if a split would pass a budget.
// Nodes live in per-thread stores (stable addresses, store[t] for thread t); idle threads take
// work from a shared stack that busy threads feed while someone is waiting.
bool buildParallel(const Splitter& sp, std::vector<BuildNode*> shared, uint32_t minWeight, unsigned threads,
                   SplitBudget& budget, std::vector<NodeStore>& store) {
    std::mutex mutex;
    std::condition_variable cv;
    unsigned active = 0, waiting = 0;
    std::atomic<unsigned> waitingHint{0};
    std::atomic<bool> abort{false};
    if (store.size() < threads) store.resize(threads);

    // Splits a node and then its left child and so on, handing right children to idle threads.
    auto descend = [&](BuildNode* n, NodeStore& mine, std::vector<BuildNode*>& local, SplitScratch& scratch,
                       SplitBudget::Pending& pending) {
        for (;;) {
            if (n->weight < minWeight || !sp.wantsSplit(*n)) {
                SplitBudget::leafDone(pending, *n);
                return;
            }
            BuildNode* l = mine.addPair();
            BuildNode* r = l + 1;
            const bool kept = sp.split(*n, *l, *r, scratch, mine);
            if (!kept || !budget.addSplit(pending, *n, *l, *r)) {
                if (kept) {  // a budget is passed: the caller discards what this call added
                    Splitter::undo(*n);
                    abort.store(true);
                } else {
                    SplitBudget::leafDone(pending, *n);
                }
                mine.removePair();
                return;
            }
            if (!n->keepList) SplitBudget::release(pending, Splitter::commit(*n, mine));
            n->left = l;
            if (waitingHint.load(std::memory_order_relaxed) != 0) {
                std::lock_guard<std::mutex> lock(mutex);
                shared.push_back(r);
                cv.notify_one();
            } else {
                local.push_back(r);
            }
            n = l;
        }
    };
    auto worker = [&](unsigned t) {
        SplitScratch scratch;
        std::vector<BuildNode*> local;
        SplitBudget::Pending pending;
        for (;;) {
            {
                std::unique_lock<std::mutex> lock(mutex);
                ++waiting;
                waitingHint.store(waiting, std::memory_order_relaxed);
                cv.wait(lock, [&] { return !shared.empty() || active == 0 || abort.load(); });
                --waiting;
                waitingHint.store(waiting, std::memory_order_relaxed);
                if (shared.empty() || abort.load()) {
                    if (!budget.flush(pending)) abort.store(true);
                    cv.notify_all();
                    return;
                }
                // A share of what is there (an extension starts from up to every leaf: one at
                // a time, the lock was most of its time).
                const size_t take = std::clamp<size_t>(shared.size() / (4 * threads), 1, 256);
                local.insert(local.end(), shared.end() - take, shared.end());
                shared.resize(shared.size() - take);
                ++active;
            }
            while (!local.empty() && !abort.load(std::memory_order_relaxed)) {
                BuildNode* n = local.back();
                local.pop_back();
                // The next node and its list, fetched while this one splits: a trial's starts
                // come cold, their lists written in an earlier trial.
                const size_t k = local.size();
                if (k >= 2) __builtin_prefetch(local[k - 2]);
                if (k >= 1) __builtin_prefetch(local[k - 1]->tris);
                descend(n, store[t], local, scratch, pending);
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

namespace {

// The lattice rule (header comment), then the precision cap.
glm::uvec3 latticeFor(const Bounds& sceneBox, const TriangleSet& ts, const AdaptiveBuildOptions& options, bool& capped) {
    const uint32_t cap = std::clamp<uint32_t>(options.maxLatticePerAxis, 1, kAdaptiveMaxLatticePerAxis);
    // Sizes of the triangles with area (bounding box's largest extent): zero-area ones count
    // neither here nor in the density.
    std::vector<float> sizes;
    sizes.reserve(ts.size());
    for (const TriangleBox& tb : ts.box) {
        if (!tb.weight) continue;
        const glm::vec3 e = tb.hi - tb.lo;
        sizes.push_back(std::max({e.x, e.y, e.z}));
    }
    const size_t n = sizes.size();
    glm::uvec3 res = gridResolution(sceneBox, n, options.latticeLambda, cap);
    if (n != 0 && !sceneBox.empty() && options.subVoxelsPerTriangle > 0.0) {
        // Triangle size quantile.
        sizes.erase(std::remove(sizes.begin(), sizes.end(), 0.0f), sizes.end());
        if (!sizes.empty()) {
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
        }
    }
    return capResolutionForPrecision(res, gridRegionBox(sceneBox), capped);
}

}  // namespace

glm::uvec3 adaptiveLatticeResolution(const Scene& scene, const AdaptiveBuildOptions& options, bool* precisionCapped) {
    bool capped = false;
    const glm::uvec3 res =
        latticeFor(scene.localBounds(), classifyTriangles(scene, nullptr, resolveThreads(options.threads)), options, capped);
    if (precisionCapped) *precisionCapped = capped;
    return res;
}

uint64_t adaptiveBuildByteBound(size_t triangles, const AdaptiveBuildOptions& options) {
    const AdaptiveBudgets b = adaptiveBudgets(triangles, options);
    const uint64_t n = triangles;
    const uint64_t perVoxel = BuildBytes::kPerVoxel, perRef = BuildBytes::kPerRef;
    const uint64_t bits = options.expandLayers ? std::max(kExpandBitsMinBytes, kExpandBitsBytesPerTriangle * n) : 0;
    const uint64_t merge =
        options.mergeStepCost > 0.0 ? BuildBytes::kMergePerRef * b.refs + BuildBytes::kMergePerVoxel * b.voxels : 0;
    return BuildBytes::kPerTriangle * n + perVoxel * b.voxels + perRef * b.refs + 4 * options.maxMapSubVoxels + bits +
           merge;
}

AdaptiveBudgets adaptiveBudgets(size_t triangles, const AdaptiveBuildOptions& options) {
    AdaptiveBudgets b;
    b.voxels = std::min<uint64_t>(std::max<uint32_t>(1, options.maxVoxels),
                                  kAdaptiveVoxelsPerTriangle * uint64_t(triangles) + kAdaptiveVoxelFloor);
    b.refs = kAdaptiveRefsPerTriangle * uint64_t(triangles) + kAdaptiveRefFloor;
    return b;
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

    // Calls next = f(c) for the occupied sub-voxels c of that layer, row by row (rows along y
    // for a layer across x, else along x), where `next` is the coordinate along the row to go
    // on from (past the voxel found at c), or kStop to end the scan, which then returns false.
    static constexpr uint32_t kStop = ~0u;
    template <typename F>
    bool forEachOccupied(const glm::uvec3& lo, const glm::uvec3& hi, int axis, F&& f) const {
        auto scanRow = [&](const uint64_t* row, uint32_t a, uint32_t b, auto&& at) {
            for (uint32_t p = nextSet(row, a, b); p < b; p = nextSet(row, p, b)) {
                const uint32_t next = f(at(p));
                if (next == kStop) return false;
                p = std::max(next, p + 1);
                if (p >= b) break;
            }
            return true;
        };
        if (axis == 0) {
            for (uint32_t z = lo.z; z < hi.z; ++z)
                if (!scanRow(&alongY_[rowY(z, lo.x)], lo.y, hi.y, [&](uint32_t p) { return glm::uvec3(lo.x, p, z); }))
                    return false;
        } else if (axis == 1) {
            for (uint32_t z = lo.z; z < hi.z; ++z)
                if (!scanRow(&alongX_[rowX(lo.y, z)], lo.x, hi.x, [&](uint32_t p) { return glm::uvec3(p, lo.y, z); }))
                    return false;
        } else {
            for (uint32_t y = lo.y; y < hi.y; ++y)
                if (!scanRow(&alongX_[rowX(y, lo.z)], lo.x, hi.x, [&](uint32_t p) { return glm::uvec3(p, y, lo.z); }))
                    return false;
        }
        return true;
    }

private:
    static uint32_t words(uint32_t n) { return (n + 63) / 64; }
    // The first set bit of the row in [a, b), or b.
    static uint32_t nextSet(const uint64_t* row, uint32_t a, uint32_t b) {
        if (a >= b) return b;
        uint32_t w = a / 64;
        uint64_t bits = row[w] & (~0ull << (a % 64));
        const uint32_t last = (b - 1) / 64;
        while (bits == 0) {
            if (++w > last) return b;
            bits = row[w];
        }
        return std::min(b, w * 64 + uint32_t(__builtin_ctzll(bits)));
    }
    size_t rowX(uint32_t y, uint32_t z) const { return (size_t(z) * l_.y + y) * wx_; }
    size_t rowY(uint32_t z, uint32_t x) const { return (size_t(x) * l_.z + z) * wy_; }
    // Bits [a, b) of a row, a < b: the words wa..wb they span, the first word's bits from a up and
    // the last word's up to b - 1 (every bit of the words between).
    struct Span {
        uint32_t wa, wb;
        uint64_t first, last;
    };
    static Span span(uint32_t a, uint32_t b) {
        return {a / 64, (b - 1) / 64, ~0ull << (a % 64), ~0ull >> (63 - (b - 1) % 64)};
    }
    static void set(uint64_t* row, uint32_t a, uint32_t b) {
        const Span s = span(a, b);
        if (s.wa == s.wb) {
            row[s.wa] |= s.first & s.last;
            return;
        }
        row[s.wa] |= s.first;
        for (uint32_t w = s.wa + 1; w < s.wb; ++w) row[w] = ~0ull;
        row[s.wb] |= s.last;
    }
    static bool test(const uint64_t* row, uint32_t a, uint32_t b) {
        const Span s = span(a, b);
        if (s.wa == s.wb) return (row[s.wa] & s.first & s.last) != 0;
        if (row[s.wa] & s.first) return true;
        for (uint32_t w = s.wa + 1; w < s.wb; ++w)
            if (row[w]) return true;
        return (row[s.wb] & s.last) != 0;
    }

    glm::uvec3 l_;
    uint32_t wx_, wy_;
    HugeVector<uint64_t> alongX_, alongY_;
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
//     an empty voxel; with the map as well, only the voxels at the layer's occupied sub-voxels
//     are checked (found by scanning the bits, then the map);
//   - otherwise the voxels meeting the layer are found by a range query of the tree started at
//     the deepest node on the voxel's own path whose box holds the layer.
// The checks stop at the first voxel that lists another triangle.
class WalkBoxGrower {
public:
    // What the growth reads of a neighbouring voxel, in an array of their own (expandWalkBoxes):
    // 20 bytes where a voxel has 56. Read from the voxels, the first read of each neighbour was
    // a third of the expansion's time.
    struct Neighbour {
        glm::uvec3 hi;
        uint32_t refStart, refCount;
    };
    static_assert(sizeof(Neighbour) == 20);
    WalkBoxGrower(const AdaptiveGrid& g, const OccupiedBits* bits, const Neighbour* neighbours)
        : g_(g), bits_(bits), nb_(neighbours) {}

    // Voxel v's walk box after `rounds` rounds (the rule above).
    void grow(uint32_t v, uint32_t rounds, glm::uvec3& lo, glm::uvec3& hi) {
        v_ = v;
        empty_ = g_.voxels[v].refCount == 0;
        depth_ = ~0u;
        lastListed_ = ~0u;
        lo = g_.voxels[v].lo;
        hi = g_.voxels[v].hi;
        uint32_t dead = 0;  // faces that failed: bit 2·axis + positive
        for (uint32_t r = 0; r < rounds && dead != 0x3F; ++r)
            for (int axis = 0; axis < 3; ++axis)
                for (int positive = 0; positive < 2; ++positive) {
                    const uint32_t bit = 1u << (2 * axis + positive);
                    if (dead & bit) continue;
                    if (positive ? hi[axis] >= g_.lattice[axis] : lo[axis] == 0) {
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

private:
    // Voxel w lists only triangles v lists.
    bool listed(uint32_t w) const {
        const Neighbour& a = nb_[w];
        const Neighbour& b = nb_[v_];
        if (a.refCount == 0) return true;
        if (a.refCount > b.refCount) return false;
        const auto ab = g_.refs.begin() + a.refStart, bb = g_.refs.begin() + b.refStart;
        return std::includes(bb, bb + b.refCount, ab, ab + a.refCount);  // refs ascend within a voxel
    }

    // Every voxel meeting the layer [lo, hi) across `axis` lists only v's triangles.
    bool layerListed(const glm::uvec3& lo, const glm::uvec3& hi, int axis) {
        if (bits_) {
            if (!bits_->any(lo, hi, axis)) return true;
            if (empty_) return false;
            if (g_.hasMap()) return occupiedListed(lo, hi, axis);
        }
        return treeListed(lo, hi);
    }

    // With the bits and the map: only the voxels at the layer's occupied sub-voxels.
    bool occupiedListed(const glm::uvec3& lo, const glm::uvec3& hi, int axis) {
        const int along = axis == 0 ? 1 : 0;
        return bits_->forEachOccupied(lo, hi, axis, [&](const glm::uvec3& c) {
            const uint32_t w = g_.lookupMap(c);
            if (w != lastListed_ && !listed(w)) return OccupiedBits::kStop;
            lastListed_ = w;
            return nb_[w].hi[along];
        });
    }

    // Through the tree: a range query from the deepest node on v's own path whose box holds the
    // layer, each voxel meeting it visited once.
    bool treeListed(const glm::uvec3& lo, const glm::uvec3& hi) {
        if (depth_ == ~0u) findPath();
        uint32_t j = depth_;
        while (!(glm::all(glm::greaterThanEqual(lo, path_[j].lo)) && glm::all(glm::lessThanEqual(hi, path_[j].hi)))) --j;
        uint32_t stack[kAdaptiveMaxTreeDepth + 2];
        uint32_t top = 0;
        stack[top++] = path_[j].node;
        while (top != 0) {
            uint32_t n = stack[--top];
            for (;;) {
                const AdaptiveNode node = g_.tree[n];
                const uint32_t axis = node.axisPlane & 3u;
                if (axis == kLeafAxis) {
                    if (!listed(node.right)) return false;
                    break;
                }
                const uint32_t plane = node.axisPlane >> 2;
                const bool left = lo[axis] < plane, right = hi[axis] > plane;
                if (left && right) stack[top++] = node.right;
                n = left ? n + 1 : node.right;
            }
        }
        return true;
    }

    // The path from the root to v's leaf, with the node boxes.
    void findPath() {
        depth_ = 0;
        path_[0] = {0, glm::uvec3(0), g_.lattice};
        const glm::uvec3 at = g_.voxels[v_].lo;
        for (;;) {
            const NodeBox& e = path_[depth_];
            const AdaptiveNode node = g_.tree[e.node];
            const uint32_t axis = node.axisPlane & 3u;
            if (axis == kLeafAxis) break;
            const uint32_t plane = node.axisPlane >> 2;
            NodeBox c = e;
            if (at[axis] < plane) {
                c.node = e.node + 1;
                c.hi[axis] = plane;
            } else {
                c.node = node.right;
                c.lo[axis] = plane;
            }
            path_[++depth_] = c;
        }
    }

    const AdaptiveGrid& g_;
    const OccupiedBits* bits_;
    const Neighbour* nb_;
    uint32_t v_ = 0;
    bool empty_ = false;
    uint32_t depth_ = ~0u;       // of path_, ~0u until found (on first use)
    uint32_t lastListed_ = ~0u;  // the last voxel found listing only v's triangles
    NodeBox path_[kAdaptiveMaxTreeDepth + 1];
};

void expandWalkBoxes(AdaptiveGrid& g, uint32_t rounds, unsigned threads, const OccupiedBits* bits) {
    HugeVector<WalkBoxGrower::Neighbour> neighbours(g.voxels.size());
    parallelChunks(g.voxels.size(), 4096, threads, [&](size_t begin, size_t end) {
        for (size_t v = begin; v < end; ++v) {
            const AdaptiveVoxel& x = g.voxels[v];
            neighbours[v] = {x.hi, x.refStart, x.refCount};
        }
    });
    // Chunks are taken in turn (big empty voxels cost far more than small ones); each voxel's
    // walk box is written in place, as growth reads only the voxels' own boxes and lists.
    parallelChunks(g.voxels.size(), 64, threads, [&](size_t begin, size_t end) {
        WalkBoxGrower grower(g, bits, neighbours.data());
        for (size_t v = begin; v < end; ++v) {
            glm::uvec3 lo, hi;
            grower.grow(uint32_t(v), rounds, lo, hi);
            g.voxels[v].walkLo = lo;
            g.voxels[v].walkHi = hi;
        }
    });
}

}  // namespace

namespace {

// Step 2: the region box (the uniform grid's), the lattice (capped for precision) and the
// insertion enlargement: max(cellEnlargement sub-voxels, enlargementUlps ulps of the largest
// coordinate), by default 1e-4 and kInsertionUlps.
void layLattice(AdaptiveGrid& g, const Bounds& sceneBox, const TriangleSet& ts, const AdaptiveBuildOptions& options) {
    g.box = gridRegionBox(sceneBox);
    g.lattice = latticeFor(sceneBox, ts, options, g.stats.precisionCapped);
    g.subSize = (g.box.hi - g.box.lo) / glm::vec3(g.lattice);
    const double magnitude = coordinateMagnitude(g.box);
    for (int k = 0; k < 3; ++k)
        g.enlarge[k] = std::max(options.cellEnlargement * double(g.subSize[k]), floatUlps(magnitude, options.enlargementUlps));
}

// The split tree while it is built: the root and the nodes below it.
struct SplitTree {
    BuildNode root;
    HugeVector<uint32_t> sceneIndex;  // the lists' split-phase numbers -> scene indices (TriangleSet)
    std::vector<NodeStore> store;
    uint64_t bytes = 0;          // held at the end of the phase (SplitBudget)
    uint64_t voxels = 0, refs = 0;  // its leaves and their lists' references (SplitBudget's counts)
    uint64_t peakBytes = 0;      // held at most during the phase
    bool budgetLimited = false;  // a voxel or reference budget stopped splitting
};

// Over a budget: the tree grown by thresholds (splitVoxels). The tree so far is S(fits) for the
// last threshold that fitted; a trial extends it from its leaves to S(w), w < fits, on the
// threads, and is kept or undone.
class ThresholdSearch {
public:
    ThresholdSearch(SplitTree& t, const Splitter& sp, SplitBudget& budget, unsigned threads,
                    const std::function<void(const SplitBudget&)>& throwIfOverBytes)
        : t_(t), sp_(sp), budget_(budget), threads_(threads), throwIfOverBytes_(throwIfOverBytes) {
        if (sp_.wantsSplit(t.root)) leaves_.push_back({&t.root, t.root.weight});
    }

    // The leaves that want a split and weigh at least w, in depth-first order (the starts of
    // the next trial), and the heaviest of the others that want one (0 if none). After a trial
    // that was kept, the leaves are brought up to date on the way, on the threads: the leaves
    // that split give their lists up, the leaves below them take their places, and those that
    // want no split leave for good (nothing changes their weight or box). Only the last kept
    // trial's starts can have split, those of weight `splitFrom_` and more: the others are
    // passed on by their weights without a visit to their nodes (which, scattered over the
    // stores, cost a cache miss each).
    uint32_t collectStarts(uint32_t w) {
        const unsigned parts = leaves_.size() < 4096 ? 1 : threads_;
        parts_.resize(parts);
        parallelRanges(leaves_.size(), parts, [&](unsigned t, size_t begin, size_t end) {
            Part& part = parts_[t];
            part.leaves.clear();
            part.starts.clear();
            part.heaviestBelow = 0;
            auto keep = [&](const Leaf& m) {
                part.leaves.push_back(m);
                if (m.weight >= w) part.starts.push_back(m.node);
                else part.heaviestBelow = std::max(part.heaviestBelow, m.weight);
            };
            auto visit = [&](BuildNode* m) {
                if (sp_.wantsSplit(*m)) keep({m, m->weight});
            };
            std::vector<BuildNode*>& stack = part.stack;
            for (size_t i = begin; i < end; ++i) {
                if (leaves_[i].weight < splitFrom_) {
                    keep(leaves_[i]);
                    continue;
                }
                BuildNode* n = leaves_[i].node;
                if (!n->left) {
                    visit(n);
                    continue;
                }
                budget_.released(Splitter::commit(*n, t_.store[t]));
                stack.assign(1, n);
                while (!stack.empty()) {
                    BuildNode* m = stack.back();
                    stack.pop_back();
                    if (m->left) {
                        stack.push_back(m->right());
                        stack.push_back(m->left);
                    } else {
                        visit(m);
                    }
                }
            }
        });
        leaves_.clear();
        starts_.clear();
        uint32_t heaviestBelow = 0;
        for (const Part& part : parts_) {
            leaves_.insert(leaves_.end(), part.leaves.begin(), part.leaves.end());
            starts_.insert(starts_.end(), part.starts.begin(), part.starts.end());
            heaviestBelow = std::max(heaviestBelow, part.heaviestBelow);
        }
        splitFrom_ = kNone;
        return heaviestBelow;
    }
    bool noStarts() const { return starts_.empty(); }

    // Extends the tree from the collected starts to S(w); false (and the tree as it was) if that
    // passes a budget. The starts keep their lists until the next collectStarts.
    bool extend(uint32_t w) {
        const SplitBudget::Counts before = budget_.counts();
        marks_.clear();
        for (const NodeStore& st : t_.store) marks_.push_back(st.size());
        for (BuildNode* n : starts_) n->keepList = true;
        const bool extended = buildParallel(sp_, starts_, w, threads_, budget_, t_.store);
        t_.peakBytes = std::max(t_.peakBytes, budget_.bytes());
        for (BuildNode* n : starts_) n->keepList = false;
        if (!extended) {
            throwIfOverBytes_(budget_);
            for (BuildNode* n : starts_) {
                if (n->left) Splitter::undo(*n);
                n->left = nullptr;
            }
            for (size_t i = 0; i < marks_.size(); ++i) t_.store[i].truncate(marks_[i]);
            budget_.restore(before);
            return false;
        }
        splitFrom_ = w;
        return true;
    }

    // The budget's rest to the collected starts (the leaves of weight w and more, w the last
    // collected for), in depth-first leaf order (their children of that weight right after
    // them), one split at a time up to the first that would pass a budget. Returns true if none
    // did: the tree is then S(w).
    bool fill(uint32_t w) {
        SplitScratch scratch;
        NodeStore& st = t_.store[0];
        stack_.assign(starts_.rbegin(), starts_.rend());
        while (!stack_.empty()) {
            BuildNode* n = stack_.back();
            stack_.pop_back();
            if (n->weight < w || !sp_.wantsSplit(*n)) continue;
            BuildNode* l = st.addPair();
            BuildNode* r = l + 1;
            const bool kept = sp_.split(*n, *l, *r, scratch, st);
            if (!kept || !budget_.tryAdd(*n, *l, *r)) {
                st.removePair();
                if (!kept) continue;  // refinement rejected: n stays a leaf
                Splitter::undo(*n);
                return false;
            }
            t_.peakBytes = std::max(t_.peakBytes, budget_.bytes());
            throwIfOverBytes_(budget_);
            budget_.released(Splitter::commit(*n, st));
            n->left = l;
            stack_.push_back(r);
            stack_.push_back(l);
        }
        splitFrom_ = w;
        return true;
    }

private:
    struct Leaf {
        BuildNode* node;
        uint32_t weight;
    };
    struct Part {  // one thread's share of collectStarts
        std::vector<Leaf> leaves;
        std::vector<BuildNode*> starts, stack;
        uint32_t heaviestBelow = 0;
    };
    static constexpr uint32_t kNone = ~0u;
    SplitTree& t_;
    const Splitter& sp_;
    SplitBudget& budget_;
    unsigned threads_;
    const std::function<void(const SplitBudget&)>& throwIfOverBytes_;
    std::vector<Leaf> leaves_;  // those that want a split, depth first
    std::vector<BuildNode*> starts_, stack_;
    std::vector<Part> parts_;
    uint32_t splitFrom_ = kNone;  // the last kept trial's threshold, until the leaves are brought up to date
    std::vector<size_t> marks_;
};

// Where the voxel or reference count reaches `limit`, from two trees that fitted, (w1, y1) and
// (w2, y2) with w1 > w2, the count taken as a power of 1/W (0: no prediction).
double predictedThreshold(double w1, double y1, double w2, double y2, double limit) {
    const double k = std::log(y2 / y1) / std::log(w1 / w2);
    return k > 1e-3 && y2 < limit ? w2 * std::pow(y2 / limit, 1.0 / k) : 0.0;
}

// The thresholds the search tries (splitVoxels): S(fails) passes a budget (or, after a
// forecast, is the unlimited tree); S(fits) fits. Halve the threshold until a tree passes a
// budget, then bisect (geometrically); where the last two trees predict the budgets' threshold
// inside that step, try 10 % above it (a failed trial is lost work; at most kPredictedRun times
// in a row, so the halving and the bisection bound the trials), or, once nearly full, one below
// the last.
class ThresholdSteps {
public:
    struct Step {
        uint32_t w;
        bool predicted, nearlyFull;
    };
    ThresholdSteps(const AdaptiveBudgets& budgets, uint32_t fails, uint32_t fits, uint32_t rootRefs)
        : budgets_(budgets), fails_(fails), fits_(fits), last_{double(fits), 1.0, double(rootRefs)}, before_(last_) {}

    bool done() const { return fits_ - fails_ <= 1; }
    uint32_t fits() const { return fits_; }
    uint32_t fails() const { return fails_; }

    Step next() const {
        double mid = failed_ ? std::sqrt(double(fails_) * double(fits_)) : 0.5 * double(fits_);
        Step step{0, false, false};
        if (predictedRun_ < kPredictedRun && before_.w > last_.w) {
            // Below 70 % of both budgets, aim at 85 %: a long extrapolation errs most, and a
            // trial that passes a budget is lost where one that stops short only costs the next.
            const double vb = double(budgets_.voxels), rb = double(budgets_.refs);
            const double used = std::max(last_.voxels / vb, last_.refs / rb);
            const double aim = used < 0.7 ? 0.85 : 1.0;
            const double predicted = std::max(predictedThreshold(before_.w, before_.voxels, last_.w, last_.voxels, aim * vb),
                                              predictedThreshold(before_.w, before_.refs, last_.w, last_.refs, aim * rb));
            if (1.1 * predicted > mid) {
                mid = std::ceil(1.1 * predicted);
                step.predicted = true;
            }
            // Within 2 % of a budget, the next threshold down is all that may still fit.
            if (last_.refs >= 0.98 * rb || last_.voxels >= 0.98 * vb) {
                mid = double(fits_ - 1);
                step.predicted = step.nearlyFull = true;
            }
        }
        step.w = std::clamp(uint32_t(mid), fails_ + 1, fits_ - 1);
        return step;
    }
    // No leaf below S(fits) weighs more than `heaviest`: S(v) is S(fits) for every v above it.
    void noneAbove(uint32_t heaviest) { fits_ = std::max(fails_ + 1, heaviest + 1); }
    void taken(const Step& step) { predictedRun_ = step.predicted ? predictedRun_ + 1 : 0; }
    void passed(uint32_t w) {
        fails_ = w;
        failed_ = true;
    }
    void fitted(uint32_t w, double voxels, double refs) {
        fits_ = w;
        before_ = last_;
        last_ = {double(w), voxels, refs};
    }

private:
    static constexpr int kPredictedRun = 6;
    struct Fitted {  // a tree that fitted: threshold, voxels, references
        double w, voxels, refs;
    };
    AdaptiveBudgets budgets_;
    uint32_t fails_, fits_;
    Fitted last_, before_;  // the last two trees that fitted
    bool failed_ = false;
    int predictedRun_ = 0;  // trials in a row at a predicted threshold
};

// Step 3: splits. Every voxel that wants a split is split, depth first on the threads. If a
// budget would be passed on the way, the tree is built again as S(W) for the smallest weight
// threshold W whose tree fits the budgets (S(W): every voxel weighing at least W that wants a
// split is split). S(W) grows as W falls and each split depends only on its voxel, so W is found
// by search (halving W from the root's weight until a tree passes a budget, then bisection),
// each trial extending the last tree that fitted from its leaves (in parallel) and discarding
// the extension if it passes a budget. Then voxels of weight W - 1 are split in leaf order up to
// the budget (within 2 % of a budget that fill is itself the trial at W - 1: one that stops at
// the budget shows that S(W - 1) does not fit). The result never depends on the threads or the
// trials.
void splitVoxels(SplitTree& t, const Splitter& sp, const TriangleSet& ts, const AdaptiveGrid& g,
                 const AdaptiveBuildOptions& options, uint64_t heldBytes, unsigned threads) {
    const AdaptiveBudgets budgets = adaptiveBudgets(ts.size(), options);
    // One store a thread from the start (a trial's marks then cover every node it adds); the
    // root's list in the first one's pool. Returns the list's bytes.
    auto makeRoot = [&]() -> uint64_t {
        t.store.clear();
        t.store.resize(std::max(threads, 1u));
        t.root = BuildNode{};
        t.root.lo = glm::uvec3(0);
        t.root.hi = g.lattice;
        t.root.count = uint32_t(ts.listed.size());
        t.store[0].allocateList(t.root);
        std::copy(ts.listed.begin(), ts.listed.end(), t.root.tris);
        for (uint32_t i : ts.listed) t.root.weight += ts.box[i].weight;
        return ListPool::chunkBytes(t.root.count);
    };
    const std::function<void(const SplitBudget&)> throwIfOverBytes = [&](const SplitBudget& budget) {
        if (budget.overBytes() && !budget.overCounts())
            throwBuildLimit("adaptive grid build", options.maxBuildBytes,
                            "splitting voxels (" + std::to_string(budget.voxels()) + " voxels, " +
                                std::to_string(budget.refs()) + " references so far)");
    };
    bool forecastOnly = false;  // the first attempt was given up on its forecast, not a budget
    {
        const uint64_t rootBytes = makeRoot();
        SplitBudget budget(budgets.voxels, budgets.refs, options.maxBuildBytes, heldBytes + rootBytes, t.root.count);
        budget.forecast(options.budgetForecast);
        const bool fits = buildParallel(sp, {&t.root}, 0, threads, budget, t.store);
        t.bytes = t.peakBytes = budget.bytes();
        t.voxels = budget.voxels();
        t.refs = budget.refs();
        if (fits) return;
        throwIfOverBytes(budget);
        forecastOnly = budget.forecastFailed() && !budget.overCounts();
    }
    const uint64_t rootBytes = makeRoot();
    SplitBudget budget(budgets.voxels, budgets.refs, options.maxBuildBytes, heldBytes + rootBytes, t.root.count);
    ThresholdSearch search(t, sp, budget, threads, throwIfOverBytes);
    ThresholdSteps steps(budgets, sp.splitFloor() - (forecastOnly ? 1 : 0), t.root.weight + 1, t.root.count);
    bool filled = false;  // the final fill ran as the last trial
    while (!steps.done()) {
        const ThresholdSteps::Step step = steps.next();
        const uint32_t heaviestBelow = search.collectStarts(step.w);
        if (search.noStarts()) {  // S(v) is S(fits) for every v above the heaviest leaf left
            steps.noneAbove(heaviestBelow);
            continue;
        }
        steps.taken(step);
        if (step.nearlyFull && step.w == steps.fits() - 1) {
            // The fill at w is the trial: where it stops at a budget, S(w) does not fit (its
            // splits include those made), so the tree is the final one; else it is S(w).
            if (!search.fill(step.w)) {
                steps.passed(step.w);
                filled = true;
                break;
            }
        } else if (!search.extend(step.w)) {
            steps.passed(step.w);
            continue;
        }
        steps.fitted(step.w, double(budget.voxels()), double(budget.refs()));
    }
    const uint32_t fits = steps.fits(), fails = steps.fails();
    if (!filled) {
        search.collectStarts(fits - 1);
        search.fill(fits - 1);
    }
    t.bytes = budget.bytes();
    t.voxels = budget.voxels();
    t.refs = budget.refs();
    t.budgetLimited = fails >= sp.splitFloor();
}

// Before step 4: what the split tree and the output arrays hold together (the leaves' voxels,
// tree nodes and references), against the byte limit. Returns it.
uint64_t checkOutputFits(const SplitTree& t, uint64_t limit) {
    const uint64_t bytes = t.bytes + BuildBytes::kPerOutputVoxel * t.voxels + 4 * t.refs;
    if (overBuildLimit(bytes, limit))
        throwBuildLimit("adaptive grid build", limit,
                        std::to_string(t.voxels) + " voxels and " + std::to_string(t.refs) + " references (" +
                            mebibytes(bytes) + ")");
    return bytes;
}

// Lists up to this long are sorted by rank in flattenTree (measured best of 0, 16 and 32).
constexpr uint32_t kRankSortMax = 32;
constexpr size_t kAhead = 8;  // flattenTree's prefetch distance, in leaves

// Step 4: flatten the tree depth first (left subtree right after its parent, the right child's
// index patched in once it is emitted); leaves become voxels in that order, taking their lists
// as scene indices, ascending. Returns the tree depth.
uint32_t flattenTree(AdaptiveGrid& g, SplitTree& t, unsigned threads) {
    struct Pending {
        BuildNode* node;
        uint32_t parent;  // tree index whose `right` is this node, or ~0u
        uint32_t depth;
    };
    size_t nodes = 1;
    for (const NodeStore& d : t.store) nodes += d.size();
    g.tree.reserve(nodes);
    std::vector<Pending> stack{{&t.root, ~0u, 0}};
    std::vector<BuildNode*> leaves;
    std::vector<uint64_t> leafStart;  // each leaf's first reference
    leaves.reserve(nodes / 2 + 1);
    leafStart.reserve(nodes / 2 + 1);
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
            leafStart.push_back(totalRefs);
            totalRefs += v.count;
            depth = std::max(depth, p.depth);
        } else {
            g.tree.push_back({v.axis | (v.plane << 2), 0});
            stack.push_back({v.right(), index, p.depth + 1});
            stack.push_back({v.left, ~0u, p.depth + 1});
        }
    }
    if (totalRefs > 0xFFFFFFFFull) throw Error("adaptive grid build: references exceed 2^32-1");
    // Voxels with their reference ranges in leaf order and their lists, written on the threads
    // (which so take the arrays' first-touch page faults: resize leaves them unwritten). The
    // lists are freed with the tree, on this thread: freed on the copying threads (most were
    // allocated on others) they took longer.
    g.voxels.resize(leaves.size());
    g.refs.resize(totalRefs);
    parallelChunks(leaves.size(), 1024, threads, [&](size_t begin, size_t end) {
        for (size_t vi = begin; vi < end; ++vi) {
            // The leaves and their lists lie scattered over the stores and pools: each was a
            // cache miss, most of this loop's time, until fetched a few leaves ahead.
            if (vi + 2 * kAhead < end) __builtin_prefetch(leaves[vi + 2 * kAhead]);
            if (vi + kAhead < end) __builtin_prefetch(leaves[vi + kAhead]->tris);
            const BuildNode& b = *leaves[vi];
            AdaptiveVoxel& v = g.voxels[vi];
            v.lo = v.walkLo = b.lo;
            v.hi = v.walkHi = b.hi;
            v.refStart = uint32_t(leafStart[vi]);
            v.refCount = b.count;
            uint32_t* out = g.refs.data() + leafStart[vi];
            if (b.count <= kRankSortMax) {
                // Short lists by rank (their entries differ): branch-free, where a comparison
                // sort's branches on scattered indices mispredicted about half the time.
                uint32_t in[kRankSortMax];
                for (uint32_t i = 0; i < b.count; ++i) in[i] = t.sceneIndex[b.tris[i]];
                for (uint32_t i = 0; i < b.count; ++i) {
                    uint32_t rank = 0;
                    for (uint32_t j = 0; j < b.count; ++j) rank += in[j] < in[i];
                    out[rank] = in[i];
                }
            } else {
                for (size_t i = 0; i < b.count; ++i) out[i] = t.sceneIndex[b.tris[i]];
                std::sort(out, out + b.count);
            }
        }
    });
    t.store.clear();
    return depth;
}

// Step 5: the per-sub-voxel map (voxel index per sub-voxel, x fastest), written by voxels on
// the threads (voxels tile the lattice: each entry is written once).
void buildVoxelMap(AdaptiveGrid& g, unsigned threads) {
    g.voxelMap.resize(g.latticeCount());
    parallelChunks(g.voxels.size(), 256, threads, [&](size_t begin, size_t end) {
        for (size_t vi = begin; vi < end; ++vi) {
            const AdaptiveVoxel& b = g.voxels[vi];
            for (uint32_t z = b.lo.z; z < b.hi.z; ++z)
                for (uint32_t y = b.lo.y; y < b.hi.y; ++y) {
                    const uint32_t row = g.latticeIndex({0, y, z});
                    std::fill(g.voxelMap.begin() + row + b.lo.x, g.voxelMap.begin() + row + b.hi.x, uint32_t(vi));
                }
        }
    });
}

// Step 5b: voxel merging (AdaptiveBuildOptions::mergeStepCost; hagrid's merge, Pérard-Gayot et
// al. 2017). Passes along x, y, z in turn until three in a row merge nothing (or kMergePasses):
// along the pass's axis, voxels whose +axis face is exactly a neighbour's -axis face (the same
// extent on the other two axes) form runs; each run is merged greedily from its lower end while
// the merged box's surface-area cost A·(n + s) (A its surface area, n its triangles, s the step
// priced in triangle tests) stays at or below the sum of its parts'. A merged voxel lists the union
// of its parts' lists (ascending) and its box is their union; at the end the tree's leaves and the
// map's entries name the voxel their sub-voxels now belong to (several leaves may name one voxel).
// Sequential, so the result does not depend on the threads. Returns the voxels removed.
class VoxelMerger {
public:
    static constexpr uint32_t kMergePasses = 9;
    // Bytes a pass may hold beyond the grid: the merged lists and the rebuilt references (each at
    // most the references there are), the per-voxel scratch and the rebuilt voxels.
    static uint64_t passBytes(uint64_t voxels, uint64_t refs) {
        return BuildBytes::kMergePerRef * refs + (BuildBytes::kMergePerVoxel - 4) * voxels;
    }

    VoxelMerger(AdaptiveGrid& g, double stepCost) : g_(g), step_(stepCost), groupOf_(g.voxels.size()) {
        for (uint32_t v = 0; v < groupOf_.size(); ++v) groupOf_[v] = v;
    }

    // held: what the build holds now; passes stop where one would pass `limit`.
    uint32_t run(uint64_t held, uint64_t limit, uint64_t& peak) {
        const size_t before = g_.voxels.size();
        held += 4 * groupOf_.size();
        uint32_t idle = 0;
        for (uint32_t pass = 0; pass < kMergePasses && idle < 3; ++pass) {
            const uint64_t extra = passBytes(g_.voxels.size(), g_.refs.size());
            if (overBuildLimit(held + extra, limit)) break;
            peak = std::max(peak, held + extra);
            idle = mergeAlong(int(pass % 3)) ? 0 : idle + 1;
        }
        if (g_.voxels.size() == before) return 0;
        // Leaves and map entries to the merged voxels.
        for (AdaptiveNode& n : g_.tree)
            if ((n.axisPlane & 3u) == kLeafAxis) n.right = groupOf_[n.right];
        for (uint32_t& m : g_.voxelMap) m = groupOf_[m];
        return uint32_t(before - g_.voxels.size());
    }

private:
    double area(const glm::uvec3& lo, const glm::uvec3& hi) const {
        const double x = double(hi.x - lo.x) * g_.subSize.x, y = double(hi.y - lo.y) * g_.subSize.y,
                     z = double(hi.z - lo.z) * g_.subSize.z;
        return x * y + y * z + z * x;
    }
    double cost(const glm::uvec3& lo, const glm::uvec3& hi, size_t n) const { return area(lo, hi) * (double(n) + step_); }
    // The voxel (as merged so far) holding lattice coordinate c: leaves and map still name the
    // voxels the splits made.
    uint32_t lookup(const glm::uvec3& c) const { return groupOf_[g_.lookup(c)]; }

    // out = a ∪ [b, e) (both ascending), unless it would hold more than `cap`: then false.
    static bool boundedUnion(const std::vector<uint32_t>& a, HugeVector<uint32_t>::const_iterator b,
                             HugeVector<uint32_t>::const_iterator e, size_t cap, std::vector<uint32_t>& out) {
        out.clear();
        auto i = a.begin();
        while (i != a.end() || b != e) {
            if (out.size() >= cap) return false;
            if (b == e || (i != a.end() && *i < *b)) out.push_back(*i++);
            else if (i == a.end() || *b < *i) out.push_back(*b++);
            else {
                out.push_back(*i++);
                ++b;
            }
        }
        return true;
    }

    // One pass along `axis`; false if nothing merged.
    bool mergeAlong(int axis) {
        const size_t n = g_.voxels.size();
        const int b1 = axis == 0 ? 1 : 0, b2 = axis == 2 ? 1 : 2;
        // next[v]: the voxel across v's +axis face where that face is exactly its -axis face.
        std::vector<uint32_t>& next = next_;
        std::vector<uint8_t>& hasPrev = hasPrev_;
        next.assign(n, ~0u);
        hasPrev.assign(n, 0);
        for (uint32_t v = 0; v < n; ++v) {
            const AdaptiveVoxel& a = g_.voxels[v];
            if (a.hi[axis] >= g_.lattice[axis]) continue;
            glm::uvec3 c = a.lo;
            c[axis] = a.hi[axis];
            const uint32_t w = lookup(c);
            const AdaptiveVoxel& b = g_.voxels[w];
            if (b.lo[axis] != a.hi[axis] || b.lo[b1] != a.lo[b1] || b.hi[b1] != a.hi[b1] || b.lo[b2] != a.lo[b2] ||
                b.hi[b2] != a.hi[b2])
                continue;
            next[v] = w;
            hasPrev[w] = 1;
        }
        // Runs from their lower ends; merged groups' lists into `merged`, their boxes into `groups`.
        std::vector<Group>& groups = groups_;
        std::vector<uint32_t>& head = head_;              // per voxel: the first voxel of its group
        std::vector<uint32_t>& groupIndex = groupIndex_;  // per group head of several voxels: its Group
        HugeVector<uint32_t>& merged = merged_;
        std::vector<uint32_t>& list = list_;
        std::vector<uint32_t>& trial = trial_;
        groups.clear();
        head.assign(n, ~0u);
        groupIndex.assign(n, ~0u);
        merged.clear();
        auto refsOf = [&](uint32_t v) {
            const AdaptiveVoxel& x = g_.voxels[v];
            return std::make_pair(g_.refs.begin() + x.refStart, g_.refs.begin() + x.refStart + x.refCount);
        };
        for (uint32_t v = 0; v < n; ++v) {
            if (hasPrev[v] || next[v] == ~0u) continue;
            uint32_t first = v, members = 1;
            glm::uvec3 lo = g_.voxels[v].lo, hi = g_.voxels[v].hi;
            list.assign(refsOf(v).first, refsOf(v).second);
            double c = cost(lo, hi, list.size());
            auto close = [&] {
                if (members > 1) {
                    groupIndex[first] = uint32_t(groups.size());
                    groups.push_back({lo, hi, merged.size(), uint32_t(list.size())});
                    merged.insert(merged.end(), list.begin(), list.end());
                }
            };
            head[v] = v;
            for (uint32_t w = next[v]; w != ~0u; w = next[w]) {
                const AdaptiveVoxel& b = g_.voxels[w];
                const auto [wb, we] = refsOf(w);
                glm::uvec3 mhi = hi;
                mhi[axis] = b.hi[axis];
                const double cw = cost(b.lo, b.hi, b.refCount);
                // The merged list may hold at most `most` triangles (a little more, against
                // rounding: the exact test below decides); the union stops once past it.
                const double most = (c + cw) / area(lo, mhi) - step_;
                const size_t cap = most < 0.0 ? 0 : size_t(std::min(most * (1.0 + 1e-9) + 1.0, 4294967296.0));
                const bool fits = std::max(list.size(), size_t(b.refCount)) <= cap && boundedUnion(list, wb, we, cap, trial);
                if (fits && cost(lo, mhi, trial.size()) <= c + cw) {
                    const double cm = cost(lo, mhi, trial.size());
                    list.swap(trial);
                    hi = mhi;
                    c = cm;
                    ++members;
                } else {
                    close();
                    first = w;
                    members = 1;
                    lo = b.lo;
                    hi = b.hi;
                    list.assign(wb, we);
                    c = cw;
                }
                head[w] = first;
            }
            close();
        }
        if (groups.empty()) return false;
        // The voxels again, each group in the place of its first voxel, lists in voxel order.
        std::vector<uint32_t>& newIndex = newIndex_;
        newIndex.assign(n, ~0u);
        uint32_t count = 0;
        uint64_t refs = 0;
        for (uint32_t v = 0; v < n; ++v) {
            const uint32_t h = head[v] == ~0u ? v : head[v];
            if (h != v) continue;
            newIndex[v] = count++;
            refs += groupIndex[v] != ~0u ? groups[groupIndex[v]].count : g_.voxels[v].refCount;
        }
        for (uint32_t v = 0; v < n; ++v) newIndex[v] = newIndex[head[v] == ~0u ? v : head[v]];
        // Into the buffers the pass before left (no fresh memory a pass).
        HugeVector<AdaptiveVoxel>& voxels = spareVoxels_;
        HugeVector<uint32_t>& out = spareRefs_;
        voxels.resize(count);
        out.resize(refs);
        uint64_t at = 0;
        for (uint32_t v = 0; v < n; ++v) {
            if ((head[v] == ~0u ? v : head[v]) != v) continue;
            AdaptiveVoxel& x = voxels[newIndex[v]];
            const uint32_t gi = groupIndex[v];
            if (gi != ~0u) {
                const Group& gr = groups[gi];
                x.lo = gr.lo;
                x.hi = gr.hi;
                x.refCount = gr.count;
                std::copy(merged.begin() + gr.start, merged.begin() + gr.start + gr.count, out.begin() + at);
            } else {
                x = g_.voxels[v];
                const auto [b, e] = refsOf(v);
                std::copy(b, e, out.begin() + at);
            }
            x.refStart = uint32_t(at);
            x.walkLo = x.lo;
            x.walkHi = x.hi;
            at += x.refCount;
        }
        for (uint32_t& o : groupOf_) o = newIndex[o];
        g_.voxels.swap(voxels);
        g_.refs.swap(out);
        return true;
    }

    struct Group {
        glm::uvec3 lo, hi;
        uint64_t start;
        uint32_t count;
    };

    AdaptiveGrid& g_;
    double step_;
    std::vector<uint32_t> groupOf_;  // voxel of the splits -> voxel now
    // A pass's scratch, kept from pass to pass.
    std::vector<uint32_t> next_, head_, groupIndex_, newIndex_, list_, trial_;
    std::vector<uint8_t> hasPrev_;
    std::vector<Group> groups_;
    HugeVector<uint32_t> merged_, spareRefs_;
    HugeVector<AdaptiveVoxel> spareVoxels_;
};

// Step 7: statistics.
void fillStats(AdaptiveGrid& g, size_t numTris, uint32_t depth) {
    AdaptiveStats& s = g.stats;
    uint32_t grown = 0;
    double ratio = 0.0;
    for (const AdaptiveVoxel& v : g.voxels) {
        const glm::dvec3 own(v.hi - v.lo), walk(v.walkHi - v.walkLo);
        grown += v.walkLo != v.lo || v.walkHi != v.hi;
        ratio += (walk.x * walk.y * walk.z) / (own.x * own.y * own.z);
    }
    s.expandedVoxels = g.voxels.empty() ? 0.0 : grown / double(g.voxels.size());
    s.walkVolumeRatio = g.voxels.empty() ? 1.0 : ratio / double(g.voxels.size());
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
}

}  // namespace

AdaptiveGrid buildAdaptiveGrid(const Scene& scene, const AdaptiveBuildOptions& options) {
    PhaseClock clock;
    const size_t numTris = scene.triangleCount();
    if (numTris > 0xFFFFFFFFull) throw Error("adaptive grid build: too many triangles");
    const Bounds sceneBox = scene.localBounds();
    if (!sceneBox.empty() && !(allFinite(sceneBox.lo) && allFinite(sceneBox.hi)))
        throw Error("adaptive grid build: scene has non-finite vertex coordinates");
    const uint64_t limit = options.maxBuildBytes;
    const unsigned threads = resolveThreads(options.threads);
    AdaptiveGrid g;

    // 1. Triangles: boxes, which have area, which are listed at all. What the build holds is
    //    accounted from here on against maxBuildBytes.
    uint64_t peak = BuildBytes::kPerTriangle * numTris;
    if (overBuildLimit(peak, limit))
        throwBuildLimit("adaptive grid build", limit, std::to_string(numTris) + " triangles (" + mebibytes(peak) + ")");
    SplitTree tree;
    {
        TriangleSet ts = classifyTriangles(scene, &sceneBox, threads);
        clock.mark("triangle boxes");

        // 2. Region, implicit lattice and insertion enlargement; each triangle's lattice planes.
        layLattice(g, sceneBox, ts, options);
        assignLatticePlanes(ts, g, threads);
        clock.mark("lattice");

        // 3. Splits.
        const Splitter sp(ts, g, options.maxPerVoxel, std::min(options.maxTreeDepth, kAdaptiveMaxTreeDepth),
                          options.refineStepCost);
        splitVoxels(tree, sp, ts, g, options, ts.bytes(), threads);
        g.stats.budgetLimited = tree.budgetLimited;
        tree.sceneIndex = std::move(ts.sceneIndex);
        peak = std::max(peak, tree.peakBytes);
    }
    clock.mark("splits");

    // 4. Flatten into the output arrays (checked before they are allocated).
    peak = std::max(peak, checkOutputFits(tree, limit));
    const uint32_t depth = flattenTree(g, tree, threads);
    uint64_t held = g.voxels.size() * sizeof(AdaptiveVoxel) + g.tree.size() * sizeof(AdaptiveNode) + 4 * g.refs.size();
    clock.mark("flatten");

    // 5. Per-sub-voxel map, where the lattice is small enough and it fits the byte limit beside
    //    the expansion's neighbour records (else lookups descend the tree).
    const uint64_t neighbourBytes = options.expandLayers > 0 ? sizeof(WalkBoxGrower::Neighbour) * g.voxels.size() : 0;
    if (g.latticeCount() <= options.maxMapSubVoxels &&
        !overBuildLimit(held + neighbourBytes + 4 * g.latticeCount(), limit)) {
        buildVoxelMap(g, threads);
        held += 4 * g.latticeCount();
        peak = std::max(peak, held);
    }
    clock.mark("map");

    // 5b. Voxel merging, pass by pass while a pass fits the byte limit.
    if (options.mergeStepCost > 0.0) {
        VoxelMerger merger(g, options.mergeStepCost);
        g.stats.mergedVoxels = merger.run(held, limit, peak);
        held = g.voxels.size() * sizeof(AdaptiveVoxel) + g.tree.size() * sizeof(AdaptiveNode) + 4 * g.refs.size() +
               4 * g.voxelMap.size();
        clock.mark("merge");
    }

    // 6. Voxel expansion, with the occupancy bits where they are small enough and fit. Its
    //    neighbour records (20 bytes a voxel) fit wherever the split phase did, which held two
    //    split nodes a voxel, and merging only frees voxels.
    if (options.expandLayers > 0) {
        const uint64_t records = sizeof(WalkBoxGrower::Neighbour) * g.voxels.size();
        if (overBuildLimit(held + records, limit))
            throwBuildLimit("adaptive grid build", limit, "expanding " + std::to_string(g.voxels.size()) + " voxels");
        const uint64_t bitsBytes = OccupiedBits::bytesFor(g.lattice);
        std::unique_ptr<OccupiedBits> bits;
        if (bitsBytes <= std::max(kExpandBitsMinBytes, kExpandBitsBytesPerTriangle * numTris) &&
            !overBuildLimit(held + records + bitsBytes, limit)) {
            bits = std::make_unique<OccupiedBits>(g);
            held += bitsBytes;
        }
        peak = std::max(peak, held + records);
        clock.mark("occupancy bits");
        expandWalkBoxes(g, options.expandLayers, threads, bits.get());
    }
    clock.mark("expansion");

    // 7. Statistics.
    fillStats(g, numTris, depth);
    g.stats.peakBuildBytes = peak;
    clock.mark("statistics");
    g.stats.phases = std::move(clock.phases);
    g.stats.buildMs = clock.totalMs();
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
    if (precisionCapped)
        out += "precision cap      lattice reduced: sub-voxels no narrower than " + std::to_string(int(kMinCellUlps)) +
               " float ulps of the largest coordinate\n";
    if (budgetLimited) out += "budget             splitting stopped at the voxel or reference budget\n";
    if (mergedVoxels != 0)
        out += "merged             " + std::to_string(mergedVoxels) + " voxels into their neighbours (" +
               std::to_string(voxels + mergedVoxels) + " before)\n";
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
        if (testRefs(scene, grid.refs.data(), v.refStart, v.refStart + v.refCount, sh, o, tMin, tMax, anyHit, skipPrim, hit))
            return true;
        return hit.hit() && hit.t <= tExit;
    });
    return hit;
}

}  // namespace gt
