// What both grids' walks share (dda_uniform.glsl, dda_adaptive.glsl): per-ray counters, the
// exit-axis tie rule, clipping to the grid box, and testing a cell's or voxel's references.
// The CPU walks (engine/accel/*_dda.cpp, adaptive_grid.cpp) follow the same rules in the same
// float arithmetic.
#ifndef GT_WALK_COMMON_GLSL
#define GT_WALK_COMMON_GLSL

struct TraceStats {
    uint cells;  // cells (or voxels) visited
    uint tris;   // triangles tested
};

// The axis whose boundary is nearest, as a component mask; on ties the higher axis
// (z, then y, then x), the same comparison chain as the CPU walks.
bvec3 exitAxis(vec3 t) {
    int axis = (t.x < t.y) ? ((t.x < t.z) ? 0 : 2) : ((t.y < t.z) ? 1 : 2);
    return equal(ivec3(axis), ivec3(0, 1, 2));
}

// Clips [tMin, tMax] of the ray to the grid box (slab test; an axis with d == +-0 only checks
// that the origin lies in its slab). Both grids clip by this rule.
bool clipToGrid(vec3 o, vec3 invD, bvec3 zeroD, float tMin, float tMax, out float tEnter, out float tLeave) {
    vec3 gmin = frame.gridMin.xyz, gmax = frame.gridMax.xyz;
    vec3 t0 = (gmin - o) * invD;
    vec3 t1 = (gmax - o) * invD;
    vec3 tLo = mix(min(t0, t1), vec3(-1.0 / 0.0), zeroD);
    vec3 tHi = mix(max(t0, t1), vec3(1.0 / 0.0), zeroD);
    tEnter = max(max(tLo.x, tLo.y), max(tLo.z, tMin));
    tLeave = min(min(tHi.x, tHi.y), min(tHi.z, tMax));
    uvec3 outsideSlab = uvec3(lessThan(o, gmin)) | uvec3(greaterThan(o, gmax));
    return !any(bvec3(uvec3(zeroD) & outsideSlab)) && tEnter <= tLeave;
}

bool outsideGrid(ivec3 c, ivec3 res) { return any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, res)); }

// Tests reference k and keeps the nearer hit. Refs within a cell ascend, so of equal t the
// lower triangle index stays (the strict t < hitT below).
void testRef(uint k, RayShear sh, float tMin, float tMax, uint skipPrim, inout float hitT, inout uint hitPrim,
             inout vec2 hitBary, inout TraceStats st) {
    uint tri;
    vec3 v0, v1, v2;
    if (INLINE_TRIS) {
        // The reference's own copy of its triangle: one dependent load fewer.
        vec4 a = TEXEL_LOADS ? texelFetch(refTrisTexel, int(3u * k)) : refTris[3u * k];
        tri = floatBitsToUint(a.w);
        if (tri == skipPrim) return;
        v0 = a.xyz;
        v1 = (TEXEL_LOADS ? texelFetch(refTrisTexel, int(3u * k + 1u)) : refTris[3u * k + 1u]).xyz;
        v2 = (TEXEL_LOADS ? texelFetch(refTrisTexel, int(3u * k + 2u)) : refTris[3u * k + 2u]).xyz;
    } else {
        tri = gridRef(k);
        if (tri == skipPrim) return;
        v0 = triVert(3u * tri).xyz;
        v1 = triVert(3u * tri + 1u).xyz;
        v2 = triVert(3u * tri + 2u).xyz;
    }
    if (COUNT_PIXEL) st.tris++;
    float t;
    vec2 bary;
    if (intersectTriangle(sh, v0, v1, v2, tMin, min(hitT, tMax), t, bary)) {
        hitT = t;
        hitPrim = tri;
        hitBary = bary;
    }
}

// Tests references [b, e); an any-hit query stops at the first hit.
void testRange(uint b, uint e, RayShear sh, float tMin, float tMax, bool anyHit, uint skipPrim, inout float hitT,
               inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    for (uint k = b; k < e; ++k) {
        LOOP_TICK();
        testRef(k, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
        if (anyHit && hitPrim != kMissPrim) break;
    }
}

// After a cell's (or voxel's) references: the walk ends with a hit that lies within the cell
// (so it is the nearest; any hit for an any-hit query), or when the segment ends in it.
bool walkEndsHere(uint hitPrim, float hitT, bool anyHit, float tExit, float tLeave) {
    return (hitPrim != kMissPrim && (anyHit || hitT <= tExit)) || tExit >= tLeave;
}

#endif  // GT_WALK_COMMON_GLSL
