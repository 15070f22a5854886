#include "accel/grid_common.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "util/error.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gt {

namespace {
constexpr double kBoxMargin = 1e-5;  // relative margin around the scene bounds
constexpr double kFlatPad = 1e-3;    // padding of a zero-extent axis, relative to the largest extent
}  // namespace

// The grid box: scene bounds, zero-extent axes padded, expanded by a small relative margin and
// rounded outward in float so every vertex is strictly inside.
Bounds gridRegionBox(const Bounds& sceneBox) {
    glm::dvec3 lo, hi;
    if (sceneBox.empty()) {
        lo = glm::dvec3(-0.5);
        hi = glm::dvec3(0.5);
    } else {
        lo = glm::dvec3(sceneBox.lo);
        hi = glm::dvec3(sceneBox.hi);
        const glm::dvec3 ext = hi - lo;
        const double maxExt = std::max({ext.x, ext.y, ext.z});
        const double pad = maxExt > 0.0 ? kFlatPad * maxExt : 1.0;
        for (int k = 0; k < 3; ++k) {
            if (ext[k] <= 0.0) {
                lo[k] -= 0.5 * pad;
                hi[k] += 0.5 * pad;
            }
        }
        const glm::dvec3 margin = (hi - lo) * kBoxMargin;
        lo -= margin;
        hi += margin;
    }
    // Round outward to float; step further if rounding landed on (or inside) the scene box.
    Bounds box;
    for (int k = 0; k < 3; ++k) {
        float l = float(lo[k]), h = float(hi[k]);
        if (double(l) > lo[k]) l = std::nextafter(l, -INFINITY);
        if (double(h) < hi[k]) h = std::nextafter(h, INFINITY);
        if (!sceneBox.empty()) {
            while (l >= sceneBox.lo[k]) l = std::nextafter(l, -INFINITY);
            while (h <= sceneBox.hi[k]) h = std::nextafter(h, INFINITY);
        }
        box.lo[k] = l;
        box.hi[k] = h;
    }
    return box;
}

double coordinateMagnitude(const Bounds& box) {
    double m = 0.0;
    for (int k = 0; k < 3; ++k) m = std::max({m, std::abs(double(box.lo[k])), std::abs(double(box.hi[k]))});
    return m;
}

glm::uvec3 capResolutionForPrecision(glm::uvec3 res, const Bounds& region, bool& capped) {
    const double minCell = floatUlps(coordinateMagnitude(region), kMinCellUlps);
    if (!(minCell > 0.0)) return res;
    for (int k = 0; k < 3; ++k) {
        const double most = std::max(1.0, std::floor((double(region.hi[k]) - double(region.lo[k])) / minCell));
        if (double(res[k]) > most) {
            res[k] = uint32_t(most);
            capped = true;
        }
    }
    return res;
}

bool clipRayToBox(const Bounds& box, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax,
                  float& tEnter, float& tLeave, glm::vec3& invD) {
    tEnter = tMin;
    tLeave = tMax;
    for (int k = 0; k < 3; ++k) {
        invD[k] = 1.0f / d[k];
        if (d[k] == 0.0f) {
            if (o[k] < box.lo[k] || o[k] > box.hi[k]) return false;
            continue;
        }
        const float t0 = (box.lo[k] - o[k]) * invD[k], t1 = (box.hi[k] - o[k]) * invD[k];
        tEnter = std::max(tEnter, std::min(t0, t1));
        tLeave = std::min(tLeave, std::max(t0, t1));
    }
    return tEnter <= tLeave;
}

void adviseHugePages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr uintptr_t kHuge = uintptr_t(2) << 20, kPage = 4096;
    if (p == nullptr || bytes < kHuge) return;
    const uintptr_t a = (reinterpret_cast<uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
    const uintptr_t b = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kPage - 1);
    if (b > a) madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);  // advice only: errors ignored
#else
    (void)p;
    (void)bytes;
#endif
}

void* allocateHuge(size_t bytes, size_t align) {
    constexpr size_t kHuge = size_t(2) << 20;
    void* p = nullptr;
    if (bytes < kHuge) {
        if (align <= alignof(std::max_align_t)) p = std::malloc(std::max<size_t>(bytes, 1));
        else p = std::aligned_alloc(align, (std::max<size_t>(bytes, 1) + align - 1) / align * align);
    } else {
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        if (rounded < bytes) throw std::bad_alloc();
        p = std::aligned_alloc(kHuge, rounded);
        if (p != nullptr) adviseHugePages(p, rounded);
    }
    if (p == nullptr) throw std::bad_alloc();
    return p;
}

namespace {
double wallMs() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}
}  // namespace

PhaseClock::PhaseClock() : startWall_(wallMs()), lastWall_(startWall_), lastCpu_(cpuMs()) {}

void PhaseClock::mark(const char* name) {
    const double w = wallMs(), c = cpuMs();
    phases.push_back({name, w - lastWall_, c - lastCpu_});
    lastWall_ = w;
    lastCpu_ = c;
}

double PhaseClock::totalMs() const { return wallMs() - startWall_; }

std::string mebibytes(uint64_t bytes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / 1048576.0);
    return buf;
}

void throwBuildLimit(const char* grid, uint64_t limitBytes, const std::string& what) {
    throw Error(std::string(grid) + ": " + what + " would exceed the build limit of " + mebibytes(limitBytes) + " (" +
                std::to_string(limitBytes) + " bytes, maxBuildBytes / --max-build-mb)");
}

unsigned resolveThreads(unsigned requested) {
    if (requested != 0) return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : hw;
}

// Runs fn(thread, begin, end) over [0, count) split into contiguous chunks, one per thread.
// Runs inline when one thread suffices.
void parallelRanges(size_t count, unsigned threads,
                    const std::function<void(unsigned, size_t, size_t)>& fn) {
    const unsigned n = unsigned(std::max<size_t>(1, std::min<size_t>(threads, count)));
    if (n == 1) {
        fn(0, 0, count);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(n);
    for (unsigned t = 0; t < n; ++t) {
        const size_t begin = count * t / n;
        const size_t end = count * (t + 1) / n;
        pool.emplace_back(fn, t, begin, end);
    }
    for (std::thread& th : pool) th.join();
}

void parallelChunks(size_t count, size_t chunk, unsigned threads, const std::function<void(size_t, size_t)>& fn) {
    chunk = std::max<size_t>(1, chunk);
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t begin; (begin = next.fetch_add(chunk)) < count;) fn(begin, std::min(begin + chunk, count));
    };
    const unsigned n = unsigned(std::max<size_t>(1, std::min<size_t>(threads, (count + chunk - 1) / chunk)));
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& th : pool) th.join();
}

}  // namespace gt
