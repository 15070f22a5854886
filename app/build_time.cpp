// build_time: times the grid builds alone (no Vulkan) on the given scenes, with the app's
// defaults, and prints each build phase (docs/build-time.md is measured with it).
//
//   build_time [--grid uniform|adaptive|both] [--reps N] [--threads T] [--expand N]
//              [--refine C] [--merge C] [--lambda L] [--max-build-mb MB] SCENE...
//
// SCENE: an OBJ file, a procedural scene name (random:1000000, sphereflake:4, ...) or
// spheres:N[:seed] (N random UV spheres of 528 triangles in a cube of side 10·N^(1/3), the
// size of the 1000-sphere scene Embree's build is quoted for), optionally @X,Y,Z to place it
// with its box centre at that world point (spheres:1000@1e5,1e5,1e5).
// Peak memory is the process's (ru_maxrss), so give one scene per run to read it per scene.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "util/error.h"

namespace {

using namespace gt;

Scene randomSpheres(uint32_t count, uint64_t seed) {
    Scene s;
    s.name = "spheres:" + std::to_string(count);
    s.materials.push_back({});
    uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
    auto next = [&] {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        return double(x >> 11) / double(1ull << 53);
    };
    const double side = 10.0 * std::cbrt(double(count));
    const int nu = 24, nv = 12;  // 2·nu·(nv − 1) = 528 triangles
    for (uint32_t i = 0; i < count; ++i) {
        const glm::dvec3 c(side * next(), side * next(), side * next());
        const double r = 0.5 + 1.5 * next();
        const uint32_t base = uint32_t(s.vertices.size());
        s.vertices.push_back(glm::vec3(c + glm::dvec3(0, r, 0)));
        for (int j = 1; j < nv; ++j)
            for (int k = 0; k < nu; ++k) {
                const double th = M_PI * j / nv, ph = 2 * M_PI * k / nu;
                s.vertices.push_back(glm::vec3(c + r * glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th),
                                                                  std::sin(th) * std::sin(ph))));
            }
        s.vertices.push_back(glm::vec3(c - glm::dvec3(0, r, 0)));
        auto at = [&](int k, int j) -> uint32_t {
            if (j == 0) return base;
            if (j == nv) return base + 1 + uint32_t((nv - 1) * nu);
            return base + 1 + uint32_t((j - 1) * nu + (k % nu));
        };
        for (int j = 0; j < nv; ++j)
            for (int k = 0; k < nu; ++k) {
                if (j != 0) s.triangles.emplace_back(at(k, j), at(k + 1, j), at(k + 1, j + 1));
                if (j != nv - 1) s.triangles.emplace_back(at(k, j), at(k + 1, j + 1), at(k, j + 1));
            }
    }
    s.materialIds.assign(s.triangles.size(), 0);
    return s;
}

Scene load(std::string name) {
    std::string at;
    if (const size_t p = name.find('@'); p != std::string::npos) {
        at = name.substr(p + 1);
        name = name.substr(0, p);
    }
    Scene s;
    if (name.rfind("spheres", 0) == 0) {
        uint32_t n = 1000;
        uint64_t seed = 1;
        std::sscanf(name.c_str(), "spheres:%u:%lu", &n, &seed);
        s = randomSpheres(n, seed);
    } else if (isProceduralScene(name)) {
        s = makeProceduralScene(name);
    } else {
        s = loadObj(name);
    }
    if (!at.empty()) {
        glm::dvec3 p(0);
        if (std::sscanf(at.c_str(), "%lf,%lf,%lf", &p.x, &p.y, &p.z) != 3) throw Error("@X,Y,Z expected: " + at);
        const Bounds b = s.bounds();
        const glm::dvec3 c = 0.5 * (glm::dvec3(b.lo) + glm::dvec3(b.hi));
        for (glm::vec3& v : s.vertices) v = glm::vec3(glm::dvec3(v) - c + p);
    }
    return s;
}

