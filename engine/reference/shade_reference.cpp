#include "reference/shade_reference.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <thread>

#include "reference/brute_force.h"
#include "scene/texture.h"
#include "shared/layout.h"

namespace gt {

namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;
enum Kind : uint32_t { kPrimary = 0, kShadow = 1, kReflection = 2, kRefraction = 3 };

double maxComponent(const glm::dvec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// Nearest hit in (0, tMax) skipping triangle `skip` (the one a secondary ray leaves).
RefHit traceSkipping(const Scene& scene, const glm::dvec3& o, const glm::dvec3& d, double tMax, uint32_t skip) {
    RefHit best;
    best.t = tMax;
    for (size_t i = 0; i < scene.triangles.size(); ++i) {
        if (uint32_t(i) == skip) continue;
        const glm::uvec3 tri = scene.triangles[i];
        double t;
        if (intersectTriangleD(o, d, glm::dvec3(scene.vertices[tri.x]), glm::dvec3(scene.vertices[tri.y]),
                               glm::dvec3(scene.vertices[tri.z]), 0.0, best.t, t)) {
            best.t = t;
            best.prim = uint32_t(i);
        }
    }
    if (!best.hit()) best.t = std::numeric_limits<double>::infinity();
    return best;
}

glm::dvec3 reflectD(const glm::dvec3& i, const glm::dvec3& n) { return i - 2.0 * glm::dot(n, i) * n; }

// GLSL refract: zero where it totally reflects.
glm::dvec3 refractD(const glm::dvec3& i, const glm::dvec3& n, double eta) {
    const double c = glm::dot(n, i);
    const double k = 1.0 - eta * eta * (1.0 - c * c);
    if (k < 0.0) return glm::dvec3(0.0);
    return eta * i - (eta * c + std::sqrt(k)) * n;
}

// The diffuse colour at barycentrics b of triangle prim: its material's texture sampled at the
// interpolated texture coordinates (shading.glsl textureAlbedo) where textures are on, else albedo.
glm::dvec3 surfaceAlbedo(const Scene& scene, const EffectSet& fx, const Material& mat, uint32_t prim,
                         const glm::dvec2& b) {
    if (!fx.textures || !mat.textured() || size_t(mat.texture) >= scene.textures.size() ||
        scene.cornerUVs.size() != 3 * scene.triangles.size())
        return glm::dvec3(mat.albedo);
    const glm::dvec2 uv = (1.0 - b.x - b.y) * glm::dvec2(scene.cornerUVs[3 * prim]) +
                          b.x * glm::dvec2(scene.cornerUVs[3 * prim + 1]) + b.y * glm::dvec2(scene.cornerUVs[3 * prim + 2]);
    return sampleTexture(scene.textures[size_t(mat.texture)], uv);
}

struct StackRay {
    glm::dvec3 o, d, w;
    uint32_t skip, depth, kind;
    bool inside;
};

}  // namespace

RefRayCounts& RefRayCounts::operator+=(const RefRayCounts& o) {
    primary += o.primary;
    shadow += o.shadow;
    reflection += o.reflection;
    refraction += o.refraction;
    return *this;
}

glm::dvec3 offsetRayRef(const glm::dvec3& p, const glm::dvec3& n) {
    const glm::vec3 pf(p), nf(n);
    glm::dvec3 out;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(pf[a]) < gpu::kOffsetOrigin) {
            out[a] = p[a] + double(gpu::kOffsetFloatScale * nf[a]);
        } else {
            const int32_t of = int32_t(gpu::kOffsetIntScale * nf[a]);
            const int32_t bits = std::bit_cast<int32_t>(pf[a]) + (pf[a] < 0.0f ? -of : of);
            out[a] = p[a] + (double(std::bit_cast<float>(bits)) - double(pf[a]));
        }
    }
    return out;
}

glm::dvec3 missColorRef(uint32_t y, uint32_t h) {
    const double f = double(y) / double(h);
    return glm::mix(glm::dvec3(0.02, 0.02, 0.03), glm::dvec3(0.10, 0.12, 0.16), f);
}

uint32_t packColorRef(const glm::dvec3& c) {
    uint32_t q[3];
    for (int i = 0; i < 3; ++i) {
        const double g = std::clamp(std::pow(std::max(c[i], 0.0), 1.0 / 2.2), 0.0, 1.0);
        q[i] = uint32_t(g * 255.0 + 0.5);
    }
    return q[0] | (q[1] << 8) | (q[2] << 16) | (255u << 24);
}

