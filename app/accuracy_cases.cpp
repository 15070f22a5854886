#include "accuracy_cases.h"

#include <cmath>

namespace gt::acc {

Scene emptyScene(const char* name) {
    Scene s;
    s.name = name;
    s.materials.push_back({});
    return s;
}

void addQuad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    s.addTriangle(a, b, c, 0);
    s.addTriangle(a, c, d, 0);
}

Scene randomSoup(uint32_t n, uint64_t seed, float size) {
    Scene s = emptyScene("soup");
    Rng r(seed);
    for (uint32_t i = 0; i < n; ++i) {
        const glm::vec3 c = r.inBox(glm::vec3(-1), glm::vec3(1));
        const float sz = (i % 50 == 0) ? 1.5f : size;
        s.addTriangle(c, c + sz * r.inBox(glm::vec3(-1), glm::vec3(1)), c + sz * r.inBox(glm::vec3(-1), glm::vec3(1)), 0);
    }
    return s;
}

Scene tessellatedSphere(glm::vec3 c, float radius, int nu, int nv) {
    Scene s = emptyScene("sphere");
    std::vector<glm::vec3> v;
    auto at = [&](int i, int j) -> glm::vec3 {  // i around (mod nu), j from pole 0..nv
        if (j == 0) return c + glm::vec3(0, radius, 0);
        if (j == nv) return c + glm::vec3(0, -radius, 0);
        return v[size_t(j - 1) * nu + (i % nu)];
    };
    for (int j = 1; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
            v.push_back(c + radius * glm::vec3(glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph))));
        }
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const glm::vec3 a = at(i, j), b = at(i + 1, j), cc = at(i + 1, j + 1), d = at(i, j + 1);
            if (j != 0) s.addTriangle(a, b, cc, 0);
            if (j != nv - 1) s.addTriangle(a, cc, d, 0);
        }
    return s;
}

Scene tessellatedCube(float lo, float hi, int n) {
    Scene s = emptyScene("cube");
    auto p = [&](int i, int j, int k) {
        auto f = [&](int q) { return q == 0 ? lo : (q == n ? hi : float(lo + (double(hi) - lo) * q / n)); };
        return glm::vec3(f(i), f(j), f(k));
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int a = 0; a < n; ++a)
                for (int b = 0; b < n; ++b) {
                    auto q = [&](int da, int db) {
                        glm::ivec3 c;
                        c[axis] = side * n;
                        c[(axis + 1) % 3] = a + da;
                        c[(axis + 2) % 3] = b + db;
                        return p(c.x, c.y, c.z);
                    };
                    addQuad(s, q(0, 0), q(1, 0), q(1, 1), q(0, 1));
                }
    return s;
}

Scene transformed(const Scene& in, double scale, glm::dvec3 offset) {
    Scene s = in;
    for (auto& v : s.vertices) v = glm::vec3(glm::dvec3(v) * scale + offset);
    if (s.hasLight) s.light = glm::vec3(glm::dvec3(s.light) * scale + offset);
    return s;
}

glm::dvec3 floatRounded(const glm::dvec3& v) {
    glm::dvec3 out;
    for (int k = 0; k < 3; ++k) {
        volatile float f = float(v[k]);  // GCC 12 may drop a plain double(float(x)) round trip
        out[k] = double(f);
    }
    return out;
}

