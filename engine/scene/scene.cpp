#include "scene/scene.h"

#include <algorithm>
#include <cmath>

namespace gt {

glm::dvec3 chooseLocalOrigin(const Boundsd& worldBox) {
    if (worldBox.empty()) return glm::dvec3(0.0);
    const glm::dvec3 c = worldBox.center(), e = worldBox.extent();
    const double largest = std::max({e.x, e.y, e.z});
    glm::dvec3 o(0.0);
    for (int k = 0; k < 3; ++k)
        if (std::abs(c[k]) > largest) o[k] = double(float(c[k]));
    return o;
}

Bounds Scene::localBounds() const {
    Bounds b;
    for (const glm::uvec3& t : triangles)
        for (int k = 0; k < 3; ++k) b.extend(vertices[t[k]]);
    return b;
}

Boundsd Scene::worldBounds() const {
    const Bounds l = localBounds();
    Boundsd b;
    if (l.empty()) return b;
    b.lo = origin + glm::dvec3(l.lo);
    b.hi = origin + glm::dvec3(l.hi);
    return b;
}

Bounds Scene::bounds() const {
    const Boundsd w = worldBounds();
    Bounds b;
    if (w.empty()) return b;
    for (int k = 0; k < 3; ++k) {
        float lo = float(w.lo[k]), hi = float(w.hi[k]);
        if (double(lo) > w.lo[k]) lo = std::nextafter(lo, -INFINITY);
        if (double(hi) < w.hi[k]) hi = std::nextafter(hi, INFINITY);
        b.lo[k] = lo;
        b.hi[k] = hi;
    }
    return b;
}

glm::dvec3 Scene::defaultLight() const {
    // In double: a box near the float range (vertices up to FLT_MAX are accepted) would put the
    // light past it in float.
    const Boundsd b = worldBounds();
    if (b.empty()) return origin + glm::dvec3(0.0, 1.0, 1.0);
    const glm::dvec3 c = 0.5 * (b.lo + b.hi), e = b.extent();
    const double s = glm::max(glm::max(e.x, e.y), e.z);
    return c + glm::dvec3(0.0, 0.5 * e.y + 0.5 * s, 0.5 * e.z + 0.5 * s);
}

glm::dvec3 Scene::lightPosition() const { return hasLight ? light : defaultLight(); }

glm::dvec3 cameraLight(const Camera& cam) {
    const glm::dvec3 view = cam.target - cam.eye;
    const double dist = glm::length(view);
    if (!(dist > 0.0)) return cam.eye;
    const glm::dvec3 f = view / dist;
    glm::dvec3 u = cam.up - glm::dot(cam.up, f) * f;
    u = glm::length(u) > 0.0 ? glm::normalize(u) : glm::dvec3(0.0);
    const glm::dvec3 r = glm::cross(f, u);
    return cam.eye + 0.6 * dist * u + 0.3 * dist * r - 0.25 * dist * f;
}

glm::dvec3 Scene::openSide() const {
    glm::dvec3 area(0.0);
    double total = 0.0;
    for (const glm::uvec3& t : triangles) {
        const glm::dvec3 a(vertices[t.x]), b(vertices[t.y]), c(vertices[t.z]);
        const glm::dvec3 n = 0.5 * glm::cross(b - a, c - a);
        area += n;
        total += glm::length(n);
    }
    const glm::dvec3 sides[4] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}};
    if (!(std::hypot(area.x, area.z) > kOpenSideFraction * total)) return sides[0];
    glm::dvec3 best = sides[0];
    for (const glm::dvec3& s : sides)
        if (glm::dot(area, s) > glm::dot(area, best)) best = s;
    return best;
}

Camera Scene::defaultCamera(uint32_t width, uint32_t height, double fovDeg) const {
    return Camera::defaultFrom(worldBounds(), openSide(), width, height, fovDeg);
}

std::vector<Light> Scene::frameLights(const Camera& cam) const {
    if (!lightFollowsCamera) return effectiveLights();
    Light l;
    l.position = cameraLight(cam);
    return {l};
}

double Scene::emissiveArea(size_t i) const {
    const uint32_t m = i < materialIds.size() ? materialIds[i] : 0;
    if (m >= materials.size() || !materials[m].emits()) return 0.0;
    const glm::uvec3 t = triangles[i];
    const glm::dvec3 a(vertices[t.x]), b(vertices[t.y]), c(vertices[t.z]);
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

bool Scene::emitsLight() const {
    for (size_t i = 0; i < triangles.size(); ++i)
        if (emissiveArea(i) > 0.0) return true;
    return false;
}

std::vector<Light> Scene::effectiveLights() const {
    if (!lights.empty()) return lights;
    if (!hasLight && emitsLight()) return {};
    Light l;
    l.position = lightPosition();
    return {l};
}

void Scene::addTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
    const uint32_t base = uint32_t(vertices.size());
    vertices.push_back(a);
    vertices.push_back(b);
    vertices.push_back(c);
    triangles.emplace_back(base, base + 1, base + 2);
    materialIds.push_back(material);
}

void Scene::setWorldVertices(const std::vector<glm::dvec3>& world) {
    Boundsd box;
    if (triangles.empty()) {
        for (const glm::dvec3& p : world) box.extend(p);
    } else {
        for (const glm::uvec3& t : triangles)
            for (int k = 0; k < 3; ++k)
                if (t[k] < world.size()) box.extend(world[t[k]]);
    }
    origin = chooseLocalOrigin(box);
    vertices.resize(world.size());
    for (size_t i = 0; i < world.size(); ++i) vertices[i] = glm::vec3(world[i] - origin);
}

void Scene::setOrigin(const glm::dvec3& o) {
    if (o == origin) return;
    const glm::dvec3 shift = origin - o;
    for (glm::vec3& v : vertices) v = glm::vec3(shift + glm::dvec3(v));
    origin = o;
}

bool Scene::recentre() {
    const glm::dvec3 o = chooseLocalOrigin(worldBounds());
    if (o == origin) return false;
    setOrigin(o);
    return true;
}

}  // namespace gt
