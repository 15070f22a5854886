// Watertight ray/triangle intersection (Woop, Benthin, Wald, JCGT 2013), single precision.
//
// Per ray: kz = axis of the largest |d|, kx, ky the other two (cyclically: the winding swap of
// the paper is not needed, see makeShear), shear S so the ray becomes the +z axis. Per triangle the vertices are sheared
// by the same per-ray map, so an edge shared by two triangles gets bit-identical edge functions
// (with opposite sign): no ray slips between them. `precise` keeps the compiler from fusing
// a*b - c*d into an fma, which would break that symmetry.

struct RayShear {
    vec3 o;
    vec3 mx;  // row of the shear map giving x' = A[kx] - Sx·A[kz]
    vec3 my;  // y' = A[ky] - Sy·A[kz]
    vec3 mz;  // z' = Sz·A[kz]
};

// kx, ky follow kz cyclically: Woop et al. swap them when d[kz] < 0 to keep the winding, which
// only negates u, v, w and det together; neither the inside test nor t sees that. The map is
// kept as three rows (docs/tried-and-removed.md lists the compact forms measured against it).
RayShear makeShear(vec3 o, vec3 d) {
    vec3 ad = abs(d);
    int kz = (ad.x > ad.y) ? ((ad.x > ad.z) ? 0 : 2) : ((ad.y > ad.z) ? 1 : 2);
    int kx = (kz + 1) % 3;
    int ky = (kx + 1) % 3;
    vec3 dr = mix(mix(d, d.zxy, bvec3(kz == 1)), d.yzx, bvec3(kz == 0));  // (d[kx], d[ky], d[kz]) by selects
    float sz = 1.0 / dr.z;
    vec3 ez = vec3(equal(ivec3(0, 1, 2), ivec3(kz)));
    vec3 ex = vec3(equal(ivec3(0, 1, 2), ivec3(kx)));
    vec3 ey = vec3(equal(ivec3(0, 1, 2), ivec3(ky)));
    RayShear s;
    s.o = o;
    s.mx = ex - (dr.x * sz) * ez;
    s.my = ey - (dr.y * sz) * ez;
    s.mz = sz * ez;
    return s;
}

// Returns true for a hit with tMin < t < tMax; t and the barycentrics (of v1, v2) out. The
// inside test comes before the determinant and t, so a miss returns without computing them.
bool intersectTriangle(RayShear s, vec3 v0, vec3 v1, vec3 v2, float tMin, float tMax,
                       out float t, out vec2 bary) {
    vec3 a = v0 - s.o, b = v1 - s.o, c = v2 - s.o;
    // The sheared vertices: each is the same function of (vertex, ray) whichever triangle it
    // belongs to; `precise` keeps them unfused as the CPU walk computes them (a driver may still
    // fuse a dot product's terms, which keeps the test watertight: only the edge functions
    // below must stay unfused).
    precise float ax = dot(a, s.mx), ay = dot(a, s.my);
    precise float bx = dot(b, s.mx), by = dot(b, s.my);
    precise float cx = dot(c, s.mx), cy = dot(c, s.my);
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    t = 0.0;
    bary = vec2(0.0);
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    float det = u + v + w;
    if (det == 0.0) return false;
    float tt = (u * dot(a, s.mz) + v * dot(b, s.mz) + w * dot(c, s.mz)) / det;
    if (!(tt > tMin && tt < tMax)) return false;
    t = tt;
    bary = vec2(v, w) / det;
    return true;
}