std::vector<View> closedMeshViews(uint32_t size, bool all) {
    const glm::vec3 c(0.1f, 0.05f, -0.02f);
    const Scene sphere = tessellatedSphere(c, 1.0f, 32, 16);
    const Scene cube = tessellatedCube(-1.0f, 1.0f, 5);
    const glm::vec3 sv = sphere.vertices[sphere.triangles[100].y];
    struct Spec {
        const char* name;
        const Scene* s;
        glm::dvec3 eye, target;
        bool quick;
    };
    const Spec specs[] = {{"sphere from centre at vertex", &sphere, glm::dvec3(c), glm::dvec3(sv), true},
                          {"sphere off-centre at vertex", &sphere, {0.3, -0.2, 0.1}, glm::dvec3(sv), false},
                          {"cube from centre at corner", &cube, {0, 0, 0}, {1, 1, 1}, true},
                          {"cube at edge vertex", &cube, {0.2, -0.3, 0.45}, {1, 0.2, -0.6}, false}};
    std::vector<View> out;
    for (const Spec& sp : specs) {
        if (!all && !sp.quick) continue;
        View v;
        v.name = sp.name;
        v.scene = *sp.s;
        v.cam.eye = sp.eye;
        v.cam.target = sp.target;
        v.cam.fovDeg = 90;
        v.width = v.height = size;
        out.push_back(std::move(v));
    }
    return out;
}

Scene plainBoxScene() {
    Scene s = emptyScene("plane-box");
    const int n = 8;
    auto g = [&](int i) { return float(-1.0 + 2.0 * i / n); };
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) addQuad(s, {g(i), 0, g(k)}, {g(i), 0, g(k + 1)}, {g(i + 1), 0, g(k + 1)}, {g(i + 1), 0, g(k)});
    const float b = 0.3f, h = 0.5f;
    auto bx = [&](int i) { return float(-b + b * i); };  // -b, 0, b
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            auto y = [&](int q) { return float(h * q / 2.0); };
            addQuad(s, {bx(i), h, bx(j)}, {bx(i), h, bx(j + 1)}, {bx(i + 1), h, bx(j + 1)}, {bx(i + 1), h, bx(j)});  // top
            addQuad(s, {bx(i), y(j), b}, {bx(i + 1), y(j), b}, {bx(i + 1), y(j + 1), b}, {bx(i), y(j + 1), b});        // +z
            addQuad(s, {bx(i), y(j), -b}, {bx(i), y(j + 1), -b}, {bx(i + 1), y(j + 1), -b}, {bx(i + 1), y(j), -b});   // -z
            addQuad(s, {b, y(j), bx(i)}, {b, y(j + 1), bx(i)}, {b, y(j + 1), bx(i + 1)}, {b, y(j), bx(i + 1)});       // +x
            addQuad(s, {-b, y(j), bx(i)}, {-b, y(j), bx(i + 1)}, {-b, y(j + 1), bx(i + 1)}, {-b, y(j + 1), bx(i)});   // -x
        }
    s.hasLight = true;
    s.light = {1.0f, 1.3f, 0.8f};
    return s;
}

View shadowView(const Placement& p, uint32_t width, uint32_t height) {
    View v;
    v.name = "plane-box " + p.name;
    Scene base = plainBoxScene();
    glm::dmat3 turn(1.0);
    if (p.tilted) {
        const glm::dvec3 axis = glm::normalize(glm::dvec3(1.0, 0.3, 0.2));
        const double a = M_PI / 6, c = std::cos(a), s = std::sin(a);
        // Rodrigues: R = c I + s [axis]x + (1 - c) axis axis^T (columns).
        const glm::dmat3 k(0, axis.z, -axis.y, -axis.z, 0, axis.x, axis.y, -axis.x, 0);
        turn = c * glm::dmat3(1.0) + s * k + (1 - c) * glm::outerProduct(axis, axis);
        for (glm::vec3& q : base.vertices) q = glm::vec3(turn * glm::dvec3(q));
        base.light = glm::vec3(turn * glm::dvec3(base.light));
    }
    v.scene = transformed(base, p.scale, p.offset);
    v.cam.eye = floatRounded(turn * glm::dvec3(0.0, 1.8, 2.0) * p.scale + p.offset);
    v.cam.target = turn * glm::dvec3(0.0, 0.0, -0.2) * p.scale + p.offset;
    v.cam.up = turn * glm::dvec3(0.0, 1.0, 0.0);
    v.cam.fovDeg = 60;
    v.width = width;
    v.height = height;
    return v;
}

