// Voxel walk through the adaptive grid, the same algorithm and float arithmetic as
// walkAdaptiveGrid in engine/accel/adaptive_grid.cpp (rules in adaptive_grid.h):
// clip to the region box, find the entry sub-voxel, then per voxel: exit distance and axis
// from its lattice box (ties to the higher axis), test its triangles, and step to the
// neighbouring lattice coordinate across the exit face (other axes: floor of the exit point
// clamped into the voxel) — integers, no epsilon nudging.

// Voxel containing lattice coordinate c: the per-sub-voxel map, or a descent of the split
// tree from the deepest node containing c's coarse cell (shared memory when cached).
uint lookupVoxel(ivec3 c) {
    uvec3 u = uvec3(c);
    if (!TREE_LOOKUP) return voxelMap[u.x + frame.gridRes.x * (u.y + frame.gridRes.y * u.z)];
    uvec3 cc = u >> frame.occupancy.w;
    uint ci = cc.x + frame.occupancy.x * (cc.y + frame.occupancy.y * cc.z);
    uint node = SHARED_CACHE ? sOccupancy[ci] : occupancy[ci];
    for (int depth = 0; depth < 64; ++depth) {
        LOOP_TICK();
        uvec2 nd = treeNodes[node];
        uint axis = nd.x & 3u;
        if (axis == 3u) break;
        uint coord = (axis == 0u) ? u.x : ((axis == 1u) ? u.y : u.z);
        node = (coord < (nd.x >> 2)) ? node + 1u : nd.y;
    }
    return treeNodes[node].y;
}

// The voxel's lattice box [lo, hi) from its 16-bit fields (shared/layout.h).
ivec3 voxelLo(AdaptiveVoxel v) { return ivec3(v.loXY & 0xFFFFu, v.loXY >> 16, v.loZhiX & 0xFFFFu); }
ivec3 voxelHi(AdaptiveVoxel v) { return ivec3(v.loZhiX >> 16, v.hiYZ & 0xFFFFu, v.hiYZ >> 16) + 1; }

bool traceAdaptive(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                   inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    vec3 gmin = frame.gridMin.xyz;
    ivec3 lat = ivec3(frame.gridRes.xyz);
    bvec3 zeroD = equal(d, vec3(0.0));
    vec3 invD = 1.0 / d;

    float tEnter, tLeave;
    if (!clipToGrid(o, invD, zeroD, tMin, tMax, tEnter, tLeave)) return false;

    vec3 invSub = frame.invCellSize.xyz;
    vec3 ss = frame.cellSize.xyz;
    bvec3 pos = greaterThan(d, vec3(0.0));
    ivec3 c = clamp(ivec3(floor((o + d * tEnter - gmin) * invSub)), ivec3(0), lat - 1);
    RayShear sh = makeShear(o, d);
    int maxSteps = lat.x + lat.y + lat.z + 3;
    for (int i = 0; i < maxSteps; ++i) {
        LOOP_TICK();
        if (COUNT_STATS) st.cells++;
        AdaptiveVoxel v = voxels[lookupVoxel(c)];
        ivec3 vlo = voxelLo(v), vhi = voxelHi(v);
        vec3 tFace = mix((gmin + vec3(mix(vlo, vhi, pos)) * ss - o) * invD, vec3(1.0 / 0.0), zeroD);
        float tExit = min(min(tFace.x, tFace.y), tFace.z);
        uint e = v.refStart + v.refCount;
        testRange(v.refStart, e, sh, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
        if (hitPrim != kMissPrim && (anyHit || hitT <= tExit)) break;
        if (tExit >= tLeave) break;
        bvec3 m = exitAxis(tFace);
        ivec3 next = clamp(ivec3(floor((o + d * tExit - gmin) * invSub)), vlo, vhi - 1);
        next = mix(next, mix(vlo - 1, vhi, pos), m);
        if (any(lessThan(next, ivec3(0))) || any(greaterThanEqual(next, lat))) break;
        c = next;
    }
    return hitPrim != kMissPrim;
}

// The same walk as one loop whose iterations either test one reference of the current voxel
// or step to the next voxel (if-if, as traceUniformFlat). Same voxels, tests and answers.
bool traceAdaptiveFlat(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                       inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    vec3 gmin = frame.gridMin.xyz;
    ivec3 lat = ivec3(frame.gridRes.xyz);
    bvec3 zeroD = equal(d, vec3(0.0));
    vec3 invD = 1.0 / d;

    float tEnter, tLeave;
    if (!clipToGrid(o, invD, zeroD, tMin, tMax, tEnter, tLeave)) return false;

    vec3 invSub = frame.invCellSize.xyz;
    vec3 ss = frame.cellSize.xyz;
    bvec3 pos = greaterThan(d, vec3(0.0));
    ivec3 c = clamp(ivec3(floor((o + d * tEnter - gmin) * invSub)), ivec3(0), lat - 1);
    RayShear sh = makeShear(o, d);
    int stepsLeft = lat.x + lat.y + lat.z + 3;
    uint k = 0u, e = 0u;
    bool inVoxel = false;
    float tExit = 0.0;
    vec3 tFace = vec3(0.0);
    ivec3 vlo = ivec3(0), vhi = ivec3(0);
    for (;;) {
        LOOP_TICK();
        if (k < e) {
            testRef(k, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
            if (REFS_PER_ITER > 1u) testRef(k + 1u, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
            if (REFS_PER_ITER > 2u) testRef(k + 2u, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
            if (REFS_PER_ITER > 3u) testRef(k + 3u, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
            k += REFS_PER_ITER;
            if (anyHit && hitPrim != kMissPrim) break;
            continue;
        }
        if (inVoxel) {
            if (hitPrim != kMissPrim && (anyHit || hitT <= tExit)) break;
            if (tExit >= tLeave) break;
            bvec3 m = exitAxis(tFace);
            ivec3 next = clamp(ivec3(floor((o + d * tExit - gmin) * invSub)), vlo, vhi - 1);
            next = mix(next, mix(vlo - 1, vhi, pos), m);
            if (any(lessThan(next, ivec3(0))) || any(greaterThanEqual(next, lat))) break;
            c = next;
        }
        if (--stepsLeft < 0) break;
        if (COUNT_STATS) st.cells++;
        AdaptiveVoxel v = voxels[lookupVoxel(c)];
        vlo = voxelLo(v);
        vhi = voxelHi(v);
        tFace = mix((gmin + vec3(mix(vlo, vhi, pos)) * ss - o) * invD, vec3(1.0 / 0.0), zeroD);
        tExit = min(min(tFace.x, tFace.y), tFace.z);
        k = v.refStart;
        e = v.refStart + v.refCount;
        inVoxel = true;
    }
    return hitPrim != kMissPrim;
}

// The walk of the grid this pipeline was built for (a specialization constant).
bool traceScene(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    if (GRID_KIND == kGridAdaptive && FLAT_LOOP) return traceAdaptiveFlat(o, d, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
    if (GRID_KIND == kGridAdaptive) return traceAdaptive(o, d, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
    if (FLAT_LOOP) return traceUniformFlat(o, d, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
    return traceUniform(o, d, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
}
