#pragma once
// The error metrics of `gridtrace accuracy`, each a small function of images or hit buffers and
// the double-precision reference (engine/reference), so that each is tested on inputs with known
// differences (tests/accuracy/accuracy_metrics_test.cpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reference/brute_force.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace gt::acc {

inline constexpr uint32_t kMissPrim = 0xFFFFFFFFu;

// RGB difference of two RGBA8 images of the same size (alpha ignored), channel values 0..255.
struct ImageError {
    size_t pixels = 0;
    size_t differing = 0;  // pixels with any RGB channel different
    double rmse = 0;       // root mean square over all RGB channel values, in 0..255 units
    double psnr = 0;       // 20·log10(255 / rmse) dB; +infinity for identical images
};
ImageError compareImages(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b);

// Slips: pixels of a camera inside a closed mesh that miss (every such ray must hit).
size_t countSlips(const std::vector<uint32_t>& prim);

// Per-pixel primary hits against the double brute force, by the rule of the stability suite
// (tests/stability/stability_common.h gpuVsReference): the same triangle with t within 1e-4
// relative (+ slack), or another triangle at the same depth to float precision (a tie: 1e-6
// relative), or within 1e-4 (a near tie), or a graze (a reference ray nudged by 1e-4 pixel sees
// the traced answer); anything else is wrong, and wrong pixels where the reference hits and the
// traced ray misses are also counted as missed.
struct HitAgreement {
    size_t pixels = 0, referenceHits = 0, same = 0, ties = 0, nearTies = 0, grazes = 0, wrong = 0, missed = 0;
};
HitAgreement compareHits(const Scene& scene, const Camera& cam, uint32_t width, uint32_t height,
                         const std::vector<RefHit>& reference, const std::vector<uint32_t>& prim,
                         const std::vector<float>& t);

// One ray's traced answer (triangle, t; tMin = 0, no tMax) against the double brute force, by the
// stability suite's per-ray rule (tests/stability/stability_common.h judge): the same triangle
// with t within 1e-4 relative (+ slack), a tie (another triangle at the same depth, or a hit at
// the origin of a ray starting on a surface), a float tie (the float brute force through the
// traversal's own triangle test gives the same answer: the test's precision, not the walk's), a
// graze (the reference ray nudged by 1e-6 in direction or origin sees the traced answer), or
// wrong. `missed`: wrong, and the traced ray misses where the reference hits.
enum class RayVerdict { Same, Tie, FloatTie, Graze, Wrong };
struct RayCounts {
    size_t rays = 0, referenceHits = 0, same = 0, ties = 0, grazes = 0, wrong = 0, missed = 0;
};
RayVerdict classifyRay(const Scene& scene, const glm::vec3& o, const glm::vec3& d, uint32_t prim, float t,
                       bool& referenceHit);
void countRay(RayCounts& c, RayVerdict v, bool referenceHit, bool tracedHit);

// Per-pixel reference shading state in double (tests/stability/robustness_test.cpp): the primary
// hit, and whether the light is visible from the exact hit point. `valid` only away from shadow
// and silhouette boundaries (every 8-neighbour a valid hit with the same state) and where the
// light stands well above the surface (n·l >= 0.1).
struct RefShade {
    uint32_t prim = kMissPrim;
    bool valid = false;
    bool shadowed = false;
};
std::vector<RefShade> referenceShading(const Scene& scene, const Camera& cam, uint32_t width, uint32_t height);

// Acne and light leaks: over the valid reference pixels whose traced primary hit is the
// reference's triangle, a pixel counts as shadowed where its colour with shadow rays (lit)
// differs from the same frame without them (flat) by more than `tolerance` in a channel. Acne:
// shadowed where the reference sees the light; leak: lit where the reference is shadowed.
struct ShadowErrors {
    size_t counted = 0, referenceShadowed = 0, acne = 0, leaks = 0;
};
ShadowErrors countShadowErrors(const std::vector<RefShade>& reference, const std::vector<uint32_t>& litColor,
                               const std::vector<uint32_t>& flatColor, const std::vector<uint32_t>& prim,
                               int tolerance = 2);

}  // namespace gt::acc
