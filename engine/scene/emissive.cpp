#include "scene/emissive.h"

#include <cmath>

namespace gt {

std::vector<gpu::LightTri> emissiveTriangles(const Scene& scene) {
    std::vector<uint32_t> prims;
    std::vector<double> areas;
    double total = 0.0;
    for (size_t i = 0; i < scene.triangles.size(); ++i) {
        const double area = scene.emissiveArea(i);
        if (!(area > 0.0)) continue;
        prims.push_back(uint32_t(i));
        areas.push_back(area);
        total += area;
    }
    std::vector<gpu::LightTri> out;
    constexpr double kScale = 16777216.0;  // 2^24, the range of unitFloat's bits
    double running = 0.0;
    uint32_t lo = 0;
    for (size_t k = 0; k < prims.size(); ++k) {
        running += areas[k];
        const uint32_t hi = k + 1 == prims.size() ? (1u << 24) : uint32_t(std::llround(running / total * kScale));
        gpu::LightTri lt{prims[k], lo, hi, 0.0f};
        // A triangle too small for one step of 2^-24 is never drawn; the others carry its share.
        if (hi > lo) lt.areaOverP = float(areas[k] * kScale / double(hi - lo));
        out.push_back(lt);
        lo = hi;
    }
    return out;
}

}  // namespace gt