Scene axisScene() {
    Scene s = randomSoup(600, 11);
    for (float c : {-0.5f, 0.0f, 0.5f}) {
        addQuad(s, {c, -0.8f, -0.8f}, {c, 0.8f, -0.8f}, {c, 0.8f, 0.8f}, {c, -0.8f, 0.8f});
        addQuad(s, {-0.8f, c, -0.8f}, {-0.8f, c, 0.8f}, {0.8f, c, 0.8f}, {0.8f, c, -0.8f});
    }
    return s;
}

std::vector<glm::vec3> axisDirections() {
    std::vector<glm::vec3> out;
    for (int axis = 0; axis < 3; ++axis)
        for (float sgn : {1.0f, -1.0f})
            for (int zs = 0; zs < 4; ++zs) {
                glm::vec3 d;
                d[axis] = sgn;
                d[(axis + 1) % 3] = (zs & 1) ? -0.0f : 0.0f;
                d[(axis + 2) % 3] = (zs & 2) ? -0.0f : 0.0f;
                out.push_back(d);
            }
    return out;
}

namespace {

// Lattice of a grid: origin, cell (sub-voxel) size, cells per axis.
struct Lattice {
    glm::vec3 lo, cell;
    glm::uvec3 n;
};
Lattice latticeOf(const Scene& s, bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao) {
    if (adaptive) {
        const AdaptiveGrid g = buildAdaptiveGrid(s, ao);
        return {g.box.lo, g.subSize, g.lattice};
    }
    const UniformGrid g = buildUniformGrid(s, uo);
    return {g.box.lo, g.cellSize, g.res};
}

// Quads on the six faces of [-1,1]^3 and 240 triangles lying exactly in cell (sub-voxel) planes
// of the grid built over the same box with as many triangles (traversal_test.cpp planeScene).
Scene planeScene(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao, float& firstYPlane,
                 std::vector<float>* planes = nullptr) {
    Scene base = emptyScene("planes");
    for (float f : {-1.0f, 1.0f}) {
        addQuad(base, {f, -1, -1}, {f, 1, -1}, {f, 1, 1}, {f, -1, 1});
        addQuad(base, {-1, f, -1}, {-1, f, 1}, {1, f, 1}, {1, f, -1});
        addQuad(base, {-1, -1, f}, {1, -1, f}, {1, 1, f}, {-1, 1, f});
    }
    Scene first = base;
    Rng r(5);
    const int kPlaneTris = 240;
    for (int i = 0; i < kPlaneTris; ++i) {
        const glm::vec3 c = r.inBox(glm::vec3(-0.9f), glm::vec3(0.9f));
        first.addTriangle(c, c + glm::vec3(0.2f, 0, 0), c + glm::vec3(0, 0.2f, 0), 0);
    }
    const Lattice l = latticeOf(first, adaptive, uo, ao);
    Scene s = base;
    Rng r2(6);
    firstYPlane = 0.0f;
    for (int i = 0; i < kPlaneTris; ++i) {
        const int axis = i % 3;
        const uint32_t k = 1 + r2.next() % (l.n[axis] - 1);
        const float plane = l.lo[axis] + float(k) * l.cell[axis];
        if (axis == 1 && i == 1) firstYPlane = plane;
        if (planes) planes[axis].push_back(plane);
        glm::vec3 a = r2.inBox(glm::vec3(-0.8f), glm::vec3(0.6f)), b = a, c = a;
        a[axis] = b[axis] = c[axis] = plane;
        b[(axis + 1) % 3] += 0.3f;
        c[(axis + 2) % 3] += 0.3f;
        s.addTriangle(a, b, c, 0);
    }
    return s;
}

}  // namespace