std::vector<uint32_t> RefShadedImage::packed() const {
    std::vector<uint32_t> out(color.size());
    for (size_t i = 0; i < color.size(); ++i) out[i] = packColorRef(color[i]);
    return out;
}

glm::dvec3 shadeRayReference(const Scene& scene, const RefShadeOptions& opt, const std::vector<Light>& lights,
                             const glm::dvec3& o0, const glm::dvec3& d0, const glm::dvec3& miss,
                             RefRayCounts& counts, bool inside0) {
    const EffectSet& fx = opt.effects;
    const bool bounces = (fx.reflection || fx.refraction) && fx.maxDepth > 0;
    const double ambient = opt.ambient;

    StackRay stack[gpu::kRayStack];
    int top = 1;
    stack[0] = {o0, glm::normalize(d0), glm::dvec3(1.0), kNone, 0, kPrimary, inside0};
    glm::dvec3 color(0.0);
    while (top > 0) {
        const StackRay ray = stack[--top];
        const glm::dvec3 d = ray.d;
        glm::dvec3 w = ray.w;
        const RefHit hit = traceSkipping(scene, ray.o, d, std::numeric_limits<double>::infinity(), ray.skip);
        if (ray.kind == kPrimary) ++counts.primary;
        else if (ray.kind == kReflection) ++counts.reflection;
        else ++counts.refraction;
        if (!hit.hit()) {
            color += w * miss;
            continue;
        }
        const uint32_t hp = hit.prim;
        const glm::uvec3 tri = scene.triangles[hp];
        const glm::dvec3 v0(scene.vertices[tri.x]), v1(scene.vertices[tri.y]), v2(scene.vertices[tri.z]);
        // Barycentrics of the hit (the shader's point is v0 + b.x·(v1−v0) + b.y·(v2−v0)).
        const glm::dvec3 e1 = v1 - v0, e2 = v2 - v0, q = ray.o + hit.t * d - v0;
        const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
        const double q1 = glm::dot(q, e1), q2 = glm::dot(q, e2), den = d11 * d22 - d12 * d12;
        const glm::dvec2 b = den != 0.0 ? glm::dvec2((d22 * q1 - d12 * q2) / den, (d11 * q2 - d12 * q1) / den)
                                        : glm::dvec2(0.0);
        const glm::dvec3 p = v0 + b.x * e1 + b.y * e2;
        // The facing geometric normal (−d for a degenerate triangle).
        glm::dvec3 n = glm::cross(e1, e2);
        const double len = glm::length(n);
        n = len > 0.0 ? n / len : -d;
        if (glm::dot(n, d) > 0.0) n = -n;
        const Material& mat = scene.materials[scene.materialIds[hp]];
        const glm::dvec3 albedo = surfaceAlbedo(scene, fx, mat, hp, b);
        if (fx.refraction && ray.inside) w *= glm::pow(glm::dvec3(mat.filter), glm::dvec3(hit.t));
        if (fx.emission) color += w * glm::dvec3(mat.emission);
        glm::dvec3 ns = n;
        if (fx.smoothNormals && !scene.cornerNormals.empty()) {
            const glm::dvec3 s = (1.0 - b.x - b.y) * glm::dvec3(scene.cornerNormals[3 * hp]) +
                                 b.x * glm::dvec3(scene.cornerNormals[3 * hp + 1]) +
                                 b.y * glm::dvec3(scene.cornerNormals[3 * hp + 2]);
            const double sl = glm::length(s);
            if (sl > 0.0) ns = glm::dot(s / sl, n) < 0.0 ? -s / sl : s / sl;
        }

        const glm::dvec3 mirrorW = fx.reflection ? glm::dvec3(mat.mirror) : glm::dvec3(0.0);
        const double trans = fx.refraction ? double(mat.transmission) : 0.0;
        glm::dvec3 local = w;
        if (fx.reflection || fx.refraction) local = w * (1.0 - trans) * (glm::dvec3(1.0) - mirrorW);

        // Direct light: the ambient term, then each light with its shadow ray when lit.
        if (maxComponent(local) > 0.0) {
            color += local * albedo * (ambient + opt.sky * (0.5 + 0.5 * ns.y));
            for (const Light& lt : lights) {
                const double intensity = lt.intensity * opt.lightIntensity;
                const glm::dvec3 l = lt.directional ? -lt.direction : glm::normalize(lt.position - p);
                const double ndl = std::max(glm::dot(ns, l), 0.0);
                glm::dvec3 add = local * albedo * ((1.0 - ambient) * intensity * ndl);
                if (fx.specular && ndl > 0.0 && mat.shininess > 0.0f) {
                    const glm::dvec3 hv = glm::normalize(l - d);
                    add += local * glm::dvec3(mat.specular) * intensity *
                           std::pow(std::max(glm::dot(ns, hv), 0.0), double(mat.shininess));
                }
                if (fx.shadows && ndl > 0.0) {
                    const glm::dvec3 so = offsetRayRef(p, n);
                    const double end = lt.directional ? std::numeric_limits<double>::infinity()
                                                      : glm::length(lt.position - so);
                    const glm::dvec3 sd = lt.directional ? l : glm::normalize(lt.position - so);
                    ++counts.shadow;
                    if (traceSkipping(scene, so, sd, end, hp).hit()) continue;
                }
                color += add;
            }
        }

        if (bounces && ray.depth < fx.maxDepth) {
            const double cosI = std::clamp(glm::dot(-d, ns), 0.0, 1.0);
            glm::dvec3 reflW = w * (1.0 - trans) * mirrorW;
            glm::dvec3 refrW(0.0), refrD(0.0);
            if (fx.refraction && trans > 0.0) {
                const double ior = mat.ior;
                const double eta = ray.inside ? ior : 1.0 / ior;
                const double k = 1.0 - eta * eta * (1.0 - cosI * cosI);
                double fr = 1.0;  // total internal reflection where k < 0
                if (k >= 0.0) {
                    const double cosT = std::sqrt(k);
                    double r0 = (1.0 - ior) / (1.0 + ior);
                    r0 *= r0;
                    const double c = ray.inside ? cosT : cosI;
                    fr = r0 + (1.0 - r0) * std::pow(1.0 - c, 5.0);
                    refrD = glm::normalize(eta * d + (eta * cosI - cosT) * ns);
                    if (glm::dot(refrD, n) >= 0.0) refrD = refractD(d, n, eta);
                    if (glm::dot(refrD, refrD) > 0.0) refrW = w * trans * (1.0 - fr);
                    else fr = 1.0;
                }
                reflW += w * trans * fr;
            }
            const uint32_t next = ray.depth + 1;
            if (fx.reflection && maxComponent(reflW) > gpu::kMinThroughput && top < int(gpu::kRayStack)) {
                glm::dvec3 r = reflectD(d, ns);
                if (glm::dot(r, n) <= 0.0) r = reflectD(d, n);
                stack[top++] = {offsetRayRef(p, n), glm::normalize(r), reflW, hp, next, kReflection, ray.inside};
            }
            if (fx.refraction && maxComponent(refrW) > gpu::kMinThroughput && top < int(gpu::kRayStack))
                stack[top++] = {offsetRayRef(p, -n), glm::normalize(refrD), refrW, hp, next, kRefraction, !ray.inside};
        }
    }
    return color;
}

