#pragma once
// The oracle of the shaded image: the double brute force (brute_force.h) walked by the same
// shading as shaders/shading.glsl — the same materials (diffuse textures sampled alike,
// scene/texture.h), point light, Lambert with the ambient
// term, Blinn-Phong, emission, mirror reflection, glass (Schlick Fresnel, total internal
// reflection, Beer absorption), the same bounce rules (a LIFO stack of kRayStack rays, traced only
// above kMinThroughput and up to maxDepth bounces), and the same secondary-ray origins (the
// robust offset of shaders/shading.glsl, in float ulps of the hit point, skipping the triangle a
// ray leaves), each light of the scene visited in turn. Everything is in the scene's local frame; the camera and light are moved there in
// double. Slow by design; used by tests on small images.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/camera.h"
#include "scene/effects.h"
#include "scene/scene.h"
#include "shared/layout.h"

namespace gt {

// The renderer's shading parameters that the image depends on (render/renderer.h defaults).
struct RefShadeOptions {
    EffectSet effects;             // the effect set compiled in (Renderer::effects())
    double ambient = 0.12;         // TraceOptions::ambient
    double sky = 0.0;              // the sky term (Scene::frameSky; renderShadedReference sets it)
    double lightIntensity = 1.0;   // a factor on every light's own intensity
    // Sampling (the renderer's TraceOptions resolved): light samples per hit on an area light
    // (Renderer::lightSamples()), camera rays per pixel (used where effects.multiSample), the seed.
    uint32_t lightSamples = 1;
    uint32_t spp = 1;
    uint32_t seed = 0;
    // The emissive triangles sampled as lights (scene/emissive.h; renderShadedReference sets it).
    std::vector<gpu::LightTri> lightTris;
};

// Which random numbers a camera ray draws: its pixel (y·width + x) and camera sample.
struct RefSampleKey {
    uint32_t pixel = 0, cameraSample = 0;
};

// Ray counts by kind, in the order of the shader's kinds.
struct RefRayCounts {
    uint64_t primary = 0, shadow = 0, reflection = 0, refraction = 0;
    uint64_t total() const { return primary + shadow + reflection + refraction; }
    RefRayCounts& operator+=(const RefRayCounts& o);
};

struct RefShadedImage {
    uint32_t width = 0, height = 0;
    std::vector<glm::dvec3> color;  // linear, before the 8-bit encoding; row-major from the top row
    RefRayCounts rays;
    std::vector<uint32_t> packed() const;  // packColorRef of every pixel
};

// The lights of a view (Scene::frameLights, at most gpu::kMaxLights) in the local frame: point
// positions moved in double, directions normalized.
std::vector<Light> localLights(const Scene& scene, const Camera& cam);

// One camera ray's colour (local frame, lights from localLights): `miss` is what a ray that leaves the scene adds (the
// shader's missColor of the pixel). `inside` starts the ray inside a refracting medium (for tests
// of what happens within glass). Adds the rays it traced to `counts`.
glm::dvec3 shadeRayReference(const Scene& scene, const RefShadeOptions& opt, const std::vector<Light>& lights,
                             const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& miss,
                             RefRayCounts& counts, bool inside = false, const RefSampleKey& key = {});

// The shaded image of a world camera, threaded over rows: with multi-sampling the mean of
// opt.spp jittered camera rays per pixel (the shader's strata and random numbers).
RefShadedImage renderShadedReference(const Scene& scene, const Camera& cam, uint32_t width, uint32_t height,
                                     const RefShadeOptions& opt);

// The shader's background for row y of an image h rows high (pixel.glsl missColor).
glm::dvec3 missColorRef(uint32_t y, uint32_t h);
// The shader's 8-bit encoding (pixel.glsl packColor): gamma 1/2.2, clamped, rounded; RGBA8.
uint32_t packColorRef(const glm::dvec3& c);

// The robust offset of shaders/shading.glsl (offsetRay) applied to a double point: the same
// displacement the shader gives float(p), added to p.
glm::dvec3 offsetRayRef(const glm::dvec3& p, const glm::dvec3& n);

}  // namespace gt
