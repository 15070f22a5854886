#include "scene/texture.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include <stb_image.h>  // libstb-dev: libstb carries the implementation (see util/io.cpp)

#include "shared/layout.h"
#include "util/error.h"

namespace gt {

Texture loadTexture(const std::string& path) {
    auto fail = [&](const std::string& why) { return Error(path + ": cannot read texture (" + why + ")"); };
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw fail(std::filesystem::exists(path, ec) ? "not a file" : "no such file");
    int w = 0, h = 0, n = 0;
    // The size first, so that an absurd header is refused before anything is allocated.
    if (!stbi_info(path.c_str(), &w, &h, &n)) throw fail(stbi_failure_reason() ? stbi_failure_reason() : "unknown format");
    if (w <= 0 || h <= 0 || uint32_t(w) > kMaxTextureSide || uint32_t(h) > kMaxTextureSide)
        throw fail(std::to_string(w) + " x " + std::to_string(h) + " texels; each side must be 1 to " +
                   std::to_string(kMaxTextureSide));
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) throw fail(stbi_failure_reason() ? stbi_failure_reason() : "decoding failed");
    Texture t;
    t.path = path;
    t.width = uint32_t(w);
    t.height = uint32_t(h);
    t.texels.resize(size_t(w) * size_t(h));
    std::memcpy(t.texels.data(), data, t.texels.size() * 4);
    stbi_image_free(data);
    return t;
}

glm::dvec3 texelColor(const Texture& t, uint32_t x, uint32_t y) {
    const uint32_t c = t.texels[size_t(y) * t.width + x];
    glm::dvec3 out;
    for (int k = 0; k < 3; ++k) out[k] = std::pow(double((c >> (8 * k)) & 255u) / 255.0, double(gpu::kTexelGamma));
    return out;
}

glm::dvec3 sampleTexture(const Texture& t, const glm::dvec2& uv) {
    const double u = uv.x - std::floor(uv.x), v = uv.y - std::floor(uv.y);
    const double x = u * t.width - 0.5, y = (1.0 - v) * t.height - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    // x0 and y0 are at least -1: adding the size once makes them non-negative before the modulo.
    const uint32_t i0 = uint32_t(int64_t(x0) + t.width) % t.width, i1 = (i0 + 1) % t.width;
    const uint32_t j0 = uint32_t(int64_t(y0) + t.height) % t.height, j1 = (j0 + 1) % t.height;
    const glm::dvec3 top = glm::mix(texelColor(t, i0, j0), texelColor(t, i1, j0), fx);
    const glm::dvec3 bottom = glm::mix(texelColor(t, i0, j1), texelColor(t, i1, j1), fx);
    return glm::mix(top, bottom, fy);
}

}  // namespace gt