std::vector<Light> localLights(const Scene& scene, const Camera& cam) {
    std::vector<Light> lights = scene.frameLights(cam);
    if (lights.size() > gpu::kMaxLights) lights.resize(gpu::kMaxLights);
    for (Light& l : lights) {
        if (l.directional) l.direction = glm::normalize(l.direction);
        else l.position = scene.toLocal(l.position);
    }
    return lights;
}

RefShadedImage renderShadedReference(const Scene& scene, const Camera& cam, uint32_t width, uint32_t height,
                                     const RefShadeOptions& opt) {
    RefShadedImage img;
    img.width = width;
    img.height = height;
    img.color.assign(size_t(width) * height, glm::dvec3(0.0));
    if (width == 0 || height == 0) return img;
    const Camera::Basis basis = cam.basis(width, height);
    const glm::dvec3 eye = scene.toLocal(cam.eye);
    const std::vector<Light> light = localLights(scene, cam);
    RefShadeOptions o = opt;
    o.sky = scene.frameSky();
    std::vector<RefRayCounts> rowCounts(height);
    std::atomic<uint32_t> nextRow{0};
    auto worker = [&] {
        for (uint32_t y = nextRow++; y < height; y = nextRow++)
            for (uint32_t x = 0; x < width; ++x)
                img.color[size_t(y) * width + x] =
                    shadeRayReference(scene, o, light, eye, cam.direction(basis, x, y, width, height),
                                      missColorRef(y, height), rowCounts[y]);
    };
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const unsigned n = std::min<unsigned>(hw, height);
    std::vector<std::thread> pool;
    for (unsigned i = 1; i < n; ++i) pool.emplace_back(worker);
    worker();
    for (std::thread& th : pool) th.join();
    for (const RefRayCounts& c : rowCounts) img.rays += c;
    return img;
}

}  // namespace gt
