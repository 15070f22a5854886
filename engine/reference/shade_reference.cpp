#include "reference/shade_reference.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "reference/brute_force.h"
#include "scene/texture.h"
#include "scene/emissive.h"
#include "scene/normals.h"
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

// shading.glsl stratified(), in float as there.
glm::dvec2 stratified(uint32_t s, uint32_t n, float r1, float r2) {
    const uint32_t m = gpu::squareSide(n);
    if (m != 0) return {(float(s % m) + r1) / float(m), (float(s / m) + r2) / float(m)};
    return {(float(s) + r1) / float(n), r2};
}

// One light sample as shading.glsl sampleLight() draws it: where it shines from (q, or the
// direction of its rays), its intensity and tint, and whether the shadow ray stops short.
struct LightDraw {
    glm::dvec3 q{0.0};
    bool directional = false, far = false;
    double intensity = 0.0;
    glm::dvec3 tint{1.0};
};

uint32_t sampleCount(const RefShadeOptions& opt, const std::vector<Light>& lights, size_t li) {
    if (!opt.effects.softShadows) return 1;
    if (li >= lights.size()) return opt.lightSamples;
    return lights[li].isArea() ? opt.lightSamples : 1;
}

// Sample s of light li (li == lights.size(): the emissive triangles) seen from p on triangle hp.
bool drawLight(const Scene& scene, const RefShadeOptions& opt, const std::vector<Light>& lights, size_t li,
               uint32_t s, const glm::dvec3& p, uint32_t hp, const RefSampleKey& key, uint32_t hit, LightDraw& out) {
    const uint32_t n = sampleCount(opt, lights, li);
    if (li < lights.size() && (!opt.effects.softShadows || !lights[li].isArea())) {
        const Light& lt = lights[li];
        out.directional = lt.directional;
        out.q = lt.directional ? lt.direction : lt.centre();
        out.intensity = lt.intensity * opt.lightIntensity;
        return true;
    }
    const uint32_t sk = gpu::lightSampleKey(hit, uint32_t(li), s, 0);
    const float r1 = gpu::unitFloat(gpu::sampleRandom(opt.seed, key.pixel, key.cameraSample, sk));
    const float r2 = gpu::unitFloat(gpu::sampleRandom(opt.seed, key.pixel, key.cameraSample, sk + 1));
    const glm::dvec2 u = stratified(s, n, r1, r2);
    if (li < lights.size()) {
        const Light& lt = lights[li];
        out.intensity = lt.intensity * opt.lightIntensity / double(n);
        if (lt.area == AreaShape::Sphere) {
            const double z = 1.0 - 2.0 * u.x, rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
            const double phi = 2.0 * M_PI * u.y;
            out.q = lt.position + lt.radius * glm::dvec3(rxy * std::cos(phi), rxy * std::sin(phi), z);
        } else {
            out.q = lt.position + u.x * lt.edgeU + u.y * lt.edgeV;
            if (glm::dot(glm::cross(lt.edgeU, lt.edgeV), p - out.q) <= 0.0) return false;
        }
        return true;
    }
    // An emissive triangle chosen by area with the stratified u.x (the same integer ranges), and
    // a uniform point on it from u.x rescaled within its range (in float, as the shader) and u.y.
    const float fx = float(u.x) * 16777216.0f;
    const uint32_t pick = std::min(uint32_t(fx), 16777215u);
    const auto it = std::upper_bound(opt.lightTris.begin(), opt.lightTris.end(), pick,
                                     [](uint32_t v, const gpu::LightTri& t) { return v < t.cdfHi; });
    const gpu::LightTri& lt = it == opt.lightTris.end() ? opt.lightTris.back() : *it;
    const float ux = std::clamp((fx - float(lt.cdfLo)) / float(lt.cdfHi - lt.cdfLo), 0.0f, 1.0f);
    const glm::uvec3 tri = scene.triangles[lt.prim];
    const glm::dvec3 v0(scene.vertices[tri.x]), v1(scene.vertices[tri.y]), v2(scene.vertices[tri.z]);
    const double su = std::sqrt(double(ux));
    out.q = (1.0 - su) * v0 + (su * (1.0 - u.y)) * v1 + (su * u.y) * v2;
    out.far = true;
    const glm::dvec3 toQ = out.q - p, ng = glm::cross(v1 - v0, v2 - v0);
    const double r2len = glm::dot(toQ, toQ), ngl = glm::length(ng);
    if (lt.prim == hp || !(r2len > 0.0) || !(ngl > 0.0)) return false;
    const Material& lm = scene.materials[scene.materialIds[lt.prim]];
    const double facing = glm::dot(ng / ngl, toQ);
    if (lm.emitsFrontOnly && facing >= 0.0) return false;  // behind a front-only emitter
    const double cosL = std::abs(facing) / std::sqrt(r2len);
    out.intensity = cosL * double(lt.areaOverP) / (M_PI * r2len * double(n));
    out.tint = glm::dvec3(lm.emission);
    return true;
}

