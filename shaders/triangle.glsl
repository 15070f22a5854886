// Watertight ray/triangle intersection (Woop, Benthin, Wald, JCGT 2013), single precision.
//
// Per ray: kz = axis of the largest |d|, kx, ky the other two (cyclically: the winding swap of
// the paper is not needed, see RayShear), shear S so the ray becomes the +z axis. Per triangle the vertices are sheared
// by the same per-ray map, so an edge shared by two triangles gets bit-identical edge functions
// (with opposite sign): no ray slips between them. `precise` keeps the compiler from fusing
// a*b - c*d into an fma, which would break that symmetry.

struct RayShear {
    vec3 o;
    // COMPACT_SHEAR: the rotation putting the largest |d| component last (kz; kx, ky the next
    // two, cyclically; as two flags) and the factors Sx = d[kx]/d[kz], Sy = d[ky]/d[kz],
    // Sz = 1/d[kz]. Woop et al. swap kx and ky when d[kz] < 0 to keep the winding; that only
    // negates u, v, w and det together, which neither the inside test nor t sees, so the
    // rotation stays cyclic. 3 floats and 2 flags live through the walk instead of 9 floats.
    vec3 s;
    bool kz0, kz1;
    // Else rows of the shear map: x' = dot(A, mx) = A[kx] - Sx·A[kz], y' = dot(A, my), z' = dot(A, mz).
    vec3 mx, my, mz;
};

// (v[kx], v[ky], v[kz]) of the compact shear's rotation.
// Component selects (mix with a bool vector is OpSelect), not branches: ?: on vectors becomes
// control flow in glslang's output, which llvmpipe runs as masked branches.
vec3 shearRotate(RayShear s, vec3 v) { return mix(mix(v, v.zxy, bvec3(s.kz1)), v.yzx, bvec3(s.kz0)); }

RayShear makeShear(vec3 o, vec3 d) {
    vec3 ad = abs(d);
    int kz = (ad.x > ad.y) ? ((ad.x > ad.z) ? 0 : 2) : ((ad.y > ad.z) ? 1 : 2);
    RayShear s;
    s.o = o;
    s.kz0 = kz == 0;
    s.kz1 = kz == 1;
    vec3 dr = shearRotate(s, d);
    float sz = 1.0 / dr.z;
    s.s = vec3(dr.x * sz, dr.y * sz, sz);
    // Row form (the same factors, so both forms give the same results).
    vec3 ez = vec3(equal(ivec3(0, 1, 2), ivec3(kz)));
    vec3 ex = vec3(equal(ivec3(0, 1, 2), ivec3((kz + 1) % 3)));
    vec3 ey = vec3(equal(ivec3(0, 1, 2), ivec3((kz + 2) % 3)));
    s.mx = ex - s.s.x * ez;
    s.my = ey - s.s.y * ez;
    s.mz = sz * ez;
    return s;
}

// The barycentrics of (v1, v2) and the determinant from the edge functions u, v, w; the
// inside test and the t numerator in *num. Shared by the test and the late barycentrics.
bool shearedEdges(RayShear s, vec3 v0, vec3 v1, vec3 v2, out float det, out float num, out vec2 vw) {
    vec3 a = v0 - s.o, b = v1 - s.o, c = v2 - s.o;
    // The sheared vertices. Fused or not, each is the same function of (vertex, ray) whichever
    // triangle it belongs to, which is all watertightness needs; only the edge functions below
    // must stay unfused. PRECISE_SHEAR keeps them unfused too (the CPU walk's arithmetic).
    float ax, ay, bx, by, cx, cy, az, bz, cz;
    if (COMPACT_SHEAR) {
        a = shearRotate(s, a);
        b = shearRotate(s, b);
        c = shearRotate(s, c);
        if (PRECISE_SHEAR) {
            precise float pax = a.x - s.s.x * a.z, pay = a.y - s.s.y * a.z;
            precise float pbx = b.x - s.s.x * b.z, pby = b.y - s.s.y * b.z;
            precise float pcx = c.x - s.s.x * c.z, pcy = c.y - s.s.y * c.z;
            ax = pax; ay = pay; bx = pbx; by = pby; cx = pcx; cy = pcy;
        } else {
            ax = a.x - s.s.x * a.z; ay = a.y - s.s.y * a.z;
            bx = b.x - s.s.x * b.z; by = b.y - s.s.y * b.z;
            cx = c.x - s.s.x * c.z; cy = c.y - s.s.y * c.z;
        }
        az = s.s.z * a.z; bz = s.s.z * b.z; cz = s.s.z * c.z;
    } else {
        if (PRECISE_SHEAR) {
            precise float pax = dot(a, s.mx), pay = dot(a, s.my);
            precise float pbx = dot(b, s.mx), pby = dot(b, s.my);
            precise float pcx = dot(c, s.mx), pcy = dot(c, s.my);
            ax = pax; ay = pay; bx = pbx; by = pby; cx = pcx; cy = pcy;
        } else {
            ax = dot(a, s.mx); ay = dot(a, s.my);
            bx = dot(b, s.mx); by = dot(b, s.my);
            cx = dot(c, s.mx); cy = dot(c, s.my);
        }
        az = dot(a, s.mz); bz = dot(b, s.mz); cz = dot(c, s.mz);
    }
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    det = u + v + w;
    num = u * az + v * bz + w * cz;
    vw = vec2(v, w);
    return !((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) && det != 0.0;
}

// Returns true for a hit with tMin < t < tMax; t and the barycentrics (of v1, v2) out.
bool intersectTriangle(RayShear s, vec3 v0, vec3 v1, vec3 v2, float tMin, float tMax,
                       out float t, out vec2 bary) {
    float det, num;
    vec2 vw;
    t = 0.0;
    bary = vec2(0.0);
    if (!shearedEdges(s, v0, v1, v2, det, num, vw)) return false;
    float tt = num / det;
    if (!(tt > tMin && tt < tMax)) return false;
    t = tt;
    bary = vw / det;
    return true;
}

// The barycentrics intersectTriangle gives for a triangle it reported hit (LATE_BARY: computed
// once after the walk instead of kept for every hit found; the same arithmetic, the same bits).
vec2 hitBarycentrics(RayShear s, vec3 v0, vec3 v1, vec3 v2) {
    float det, num;
    vec2 vw;
    shearedEdges(s, v0, v1, v2, det, num, vw);
    return vw / det;
}
