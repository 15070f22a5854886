// Voxel walk through the adaptive grid, the same algorithm and float arithmetic as
// walkAdaptiveGrid in engine/accel/adaptive_grid.cpp (rules in adaptive_grid.h):
// clip to the region box, find the entry sub-voxel, then per voxel: exit distance and axis
// from its walk box (its own lattice box or the expanded one; ties to the higher axis), test
// its triangles, and step to the neighbouring lattice coordinate across the exit face (other
// axes: floor of the exit point clamped into the walk box, never behind the current
// coordinate) — integers, no epsilon nudging.
#include "walk_common.glsl"

// Voxel containing lattice coordinate c: the per-sub-voxel map, or a descent
// of the split tree from the deepest node containing c's coarse cell (from shared memory when
// the workgroup cached the start nodes).
uint lookupVoxel(ivec3 c) {
    uvec3 u = uvec3(c);
    if (!TREE_LOOKUP) {
        uint i = u.x + frame.gridRes.x * (u.y + frame.gridRes.y * u.z);
        return TEXEL_LOADS ? texelFetch(voxelMapTexel, int(i)).x : voxelMap[i];
    }
    uvec3 cc = u >> frame.occupancy.w;
    uint ci = cc.x + frame.occupancy.x * (cc.y + frame.occupancy.y * cc.z);
    uint node = SHARED_CACHE ? sOccupancy[ci] : lookupWord(ci);
    for (int depth = 0; depth < 64; ++depth) {
        LOOP_TICK();
        uvec2 nd = treeNode(node);
        uint axis = nd.x & 3u;
        if (axis == 3u) break;
        uint coord = (axis == 0u) ? u.x : ((axis == 1u) ? u.y : u.z);
        node = (coord < (nd.x >> 2)) ? node + 1u : nd.y;
    }
    return treeNode(node).y;
}

// Voxel vi as shared/layout.h declares it, from one aligned 16-byte load (the constructor takes
// the fields in the header's order; sizeof(AdaptiveVoxel) == 16 is asserted there).
AdaptiveVoxel loadVoxel(uint vi) {
    uvec4 v = TEXEL_LOADS ? texelFetch(voxelsTexel, int(vi)) : voxels[vi];
    return AdaptiveVoxel(v.x, v.y, v.z, v.w);
}
// The voxel's walk box [lo, hi) from its 16-bit fields (shared/layout.h).
ivec3 voxelLo(AdaptiveVoxel v) { return ivec3(latticeLow(v.loXY), latticeHigh(v.loXY), latticeLow(v.loZhiX)); }
ivec3 voxelHi(AdaptiveVoxel v) { return ivec3(latticeHigh(v.loZhiX), latticeLow(v.hiYZ), latticeHigh(v.hiYZ)) + 1; }

// State of one ray's walk through the adaptive grid.
struct AdaptiveWalk {
    vec3 o, d, invD;
    bvec3 zeroD, pos;
    ivec3 lat, c;        // lattice size, current lattice coordinate
    ivec3 vlo, vhi;      // current voxel's walk box
    vec3 tFace;          // per-axis distance to its far faces
    float tExit, tLeave;
};

// Clips the ray to the region and finds its entry sub-voxel; false if it misses the region.
bool adaptiveBegin(vec3 o, vec3 d, float tMin, float tMax, out AdaptiveWalk w) {
    w.o = o;
    w.d = d;
    w.lat = ivec3(frame.gridRes.xyz);
    w.zeroD = equal(d, vec3(0.0));
    w.invD = 1.0 / d;
    float tEnter;
    if (!clipToGrid(o, w.invD, w.zeroD, tMin, tMax, tEnter, w.tLeave)) return false;
    w.pos = greaterThan(d, vec3(0.0));
    w.c = clamp(ivec3(floor((o + d * tEnter - frame.gridMin.xyz) * frame.invCellSize.xyz)), ivec3(0), w.lat - 1);
    return true;
}

// Enters the voxel containing the current coordinate: its walk box, exit distances and
// references.
void adaptiveEnter(inout AdaptiveWalk w, out uint b, out uint e) {
    uint vi = lookupVoxel(w.c);
    AdaptiveVoxel v = loadVoxel(vi);
    w.vlo = voxelLo(v);
    w.vhi = voxelHi(v);
    w.tFace = mix((frame.gridMin.xyz + vec3(mix(w.vlo, w.vhi, w.pos)) * frame.cellSize.xyz - w.o) * w.invD,
                  vec3(1.0 / 0.0), w.zeroD);
    w.tExit = min(min(w.tFace.x, w.tFace.y), w.tFace.z);
    b = v.refStart;
    e = loadVoxel(vi + 1u).refStart;  // the next voxel's start (a sentinel ends the array)
}

// The neighbouring lattice coordinate across the exit face (integers, no nudging); false when
// the walk leaves the lattice.
bool adaptiveStep(inout AdaptiveWalk w) {
    bvec3 m = exitAxis(w.tFace);
    ivec3 next = clamp(ivec3(floor((w.o + w.d * w.tExit - frame.gridMin.xyz) * frame.invCellSize.xyz)), w.vlo, w.vhi - 1);
    // Never behind the current coordinate (rounding at an edge could step back, and with
    // expanded walk boxes, which overlap, back into the box just left).
    next = mix(min(next, w.c), max(next, w.c), w.pos);
    next = mix(next, mix(w.vlo - 1, w.vhi, w.pos), m);
    if (outsideGrid(next, w.lat)) return false;
    w.c = next;
    return true;
}

bool traceAdaptive(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                   inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    AdaptiveWalk w;
    if (!adaptiveBegin(o, d, tMin, tMax, w)) return false;
    RayShear sh = makeShear(o, d);
    int maxSteps = w.lat.x + w.lat.y + w.lat.z + 3;
    for (int i = 0; i < maxSteps; ++i) {
        LOOP_TICK();
        if (COUNT_PIXEL) st.cells++;
        uint b, e;
        adaptiveEnter(w, b, e);
        testRange(b, e, sh, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
        if (walkEndsHere(hitPrim, hitT, anyHit, w.tExit, w.tLeave)) break;
        if (!adaptiveStep(w)) break;
    }
    return hitPrim != kMissPrim;
}