std::vector<View> traversalViews(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao,
                                 uint32_t size, bool all) {
    std::vector<View> out;
    const char* grid = adaptive ? "sub-voxel" : "cell";
    // Lattice diagonal: the eye on a lattice point a quarter in, looking along the cell diagonal
    // (the centre pixel of an odd image passes through lattice points only).
    {
        View v;
        v.scene = randomSoup(500, 12);
        const Lattice l = latticeOf(v.scene, adaptive, uo, ao);
        const glm::dvec3 eye = glm::dvec3(l.lo + l.cell * glm::vec3(glm::ivec3(l.n / 4u)));
        v.name = std::string("lattice diagonal from a ") + grid + " corner";
        v.cam.eye = eye;
        v.cam.target = eye + (adaptive ? glm::dvec3(l.cell) : glm::dvec3(1, 1, 1));
        v.cam.fovDeg = 30;
        v.width = v.height = size;
        out.push_back(std::move(v));
    }
    // Axis-parallel: the eye on a lattice point at the middle, the centre pixel exactly along an axis.
    {
        const Scene s = axisScene();
        const Lattice l = latticeOf(s, adaptive, uo, ao);
        const glm::dvec3 eye = glm::dvec3(l.lo + l.cell * glm::vec3(glm::ivec3(l.n / 2u)));
        const struct {
            const char* name;
            glm::dvec3 f, up;
        } views[] = {{"+x", {1, 0, 0}, {0, 1, 0}}, {"-y", {0, -1, 0}, {1, 0, 0}}, {"-z", {0, -0.0, -1}, {0, -1, 0}},
                     {"-x", {-1, -0.0, 0}, {0, 0, -1}}, {"+y", {0, 1, 0}, {0, 0, 1}}, {"+z", {0, 0, 1}, {0, 1, 0}}};
        int k = 0;
        for (const auto& a : views) {
            if (!all && k++ >= 3) break;
            View v;
            v.scene = s;
            v.name = std::string("axis-parallel ") + a.name + " from a " + grid + " lattice point";
            v.cam.eye = eye;
            v.cam.target = eye + a.f;
            v.cam.up = a.up;
            v.cam.fovDeg = 20;
            v.width = v.height = size;
            out.push_back(std::move(v));
        }
    }
    // Grazing: triangles in cell planes, the eye on one of them, looking along it.
    {
        View v;
        float yPlane = 0;
        v.scene = planeScene(adaptive, uo, ao, yPlane);
        v.name = std::string("grazing along ") + grid + " planes";
        v.cam.eye = glm::dvec3(0.05, double(yPlane), 0.9);
        v.cam.target = v.cam.eye + glm::dvec3(0, 0, -1);
        v.cam.fovDeg = 70;
        v.width = size + size / 2;
        v.height = size;
        out.push_back(std::move(v));
    }
    return out;
}

