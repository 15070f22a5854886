#include "fuzz_support.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace gt::fuzz {

namespace {

[[noreturn]] void die(const char* what) {
    std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
    std::abort();
}
#define GT_FUZZ_CHECK(cond) \
    do {                    \
        if (!(cond)) die(#cond); \
    } while (0)

std::string makeScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "gt-fuzz-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) die("mkdtemp");
    static std::string dir;
    dir = pattern;
    std::atexit([] {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    });
    return pattern;
}

}  // namespace

const std::string& scratchDir() {
    static const std::string dir = makeScratchDir();
    return dir;
}

void writeFile(const std::string& path, const void* data, size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) die("cannot create an input file");
    const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
    if (std::fclose(f) != 0 || !ok) die("cannot write an input file");
}

void silenceWarnings() { std::cerr.rdbuf(nullptr); }

void checkScene(const Scene& s) {
    GT_FUZZ_CHECK(!s.triangles.empty());
    GT_FUZZ_CHECK(!s.materials.empty());
    GT_FUZZ_CHECK(s.materialIds.size() == s.triangles.size());
    for (const glm::uvec3& t : s.triangles)
        for (int k = 0; k < 3; ++k) GT_FUZZ_CHECK(t[k] < s.vertices.size());
    for (uint32_t m : s.materialIds) GT_FUZZ_CHECK(m < s.materials.size());
    for (const glm::vec3& v : s.vertices)
        GT_FUZZ_CHECK(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    for (const Material& m : s.materials)
        for (int k = 0; k < 3; ++k) GT_FUZZ_CHECK(m.albedo[k] >= 0.0f && m.albedo[k] <= 1.0f);
    const glm::dvec3 light = s.lightPosition();
    GT_FUZZ_CHECK(std::isfinite(light.x) && std::isfinite(light.y) && std::isfinite(light.z));
}

void checkCamera(const Camera& c) {
    GT_FUZZ_CHECK(c.fovDeg > 0.0 && c.fovDeg < 180.0);
    const glm::dvec3 f = c.target - c.eye;
    GT_FUZZ_CHECK(glm::length(f) > 0.0);
    const glm::dvec3 r = glm::cross(glm::normalize(f), c.up);
    GT_FUZZ_CHECK(std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) && glm::length(r) > 0.0);
}

}  // namespace gt::fuzz