struct StackRay {
    glm::dvec3 o, d, w;
    uint32_t skip, depth, kind;
    bool inside;
};

// A hit as the shading sees it (shading.glsl): the point from its barycentrics, the geometric
// normal facing the ray (−d for a degenerate triangle), the shading normal (interpolated where
// the scene has corner normals and smooth normals are on) and the unnormalised face normal.
struct RefSurface {
    glm::dvec2 b;
    glm::dvec3 p, n, ns, front;
};

RefSurface surfaceAt(const Scene& scene, const EffectSet& fx, uint32_t hp, const glm::dvec3& o, const glm::dvec3& d,
                     double t) {
    RefSurface sf;
    const glm::uvec3 tri = scene.triangles[hp];
    const glm::dvec3 v0(scene.vertices[tri.x]), v1(scene.vertices[tri.y]), v2(scene.vertices[tri.z]);
    // Barycentrics of the hit (the shader's point is v0 + b.x·(v1−v0) + b.y·(v2−v0)).
    const glm::dvec3 e1 = v1 - v0, e2 = v2 - v0, q = o + t * d - v0;
    const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
    const double q1 = glm::dot(q, e1), q2 = glm::dot(q, e2), den = d11 * d22 - d12 * d12;
    sf.b = den != 0.0 ? glm::dvec2((d22 * q1 - d12 * q2) / den, (d11 * q2 - d12 * q1) / den) : glm::dvec2(0.0);
    sf.p = v0 + sf.b.x * e1 + sf.b.y * e2;
    sf.front = glm::cross(e1, e2);
    const double len = glm::length(sf.front);
    sf.n = len > 0.0 ? sf.front / len : -d;
    if (glm::dot(sf.n, d) > 0.0) sf.n = -sf.n;
    sf.ns = sf.n;
    if (fx.smoothNormals && !scene.cornerNormals.empty()) {
        // The normals as the GPU holds them (packed, shared/layout.h unpackOctNormal).
        auto corner = [&](size_t c) { return glm::dvec3(shadingNormalAsStored(scene.cornerNormals[3 * hp + c])); };
        const glm::dvec3 s = (1.0 - sf.b.x - sf.b.y) * corner(0) + sf.b.x * corner(1) + sf.b.y * corner(2);
        const double sl = glm::length(s);
        if (sl > 0.0) sf.ns = glm::dot(s / sl, sf.n) < 0.0 ? -s / sl : s / sl;
    }
    return sf;
}

// Direct light at a hit whose diffuse weight is `diffuse` (the path weight left to the surface
// times its albedo) and whose whole weight is `local`: the ambient and sky term, then each
// light's samples, Lambert and Phong, each behind its shadow ray where shadows are on.
glm::dvec3 directLight(const Scene& scene, const RefShadeOptions& opt, const std::vector<Light>& lights,
                       const RefSurface& sf, const glm::dvec3& d, uint32_t hp, const Material& mat,
                       const glm::dvec3& diffuse, const glm::dvec3& local, const RefSampleKey& key, uint32_t hitIndex,
                       RefRayCounts& counts) {
    const EffectSet& fx = opt.effects;
    const double ambient = opt.ambient;
    glm::dvec3 color = diffuse * (ambient + opt.sky * (0.5 + 0.5 * sf.ns.y));
    const bool emissive = fx.softShadows && fx.emission && !opt.lightTris.empty();
    const size_t count = lights.size() + (emissive ? 1 : 0);
    for (size_t li = 0; li < count; ++li)
        for (uint32_t si = 0; si < sampleCount(opt, lights, li); ++si) {
            LightDraw ld;
            if (!drawLight(scene, opt, lights, li, si, sf.p, hp, key, hitIndex, ld)) continue;
            const double intensity = ld.intensity;
            const glm::dvec3 l = ld.directional ? -ld.q : glm::normalize(ld.q - sf.p);
            double ndl = glm::dot(sf.ns, l);
            ndl = ndl > double(gpu::kMinLitCosine) ? ndl : 0.0;
            glm::dvec3 add = diffuse * ((1.0 - ambient) * intensity * ndl);
            if (fx.specular && ndl > 0.0 && mat.shininess > 0.0f) {
                const glm::dvec3 hv = glm::normalize(l - d);
                add += local * glm::dvec3(mat.specular) * intensity *
                       std::pow(std::max(glm::dot(sf.ns, hv), 0.0), double(mat.shininess));
            }
            if (emissive) add *= ld.tint;
            if (fx.shadows && ndl > 0.0) {
                const glm::dvec3 so = offsetRayRef(sf.p, sf.n);
                double end = ld.directional ? std::numeric_limits<double>::infinity() : glm::length(ld.q - so);
                if (ld.far) end *= double(gpu::kLightTriReach);
                const glm::dvec3 sd = ld.directional ? l : glm::normalize(ld.q - so);
                ++counts.shadow;
                if (traceSkipping(scene, so, sd, end, hp).hit()) continue;
            }
            color += add;
        }
    return color;
}

