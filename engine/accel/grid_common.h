#pragma once
// What both grids share: the region box rule, the ray clip their walks start with (the CPU
// twin of clipToGrid in shaders/dda_uniform.glsl), and the build's thread helpers.
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "util/bounds.h"

namespace gt {

// Scene bounds, zero-extent axes padded (1e-3 of the largest extent), grown by a 1e-5 relative
// margin and rounded outward in float so every vertex is strictly inside.
Bounds gridRegionBox(const Bounds& sceneBox);

// Resolution bounded by precision. The walks compute cell faces (lo + c·size), entry and exit
// points (o + t·d) and their cells in float: each such value is off by up to a few float ulps
// of the coordinates' magnitude M, whatever the cell size. Insertion enlarges every cell and
// voxel box by kInsertionUlps ulps of M on each side, which covers that error; and no cell or
// sub-voxel is narrower than kMinCellUlps ulps of M, so the error and the enlargement stay
// within 1/16 of a cell. Below that a walk can step into the wrong cell (the uniform grid's
// wrong hits far from the origin), and the enlarged halves of a split voxel would both cover
// nearly all of it, so splits would stop separating triangles (the adaptive build's memory
// blow-up far from the origin). One ulp is taken as 2^-23·M (at least the spacing of floats of
// magnitude M). With local coordinates (scene.h) M is about half the scene's extent, and the
// cap binds only beyond 2^18 cells per axis, past both grids' own limits.
inline constexpr double kMinCellUlps = 64.0;
inline constexpr double kInsertionUlps = 4.0;
double coordinateMagnitude(const Bounds& box);  // the largest |coordinate| of the box
inline double floatUlps(double magnitude, double n) { return n * std::ldexp(magnitude, -23); }
// Each axis at most floor(extent / (kMinCellUlps ulps of the box's magnitude)), at least 1;
// `capped` is set when an axis had to be reduced.
glm::uvec3 capResolutionForPrecision(glm::uvec3 res, const Bounds& region, bool& capped);

// Clips [tMin, tMax] to the box in float, as the shader does (invD = 1/d; an axis with
// d == +-0 only checks that the origin lies in its slab). False when the ray misses.
bool clipRayToBox(const Bounds& box, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax,
                  float& tEnter, float& tLeave, glm::vec3& invD);

inline bool allFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// One phase of a build: wall-clock and process CPU milliseconds (all threads; under contention
// for the cores the CPU time is the steadier measure of the work).
struct BuildPhase {
    std::string name;
    double ms = 0, cpuMs = 0;
};

// Times the phases of a build in order: mark(name) ends the phase begun at the previous mark.
class PhaseClock {
public:
    PhaseClock();
    void mark(const char* name);
    double totalMs() const;
    std::vector<BuildPhase> phases;

private:
    double startWall_, lastWall_, lastCpu_;
};

// Absolute memory limit of a build (GridBuildOptions / AdaptiveBuildOptions::maxBuildBytes,
// 0 = none): throws gt::Error "GRID: WHAT would exceed the build limit of N MiB (B bytes; ...)".
[[noreturn]] void throwBuildLimit(const char* grid, uint64_t limitBytes, const std::string& what);
inline bool overBuildLimit(uint64_t bytes, uint64_t limitBytes) { return limitBytes != 0 && bytes > limitBytes; }
std::string mebibytes(uint64_t bytes);  // "12.3 MiB"

// 0 = hardware concurrency (at least 1).
unsigned resolveThreads(unsigned requested);

// Runs fn(thread, begin, end) over [0, count) split into contiguous chunks, one per thread;
// inline when one thread suffices.
void parallelRanges(size_t count, unsigned threads, const std::function<void(unsigned, size_t, size_t)>& fn);

// Runs fn(begin, end) over [0, count) in chunks of `chunk` that threads take in turn, for work
// whose cost varies along the range; inline when one thread suffices.
void parallelChunks(size_t count, size_t chunk, unsigned threads, const std::function<void(size_t, size_t)>& fn);

// Asks the kernel to back [p, p + bytes) with transparent huge pages where it can: one page
// fault per 2 MiB instead of one per 4 KiB when fresh memory is first written, which on the
// virtual machines measured (docs/build-time.md) is most of the cost of filling a big array.
// No effect below 2 MiB, where the system has no transparent huge pages, or off Linux.
void adviseHugePages(void* p, size_t bytes);

// Storage for the grids' big arrays (HugeVector): a block of 2 MiB or more starts on a
// 2 MiB boundary, is a whole number of 2 MiB long and is advised for huge pages, so that all of it
// can be backed by huge pages. A malloc'd block starts just past a 4 KiB boundary and ends
// anywhere, so up to 4 MiB of it (its partial 2 MiB at both ends) took 4 KiB faults, about 9 µs
// each on the VM measured (docs/build-time.md). Smaller blocks come from malloc.
// Aligned to at least `align` (a power of two up to 2 MiB).
void* allocateHuge(size_t bytes, size_t align);  // throws std::bad_alloc; free with std::free

template <typename T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <typename U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
    T* allocate(size_t n) {
        if (n > size_t(-1) / sizeof(T)) throw std::bad_alloc();
        return static_cast<T*>(allocateHuge(n * sizeof(T), alignof(T)));
    }
    void deallocate(T* p, size_t) noexcept { std::free(p); }
    // resize(n) default-initialises the new elements (a trivial type's stay unwritten) instead of
    // zeroing them: every grid array is written in full after it is sized, and a zeroing pass on
    // one thread took the first-touch page faults of the whole array, the costliest part of
    // filling it on the VM measured (docs/build-time.md); they now fall to the threads that write
    // it. assign(n, v) and resize(n, v) still fill.
    template <typename U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <typename U>
    bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
    template <typename U>
    bool operator!=(const HugePageAllocator<U>&) const noexcept { return false; }
};

template <typename T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace gt
