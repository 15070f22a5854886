#include "accuracy_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "accel/uniform_grid_dda.h"
#include "util/error.h"

namespace gt::acc {

ImageError compareImages(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
    if (a.size() != b.size()) throw Error("compareImages: images of different sizes");
    ImageError e;
    e.pixels = a.size();
    double sum = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        bool differs = false;
        for (int ch = 0; ch < 3; ++ch) {
            const int d = int((a[i] >> (8 * ch)) & 255u) - int((b[i] >> (8 * ch)) & 255u);
            sum += double(d) * d;
            differs |= d != 0;
        }
        e.differing += differs;
    }
    e.rmse = a.empty() ? 0.0 : std::sqrt(sum / (3.0 * double(a.size())));
    e.psnr = e.rmse > 0 ? 20.0 * std::log10(255.0 / e.rmse) : std::numeric_limits<double>::infinity();
    return e;
}

size_t countSlips(const std::vector<uint32_t>& prim) {
    return size_t(std::count(prim.begin(), prim.end(), kMissPrim));
}

namespace {

double maxAbs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

glm::dvec3 pixelDir(const Camera::Basis& b, double x, double y, uint32_t w, uint32_t h) {
    const double sx = 2.0 * (x + 0.5) / w - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / h;
    return glm::normalize(b.f + sx * b.r + sy * b.u);
}

}  // namespace

HitAgreement compareHits(const Scene& scene, const Camera& cam, uint32_t w, uint32_t h,
                         const std::vector<RefHit>& ref, const std::vector<uint32_t>& prim, const std::vector<float>& t) {
    const size_t n = size_t(w) * h;
    if (ref.size() != n || prim.size() != n || t.size() != n) throw Error("compareHits: buffers of different sizes");
    constexpr double kRelT = 1e-4, kFloatTie = 1e-6;
    const Bounds box = scene.bounds();
    const double diag = box.empty() ? 1.0 : double(box.diagonal());
    const double mag = box.empty() ? 0.0 : std::max(maxAbs(glm::dvec3(box.lo)), maxAbs(glm::dvec3(box.hi)));
    const double slack = 1e-6 * diag + 1e-6 * std::max(mag, maxAbs(cam.eye));
    const Camera::Basis b = cam.basis(w, h);
    HitAgreement a;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            const RefHit& r = ref[i];
            ++a.pixels;
            a.referenceHits += r.hit();
            const double gt = t[i];
            if (prim[i] == r.prim) {
                if (!r.hit() || std::abs(gt - r.t) <= kRelT * r.t + slack) {
                    ++a.same;
                    continue;
                }
            } else if (r.hit() && prim[i] != kMissPrim && std::abs(gt - r.t) <= kFloatTie * r.t + slack) {
                ++a.ties;
                continue;
            } else if (r.hit() && prim[i] != kMissPrim && std::abs(gt - r.t) <= kRelT * r.t + slack) {
                ++a.nearTies;
                continue;
            } else {
                bool graze = false;
                for (int k = 0; k < 4 && !graze; ++k) {
                    const double dx = k == 0 ? 1e-4 : k == 1 ? -1e-4 : 0, dy = k == 2 ? 1e-4 : k == 3 ? -1e-4 : 0;
                    graze = traceBruteForce(scene, cam.eye, pixelDir(b, x + dx, y + dy, w, h)).prim == prim[i];
                }
                if (graze) {
                    ++a.grazes;
                    continue;
                }
            }
            ++a.wrong;
            a.missed += r.hit() && prim[i] == kMissPrim;
        }
    return a;
}