// Mirror and glass at a hit: the reflected ray (the mirror's weight and the glass's Fresnel
// part, total internal reflection included) and the refracted one pushed onto the stack where
// their weight is worth tracing and the stack has room.
void pushBounces(const EffectSet& fx, const StackRay& ray, const RefSurface& sf, uint32_t hp, const Material& mat,
                 const glm::dvec3& mirrorW, double trans, const glm::dvec3& w, StackRay* stack, int& top) {
    const glm::dvec3 d = ray.d, n = sf.n, ns = sf.ns;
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
        stack[top++] = {offsetRayRef(sf.p, n), glm::normalize(r), reflW, hp, next, kReflection, ray.inside};
    }
    if (fx.refraction && maxComponent(refrW) > gpu::kMinThroughput && top < int(gpu::kRayStack))
        stack[top++] = {offsetRayRef(sf.p, -n), glm::normalize(refrD), refrW, hp, next, kRefraction, !ray.inside};
}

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
                             RefRayCounts& counts, bool inside0, const RefSampleKey& key) {
    uint32_t hitIndex = 0;  // lit hits so far (the light samples' key, as shading.glsl litHit)
    const EffectSet& fx = opt.effects;
    const bool bounces = (fx.reflection || fx.refraction) && fx.maxDepth > 0;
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
        const RefSurface sf = surfaceAt(scene, fx, hp, ray.o, d, hit.t);
        const Material& mat = scene.materials[scene.materialIds[hp]];
        const glm::dvec3 albedo = surfaceAlbedo(scene, fx, mat, hp, sf.b);
        if (fx.refraction && ray.inside) w *= glm::pow(glm::dvec3(mat.filter), glm::dvec3(hit.t));
        // Emission, seen from the front of a front-only emitter or from either side.
        if (fx.emission && (!mat.emitsFrontOnly || glm::dot(sf.front, d) < 0.0)) color += w * glm::dvec3(mat.emission);

        const glm::dvec3 mirrorW = fx.reflection ? glm::dvec3(mat.mirror) : glm::dvec3(0.0);
        const double trans = fx.refraction ? double(mat.transmission) : 0.0;
        glm::dvec3 local = w;
        if (fx.reflection || fx.refraction) local = w * (1.0 - trans) * (glm::dvec3(1.0) - mirrorW);
        if (maxComponent(local) > 0.0) {
            if (fx.softShadows) ++hitIndex;
            color += directLight(scene, opt, lights, sf, d, hp, mat, local * albedo, local, key, hitIndex, counts);
        }
        if (bounces && ray.depth < fx.maxDepth) pushBounces(fx, ray, sf, hp, mat, mirrorW, trans, w, stack, top);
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
    o.lightTris = emissiveTriangles(scene);
    const uint32_t spp = opt.effects.multiSample ? std::max(1u, opt.spp) : 1u;
    std::vector<RefRayCounts> rowCounts(height);
    // A pixel: its camera samples (shading.glsl shadePixel and jitter), averaged.
    auto pixel = [&](uint32_t x, uint32_t y, RefRayCounts& counts) {
        const RefSampleKey key0{y * width + x, 0};
        const glm::dvec3 miss = missColorRef(y, height);
        if (spp == 1)
            return shadeRayReference(scene, o, light, eye, cam.direction(basis, x, y, width, height), miss, counts,
                                     false, key0);
        glm::dvec3 sum(0.0);
        for (uint32_t cs = 0; cs < spp; ++cs) {
            const float r1 = gpu::unitFloat(gpu::sampleRandom(o.seed, key0.pixel, cs, gpu::kJitterKey));
            const float r2 = gpu::unitFloat(gpu::sampleRandom(o.seed, key0.pixel, cs, gpu::kJitterKey + 1));
            const glm::dvec2 at = stratified(cs, spp, r1, r2);
            sum += shadeRayReference(scene, o, light, eye, cam.directionAt(basis, x, y, at.x, at.y, width, height),
                                     miss, counts, false, RefSampleKey{key0.pixel, cs});
        }
        return sum / double(spp);
    };
    forEachRow(height, [&](uint32_t y) {
        for (uint32_t x = 0; x < width; ++x) img.color[size_t(y) * width + x] = pixel(x, y, rowCounts[y]);
    });
    for (const RefRayCounts& c : rowCounts) img.rays += c;
    return img;
}

}  // namespace gt