namespace {

// Grazing: rays in the planes holding triangles (exact +0 / -0 normal component), 1e-7 off
// them and through them, and rays aimed at the plane triangles.
RayCase grazingRays(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao, int scale) {
    const char* grid = adaptive ? "sub-voxel" : "cell";
    RayCase rc;
    float yPlane = 0;
    std::vector<float> planes[3];
    rc.scene = planeScene(adaptive, uo, ao, yPlane, planes);
    rc.name = std::string("rays in ") + grid + " planes (CPU walk)";
    Rng r(31);
    for (int i = 0; i < 1500 * scale; ++i) {
        const int axis = i % 3;
        const std::vector<float>& pl = planes[axis];
        const float plane = (i % 5 == 0) ? (i % 2 ? -1.0f : 1.0f) : pl[r.next() % pl.size()];
        glm::vec3 o = r.inBox(glm::vec3(-1.2f), glm::vec3(1.2f));
        o[axis] = plane;
        glm::vec3 d = r.dir();
        switch (i % 4) {
            case 0: d[axis] = 0.0f; break;
            case 1: d[axis] = -0.0f; break;
            case 2: d[axis] = std::copysign(1e-7f, d[axis]); break;
            default: break;
        }
        if (glm::length(d) == 0.0f) continue;
        d = glm::normalize(d);
        if (i % 4 < 2) d[axis] = (i % 4) ? -0.0f : 0.0f;
        rc.origins.push_back(o);
        rc.dirs.push_back(d);
        const glm::uvec3 tri = rc.scene.triangles[12 + r.next() % (rc.scene.triangles.size() - 12)];
        const glm::vec3 target = (rc.scene.vertices[tri.x] + rc.scene.vertices[tri.y] + rc.scene.vertices[tri.z]) / 3.0f;
        const glm::vec3 o2 = r.inBox(glm::vec3(-0.95f), glm::vec3(0.95f));
        if (glm::length(target - o2) > 1e-3f) {
            rc.origins.push_back(o2);
            rc.dirs.push_back(glm::normalize(target - o2));
        }
    }
    return rc;
}

// Lattice points, edge midpoints and corners, along (±1, ±1, ±1) and cell diagonals.
RayCase latticeRays(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao, int scale) {
    const char* grid = adaptive ? "sub-voxel" : "cell";
    RayCase rc;
    rc.scene = randomSoup(500, 12);
    rc.name = std::string("rays through ") + grid + " lattice points and edges (CPU walk)";
    const Lattice l = latticeOf(rc.scene, adaptive, uo, ao);
    std::vector<glm::vec3> dirs;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x || y || z) dirs.push_back(glm::normalize(glm::vec3(x, y, z)));
    const glm::vec3 cs = l.cell;
    dirs.push_back(glm::normalize(cs));
    dirs.push_back(glm::normalize(glm::vec3(-cs.x, cs.y, -cs.z)));
    dirs.push_back(glm::normalize(glm::vec3(cs.x, -cs.y, 0.0f)));
    dirs.push_back(glm::normalize(glm::vec3(2 * cs.x, cs.y, 0.0f)));
    Rng r(22);
    for (int i = 0; i < 40 * scale; ++i) {
        const glm::vec3 ou =
            l.lo + cs * glm::vec3(glm::ivec3(r.next() % (l.n.x + 1), r.next() % (l.n.y + 1), r.next() % (l.n.z + 1)));
        glm::vec3 oe = ou;
        oe[i % 3] += 0.5f * cs[i % 3];
        for (const glm::vec3& d : dirs)
            for (const glm::vec3& o : {ou, oe}) {
                rc.origins.push_back(o);
                rc.dirs.push_back(d);
            }
    }
    return rc;
}

// Axis-parallel rays with every zero component +0 and -0, from lattice points, anywhere and outside.
RayCase axisRays(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao, int scale) {
    const char* grid = adaptive ? "sub-voxel" : "cell";
    RayCase rc;
    rc.scene = axisScene();
    rc.name = std::string("axis-parallel rays, signed zeros, from ") + grid + " lattice points (CPU walk)";
    const Lattice l = latticeOf(rc.scene, adaptive, uo, ao);
    const glm::vec3 lo = l.lo, hi = l.lo + l.cell * glm::vec3(l.n);
    Rng r(21);
    for (const glm::vec3& d : axisDirections())
        for (int i = 0; i < 60 * scale; ++i) {
            glm::vec3 o;
            switch (i % 3) {
                case 0: o = r.inBox(lo, hi); break;
                case 1: o = lo + l.cell * glm::vec3(glm::ivec3(r.next() % l.n.x, r.next() % l.n.y, r.next() % l.n.z)); break;
                default: o = r.inBox(lo, hi) - 3.0f * d * (hi - lo);
            }
            rc.origins.push_back(o);
            rc.dirs.push_back(d);
        }
    return rc;
}

}  // namespace

std::vector<RayCase> traversalRays(bool adaptive, const GridBuildOptions& uo, const AdaptiveBuildOptions& ao, bool all) {
    const int scale = all ? 2 : 1;
    std::vector<RayCase> out;
    out.push_back(grazingRays(adaptive, uo, ao, scale));
    out.push_back(latticeRays(adaptive, uo, ao, scale));
    out.push_back(axisRays(adaptive, uo, ao, scale));
    return out;
}

}  // namespace gt::acc