RayVerdict classifyRay(const Scene& s, const glm::vec3& o, const glm::vec3& d, uint32_t prim, float t,
                       bool& referenceHit) {
    constexpr double kRelT = 1e-4, kFloatTie = 1e-6;
    const glm::dvec3 od(o), dd(d);
    const RefHit ref = traceBruteForce(s, od, dd);
    referenceHit = ref.hit();
    const Bounds box = s.bounds();
    const double diag = box.empty() ? 1.0 : double(box.diagonal());
    const double mag = box.empty() ? 0.0 : std::max(maxAbs(glm::dvec3(box.lo)), maxAbs(glm::dvec3(box.hi)));
    const double slack = 1e-6 * diag + 1e-6 * std::max(mag, maxAbs(od));
    // The float brute force: every triangle through the traversal's own test.
    auto floatBrute = [&]() {
        uint32_t best = kMissPrim;
        float bestT = std::numeric_limits<float>::infinity();
        for (uint32_t i = 0; i < s.triangles.size(); ++i) {
            const glm::uvec3 tr = s.triangles[i];
            float ti;
            if (intersectTriangleF(o, d, s.vertices[tr.x], s.vertices[tr.y], s.vertices[tr.z], 0.0f, bestT, ti)) {
                best = i;
                bestT = ti;
            }
        }
        return std::make_pair(best, bestT);
    };
    if (prim == ref.prim) {
        if (!ref.hit() || std::abs(double(t) - ref.t) <= kRelT * ref.t + slack) return RayVerdict::Same;
        const glm::uvec3 tr = s.triangles[prim];
        float tf;
        if (intersectTriangleF(o, d, s.vertices[tr.x], s.vertices[tr.y], s.vertices[tr.z], 0.0f,
                               std::numeric_limits<float>::infinity(), tf) && tf == t)
            return RayVerdict::FloatTie;
        return RayVerdict::Wrong;
    }
    if (ref.hit() && prim != kMissPrim && std::abs(double(t) - ref.t) <= kFloatTie * ref.t + slack) return RayVerdict::Tie;
    if (ref.hit() && prim != kMissPrim && std::abs(double(t) - ref.t) <= kRelT * ref.t + slack) {
        const auto [fp, ft] = floatBrute();
        if (fp == prim && ft == t) return RayVerdict::FloatTie;
    }
    // A ray starting on a surface: a hit at t ~ 0 may be reported by either precision.
    if ((prim != kMissPrim && double(t) <= slack) || (ref.hit() && ref.t <= slack)) {
        if (prim != kMissPrim && double(t) <= slack) return RayVerdict::Tie;
        const RefHit beyond = traceBruteForce(s, od, dd, 2.0 * slack);
        if (beyond.prim == prim || (beyond.hit() && prim != kMissPrim && std::abs(double(t) - beyond.t) <= kRelT * beyond.t + slack))
            return RayVerdict::Tie;
    }
    // Graze: the reference ray nudged.
    const glm::dvec3 a = std::abs(dd.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 p1 = glm::normalize(glm::cross(dd, a)), p2 = glm::cross(dd, p1);
    for (int k = 0; k < 8; ++k) {
        const double sgn = (k & 1) ? -1.0 : 1.0;
        const glm::dvec3 pk = (k & 2) ? p2 : p1;
        glm::dvec3 o2 = od, d2 = dd;
        if (k & 4) o2 += sgn * 1e-6 * diag * pk;
        else d2 = glm::normalize(dd + sgn * 1e-6 * pk);
        if (traceBruteForce(s, o2, d2).prim == prim) return RayVerdict::Graze;
    }
    return RayVerdict::Wrong;
}

void countRay(RayCounts& c, RayVerdict v, bool referenceHit, bool tracedHit) {
    ++c.rays;
    c.referenceHits += referenceHit;
    switch (v) {
        case RayVerdict::Same: ++c.same; break;
        case RayVerdict::Tie:
        case RayVerdict::FloatTie: ++c.ties; break;
        case RayVerdict::Graze: ++c.grazes; break;
        case RayVerdict::Wrong:
            ++c.wrong;
            c.missed += referenceHit && !tracedHit;
            break;
    }
}

namespace {

glm::dvec3 triNormal(const Scene& s, uint32_t prim) {
    const glm::uvec3 t = s.triangles[prim];
    const glm::dvec3 a(s.vertices[t.x]), b(s.vertices[t.y]), c(s.vertices[t.z]);
    return glm::normalize(glm::cross(b - a, c - a));
}

bool occludedD(const Scene& s, glm::dvec3 p, glm::dvec3 light, uint32_t skip) {
    const glm::dvec3 l = light - p;
    const double len = glm::length(l);
    const glm::dvec3 d = l / len;
    for (uint32_t i = 0; i < s.triangles.size(); ++i) {
        if (i == skip) continue;
        const glm::uvec3 t = s.triangles[i];
        double th;
        if (intersectTriangleD(p, d, glm::dvec3(s.vertices[t.x]), glm::dvec3(s.vertices[t.y]),
                               glm::dvec3(s.vertices[t.z]), 1e-9 * len, len * (1 - 1e-9), th))
            return true;
    }
    return false;
}

}  // namespace

std::vector<RefShade> referenceShading(const Scene& s, const Camera& cam, uint32_t w, uint32_t h) {
    const std::vector<RefHit> prim = renderBruteForce(s, cam, w, h);
    const Camera::Basis b = cam.basis(w, h);
    std::vector<RefShade> out(prim.size());
    const glm::dvec3 light(s.lightPosition());
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (!prim[i].hit()) continue;
            const glm::dvec3 d = cam.direction(b, x, y, w, h);
            const glm::dvec3 p = cam.eye + prim[i].t * d;
            glm::dvec3 n = triNormal(s, prim[i].prim);
            if (glm::dot(n, d) > 0) n = -n;
            out[i].prim = prim[i].prim;
            out[i].valid = glm::dot(n, glm::normalize(light - p)) >= 0.1;
            out[i].shadowed = occludedD(s, p, light, prim[i].prim);
        }
    // Away from shadow and silhouette boundaries only (a boundary pixel is decided by a hair).
    std::vector<RefShade> inner = out;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            RefShade& r = inner[size_t(y) * w + x];
            if (!r.valid) continue;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = int(x) + dx, yy = int(y) + dy;
                    if (xx < 0 || yy < 0 || xx >= int(w) || yy >= int(h)) {
                        r.valid = false;
                        continue;
                    }
                    const RefShade& q = out[size_t(yy) * w + xx];
                    if (!q.valid || q.shadowed != r.shadowed) r.valid = false;
                }
        }
    return inner;
}

ShadowErrors countShadowErrors(const std::vector<RefShade>& ref, const std::vector<uint32_t>& lit,
                               const std::vector<uint32_t>& flat, const std::vector<uint32_t>& prim, int tolerance) {
    if (lit.size() != ref.size() || flat.size() != ref.size() || prim.size() != ref.size())
        throw Error("countShadowErrors: buffers of different sizes");
    ShadowErrors e;
    for (size_t i = 0; i < ref.size(); ++i) {
        if (!ref[i].valid || prim[i] != ref[i].prim) continue;
        ++e.counted;
        bool differs = false;
        for (int ch = 0; ch < 3; ++ch)
            differs |= std::abs(int((lit[i] >> (8 * ch)) & 255u) - int((flat[i] >> (8 * ch)) & 255u)) > tolerance;
        e.referenceShadowed += ref[i].shadowed;
        e.acne += differs && !ref[i].shadowed;
        e.leaks += !differs && ref[i].shadowed;
    }
    return e;
}

}  // namespace gt::acc