// FNV-1a over the bytes of a vector (the build's output arrays, for bit-identity checks).
template <typename T, typename A>
uint64_t hashOf(const std::vector<T, A>& v, uint64_t h = 1469598103934665603ull) {
    const unsigned char* p = reinterpret_cast<const unsigned char*>(v.data());
    for (size_t i = 0; i < v.size() * sizeof(T); ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

long peakRssMiB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss / 1024;
}

template <typename Stats>
void printPhases(const std::vector<Stats>& runs) {
    // Median per phase over the runs (phases in the first run's order): wall and CPU time.
    for (size_t i = 0; i < runs[0].phases.size(); ++i) {
        std::vector<double> w, c;
        for (const Stats& r : runs)
            if (i < r.phases.size()) {
                w.push_back(r.phases[i].ms);
                c.push_back(r.phases[i].cpuMs);
            }
        std::sort(w.begin(), w.end());
        std::sort(c.begin(), c.end());
        std::printf("    %-16s %9.2f ms  cpu %9.2f ms\n", runs[0].phases[i].name.c_str(), w[w.size() / 2], c[c.size() / 2]);
    }
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    std::string grid = "both";
    int reps = 5;
    unsigned threads = 0;
    uint32_t expand = AdaptiveBuildOptions{}.expandLayers;
    double refine = 0.5, lambda = 8.0, merge = 0.0;
    uint64_t maxBuildMb = 0;
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--grid") grid = value();
        else if (a == "--reps") reps = std::max(1, std::atoi(value().c_str()));
        else if (a == "--threads") threads = unsigned(std::atoi(value().c_str()));
        else if (a == "--expand") expand = uint32_t(std::atoi(value().c_str()));
        else if (a == "--refine") refine = std::atof(value().c_str());
        else if (a == "--merge") merge = std::atof(value().c_str());
        else if (a == "--lambda") lambda = std::atof(value().c_str());
        else if (a == "--max-build-mb") maxBuildMb = std::strtoull(value().c_str(), nullptr, 10);
        else scenes.push_back(a);
    }
    try {
        for (const std::string& name : scenes) {
            const auto t0 = std::chrono::steady_clock::now();
            const Scene s = load(name);
            const double loadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            std::printf("%s: %zu triangles (loaded in %.0f ms)\n", name.c_str(), s.triangleCount(), loadMs);
            if (grid == "uniform" || grid == "both") {
                GridBuildOptions o;
                o.lambda = lambda;
                o.threads = threads;
                o.maxBuildBytes = maxBuildMb << 20;
                std::vector<GridStats> runs;
                std::vector<double> ms;
                for (int r = 0; r < reps; ++r) {
                    const UniformGrid g = buildUniformGrid(s, o);
                    if (r == 0) std::printf("  uniform output hash %016llx\n", (unsigned long long)hashOf(g.refs, hashOf(g.cellStart)));
                    runs.push_back(g.stats);
                    ms.push_back(g.stats.buildMs);
                }
                const GridStats& st = runs[0];
                std::printf("  uniform (lambda %.3g): median %.2f ms (min %.2f) over %d, %u x %u x %u cells, %.3f refs/tri, %.2f MiB\n",
                            lambda, median(ms), *std::min_element(ms.begin(), ms.end()), reps, st.res.x, st.res.y,
                            st.res.z, st.refsPerTriangle, double(st.bytes) / 1048576.0);
                printPhases(runs);
            }
            if (grid == "adaptive" || grid == "both") {
                AdaptiveBuildOptions o;
                o.refineStepCost = refine;
                o.mergeStepCost = merge;
                o.expandLayers = expand;
                o.maxMapSubVoxels = uint64_t(1) << 23;  // as the app builds it
                o.threads = threads;
                o.maxBuildBytes = maxBuildMb << 20;
                std::vector<AdaptiveStats> runs;
                std::vector<double> ms;
                for (int r = 0; r < reps; ++r) {
                    const AdaptiveGrid g = buildAdaptiveGrid(s, o);
                    if (r == 0) {
                        std::vector<uint32_t> vox;
                        for (const AdaptiveVoxel& v : g.voxels)
                            for (int k = 0; k < 3; ++k)
                                vox.insert(vox.end(), {v.lo[k], v.hi[k], v.walkLo[k], v.walkHi[k], v.refStart, v.refCount});
                        std::printf("  adaptive output hash %016llx (voxels %016llx)\n",
                                    (unsigned long long)hashOf(g.voxelMap, hashOf(g.tree, hashOf(g.refs, hashOf(vox)))),
                                    (unsigned long long)hashOf(vox));
                    }
                    runs.push_back(g.stats);
                    ms.push_back(g.stats.buildMs);
                }
                const AdaptiveStats& st = runs[0];
                std::printf("  adaptive (refine %.2g, expand %u): median %.2f ms (min %.2f) over %d, lattice %u x %u x %u, "
                            "%u voxels, %.3f refs/tri, %.2f MiB\n",
                            refine, expand, median(ms), *std::min_element(ms.begin(), ms.end()), reps, st.lattice.x,
                            st.lattice.y, st.lattice.z, st.voxels, st.refsPerTriangle,
                            double(st.bytesVoxels + st.bytesRefs + st.bytesTree + st.bytesMap) / 1048576.0);
                std::printf("  held at most %.1f MiB (%.0f bytes a triangle; bound %.1f MiB)%s%s\n",
                            double(st.peakBuildBytes) / 1048576.0, double(st.peakBuildBytes) / double(s.triangleCount()),
                            double(adaptiveBuildByteBound(s.triangleCount(), o)) / 1048576.0,
                            st.precisionCapped ? ", precision capped" : "", st.budgetLimited ? ", budget limited" : "");
                printPhases(runs);
            }
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        std::printf("peak memory %ld MiB\n", peakRssMiB());
        return 1;
    }
    std::printf("peak memory %ld MiB\n", peakRssMiB());
    return 0;
}
