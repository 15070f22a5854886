// 3DDDA through the uniform grid (Amanatides & Woo 1987), the same algorithm as the CPU
// traversal in engine/accel/uniform_grid_dda.cpp.
//
// Rules (see README "Traversal rules"):
// - The ray is clipped to the grid box; a direction component of +0 or -0 never steps on that
//   axis (its boundary distance is +inf) and such a ray misses if its origin is outside that slab.
// - The entry cell is floor((p - min) / cellSize) of the entry point, clamped into the grid.
// - Each step moves across the nearest boundary; on equal distances the axis with the higher
//   index (z, then y, then x) steps first, so the cells meeting at an edge or corner are each
//   visited (with zero length), none skipped and none twice.
// - A hit found in a cell ends the walk only when its t is not beyond the cell's exit, so the
//   first hit accepted is the nearest; hits beyond stay candidates for later cells.
// - Empty macro blocks (2^shift cells per axis, occupancy bit clear) are crossed in one step:
//   from the block's exit distance and axis (same tie rule), the next cell is the neighbour
//   across that face; on the other axes floor() of the exit point, clamped into the block and
//   never behind the current cell, so progress is monotone on every axis. With empty radii
//   (EMPTY_RADII) a block of radius D is crossed with the whole cube of blocks within
//   Chebyshev distance D - 1 of it (all empty), by the same rule.
// - The walk takes at most nx + ny + nz + 3 steps (each step advances one axis by >= 1 cell).

struct TraceStats {
    uint cells;
    uint tris;
};

// Occupancy bit of a macro block (2^shift cells per axis): from shared memory when the
// workgroup cached it, else from the storage buffer.
bool blockOccupied(uvec3 block) {
    uint i = block.x + frame.occupancy.x * (block.y + frame.occupancy.y * block.z);
    return occupancyBit(SHARED_CACHE ? sOccupancy[occupancyWord(i)] : occupancy[occupancyWord(i)], i);
}

// 0 for an occupied block; else how far the empty space around it reaches, in blocks: 1 for
// the block alone, D for the cube of blocks within D - 1 of it (EMPTY_RADII).
uint blockEmptyRadius(uvec3 block) {
    if (!EMPTY_RADII) return blockOccupied(block) ? 0u : 1u;
    uint i = block.x + frame.occupancy.x * (block.y + frame.occupancy.y * block.z);
    return radiusByte(occupancy[radiusWord(i)], i);
}

// The axis whose boundary is nearest, as a component mask; on ties the higher axis
// (z, then y, then x), the same comparison chain as the CPU walks.
bvec3 exitAxis(vec3 t) {
    int axis = (t.x < t.y) ? ((t.x < t.z) ? 0 : 2) : ((t.y < t.z) ? 1 : 2);
    return equal(ivec3(axis), ivec3(0, 1, 2));
}

// Clips [tMin, tMax] of the ray to the grid box (slab test; an axis with d == +-0 only checks
// that the origin lies in its slab). Shared by both grids' walks (same box rule).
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

// Mailbox: the last MAILBOX triangles this ray tested (kMissPrim = empty), newest in .x of
// gMail0. A triangle that overlaps several cells is tested once per ray: its first test already
// merged its hit (if nearer) into the ray's candidate, and a repeat gives the same t, which the
// strict t < hitT would not take, so skipping repeats never changes a result.
uvec4 gMail0 = uvec4(kMissPrim), gMail1 = uvec4(kMissPrim);

void mailboxReset() {
    gMail0 = uvec4(kMissPrim);
    gMail1 = uvec4(kMissPrim);
}

// True if tri was tested already; else remembers it (the oldest entry drops out).
bool mailboxSeen(uint tri) {
    if (MAILBOX == 0u) return false;
    if (any(equal(gMail0, uvec4(tri)))) return true;
    if (MAILBOX > 4u && any(equal(gMail1, uvec4(tri)))) return true;
    if (MAILBOX > 4u) gMail1 = uvec4(gMail0.w, gMail1.xyz);
    gMail0 = uvec4(tri, gMail0.xyz);
    return false;
}

// Tests reference k (if k < e) and keeps the nearer hit. Refs within a cell ascend, so of
// equal t the lower triangle index stays (the strict t < hitT below).
void testRef(uint k, uint e, RayShear sh, float tMin, float tMax, uint skipPrim, inout float hitT,
             inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    if (k >= e) return;
    uint tri;
    vec3 v0, v1, v2;
    if (INLINE_TRIS) {
        // The reference's own copy of its triangle: one dependent load fewer.
        vec4 a = refTris[3u * k];
        tri = floatBitsToUint(a.w);
        if (tri == skipPrim || mailboxSeen(tri)) return;
        v0 = a.xyz;
        v1 = refTris[3u * k + 1u].xyz;
        v2 = refTris[3u * k + 2u].xyz;
    } else {
        tri = refs[k];
        if (tri == skipPrim || mailboxSeen(tri)) return;
        v0 = triVerts[3u * tri].xyz;
        v1 = triVerts[3u * tri + 1u].xyz;
        v2 = triVerts[3u * tri + 2u].xyz;
    }
    if (COUNT_STATS) st.tris++;
    float t;
    vec2 bary;
    if (intersectTriangle(sh, v0, v1, v2, tMin, min(hitT, tMax), t, bary)) {
        hitT = t;
        hitPrim = tri;
        if (!LATE_BARY) hitBary = bary;
    }
}

// Tests references k .. k + REFS_PER_ITER - 1 (those below e).
void testRefs(uint k, uint e, RayShear sh, float tMin, float tMax, uint skipPrim, inout float hitT,
              inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    testRef(k, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
    if (REFS_PER_ITER > 1u) testRef(k + 1u, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
    if (REFS_PER_ITER > 2u) testRef(k + 2u, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
    if (REFS_PER_ITER > 3u) testRef(k + 3u, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
}

// Tests references [b, e), REFS_PER_ITER per loop iteration (one measured best on both the
// H100/H200 and llvmpipe, which runs masked-off code too); an any-hit query stops at the first.
void testRange(uint b, uint e, RayShear sh, float tMin, float tMax, bool anyHit, uint skipPrim, inout float hitT,
               inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    for (uint k = b; k < e; k += REFS_PER_ITER) {
        LOOP_TICK();
        testRefs(k, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
        if (anyHit && hitPrim != kMissPrim) break;
    }
}

// One iteration of a flat loop's tests: references k .. k + REFS_PER_ITER - 1 of the current
// cell or voxel, k advanced; true when an any-hit query has its answer.
bool testStep(inout uint k, uint e, RayShear sh, float tMin, float tMax, bool anyHit, uint skipPrim,
              inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    testRefs(k, e, sh, tMin, tMax, skipPrim, hitT, hitPrim, hitBary, st);
    k += REFS_PER_ITER;
    return anyHit && hitPrim != kMissPrim;
}

// After a cell's (or voxel's) references: the walk ends with a hit that lies within the cell
// (so it is the nearest; any hit for an any-hit query), or when the segment ends in it.
bool walkEndsHere(uint hitPrim, float hitT, bool anyHit, float tExit, float tLeave) {
    return (hitPrim != kMissPrim && (anyHit || hitT <= tExit)) || tExit >= tLeave;
}

// State of one ray's walk through the uniform grid, shared by the nested and the flat loop.
struct UniformWalk {
    vec3 o, d, invD, tNext;  // tNext: per-axis distance to the current cell's far faces
    vec3 gmin, cs, invCell;  // grid minimum, cell size and its inverse (loaded once)
    bvec3 zeroD, pos;
    ivec3 stp, res, cell;
    float tLeave;
};

// Clips the ray to the grid and finds its entry cell; false if it misses the grid.
bool uniformBegin(vec3 o, vec3 d, float tMin, float tMax, out UniformWalk w) {
    w.o = o;
    w.d = d;
    w.res = ivec3(frame.gridRes.xyz);
    w.zeroD = equal(d, vec3(0.0));
    w.invD = 1.0 / d;  // +-inf where d is +-0, never used there
    float tEnter;
    if (!clipToGrid(o, w.invD, w.zeroD, tMin, tMax, tEnter, w.tLeave)) return false;
    w.gmin = frame.gridMin.xyz;
    w.cs = frame.cellSize.xyz;
    w.invCell = frame.invCellSize.xyz;
    vec3 p = o + d * tEnter;
    w.cell = clamp(ivec3(floor((p - w.gmin) * w.invCell)), ivec3(0), w.res - 1);
    w.pos = greaterThan(d, vec3(0.0));
    w.stp = ivec3(w.pos) - ivec3(lessThan(d, vec3(0.0)));
    w.tNext = mix((w.gmin + vec3(w.cell + ivec3(w.pos)) * w.cs - o) * w.invD, vec3(1.0 / 0.0), w.zeroD);
    return true;
}

bool outsideGrid(ivec3 c, ivec3 res) { return any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, res)); }

// Crosses the empty space around the current cell in one step: its block, or the cube of blocks
// within radius - 1 of it (header rules); false when the walk ends there (segment end or grid
// boundary).
bool uniformCrossBlock(uvec3 block, uint radius, inout UniformWalk w) {
    vec3 gmin = w.gmin, cs = w.cs;
    int shift = int(frame.occupancy.w);
    int r = int(radius) - 1;
    ivec3 blo = max(ivec3(block) - r, ivec3(0)) << shift;
    ivec3 bhi = min((ivec3(block) + r + 1) << shift, w.res);
    vec3 tb = mix((gmin + vec3(mix(blo, bhi, w.pos)) * cs - w.o) * w.invD, vec3(1.0 / 0.0), w.zeroD);
    float tOut = min(min(tb.x, tb.y), tb.z);
    if (tOut >= w.tLeave) return false;
    bvec3 m = exitAxis(tb);
    ivec3 next = clamp(ivec3(floor((w.o + tOut * w.d - gmin) * w.invCell)), blo, bhi - 1);
    next = mix(min(next, w.cell), max(next, w.cell), w.pos);  // never behind the current cell
    next = mix(next, mix(blo - 1, bhi, w.pos), m);
    if (outsideGrid(next, w.res)) return false;
    w.cell = next;
    w.tNext = mix((gmin + vec3(w.cell + ivec3(w.pos)) * cs - w.o) * w.invD, vec3(1.0 / 0.0), w.zeroD);
    return true;
}

// The cell's reference range [b, e), loaded unconditionally (EAGER_CELLS: issued together with
// the block's occupancy bit, one memory round trip instead of two in a row; wasted for cells of
// empty blocks).
void uniformCellLoad(ivec3 cell, ivec3 res, out uint b, out uint e) {
    uint ci = uint(cell.x) + uint(res.x) * (uint(cell.y) + uint(res.y) * uint(cell.z));
    b = cellStart[ci];
    e = cellStart[ci + 1u];
}

// The current cell's reference range [b, e). Without block skipping, the shared-memory bits
// still spare the loads of empty cells.
void uniformCellRange(uvec3 block, ivec3 cell, ivec3 res, out uint b, out uint e) {
    uint ci = uint(cell.x) + uint(res.x) * (uint(cell.y) + uint(res.y) * uint(cell.z));
    b = 0u;
    e = 0u;
    if (BLOCK_SKIP || !SHARED_CACHE || blockOccupied(block)) {
        b = cellStart[ci];
        e = cellStart[ci + 1u];
    }
}

// What entering the current cell did (uniformEnter).
const uint kCellEntered = 0u;   // [b, e) and tExit are the cell's
const uint kBlockCrossed = 1u;  // the cell lay in empty space, crossed: enter the new cell
const uint kWalkEnded = 2u;     // the crossing left the segment or the grid

// Enters the current cell: crosses the empty space around it if its block is empty, else gives
// its reference range and exit distance. Shared by the nested and the flat loop.
uint uniformEnter(inout UniformWalk w, out uint b, out uint e, out float tExit) {
    uvec3 block = uvec3(w.cell) >> frame.occupancy.w;
    b = 0u;
    e = 0u;
    tExit = 0.0;
    if (EAGER_CELLS) uniformCellLoad(w.cell, w.res, b, e);
    uint radius = BLOCK_SKIP ? blockEmptyRadius(block) : 0u;
    if (radius != 0u) {
        b = e = 0u;  // (an eager load of an empty block's cell read an empty range anyway)
        return uniformCrossBlock(block, radius, w) ? kBlockCrossed : kWalkEnded;
    }
    tExit = min(min(w.tNext.x, w.tNext.y), w.tNext.z);
    if (!EAGER_CELLS) uniformCellRange(block, w.cell, w.res, b, e);
    return kCellEntered;
}

// Steps across the nearest boundary; ties step the higher axis first. Component masks instead
// of cell[axis]: dynamic indexing can push the vectors to local memory on a GPU. False when the
// walk leaves the grid.
bool uniformStep(inout UniformWalk w) {
    bvec3 m = exitAxis(w.tNext);
    w.cell += ivec3(m) * w.stp;
    if (outsideGrid(w.cell, w.res)) return false;
    w.tNext = mix(w.tNext, (w.gmin + vec3(w.cell + ivec3(w.pos)) * w.cs - w.o) * w.invD, m);
    return true;
}

// Closest hit (anyHit = false) or any hit (shadow rays, anyHit = true) with tMin < t < tMax.
// skipPrim is never reported (the surface a shadow ray leaves).
bool traceUniform(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                  inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    UniformWalk w;
    if (!uniformBegin(o, d, tMin, tMax, w)) return false;
    RayShear sh = makeShear(o, d);
    int maxSteps = w.res.x + w.res.y + w.res.z + 3;
    for (int i = 0; i < maxSteps; ++i) {
        LOOP_TICK();
        if (COUNT_STATS) st.cells++;
        uint b, e;
        float tExit;
        uint entered = uniformEnter(w, b, e, tExit);
        if (entered == kWalkEnded) break;
        if (entered == kBlockCrossed) continue;
        testRange(b, e, sh, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
        if (walkEndsHere(hitPrim, hitT, anyHit, tExit, w.tLeave)) break;
        if (!uniformStep(w)) break;
    }
    return hitPrim != kMissPrim;
}

// The same walk as one loop whose iterations either test one reference of the current cell or
// step to the next cell ("if-if" rather than "while-while", Aila & Laine 2009): a lane whose
// cell is done steps on while its neighbours still test, instead of idling until the
// most-populated cell of the subgroup is done. Same cells, same tests, same answers.
bool traceUniformFlat(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                      inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    UniformWalk w;
    if (!uniformBegin(o, d, tMin, tMax, w)) return false;
    RayShear sh = makeShear(o, d);
    int stepsLeft = w.res.x + w.res.y + w.res.z + 3;
    uint k = 0u, e = 0u;   // references of the current cell still to test
    bool inCell = false;   // [k, e) and tExit belong to the current cell
    float tExit = 0.0;
    for (;;) {
        LOOP_TICK();
        if (k < e) {
            if (testStep(k, e, sh, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st)) break;
            continue;
        }
        if (inCell) {
            // The cell's references are done: accept, leave, or step across its nearest face.
            if (walkEndsHere(hitPrim, hitT, anyHit, tExit, w.tLeave)) break;
            if (!uniformStep(w)) break;
            inCell = false;
        }
        if (--stepsLeft < 0) break;
        if (COUNT_STATS) st.cells++;
        uint entered = uniformEnter(w, k, e, tExit);
        if (entered == kWalkEnded) break;
        inCell = entered == kCellEntered;
    }
    return hitPrim != kMissPrim;
}

// The lean walk: the same cells, tests and answers as traceUniform, in the textbook's control
// flow (shaders/baseline.comp, which measured 24-38 % faster than the masked walk on the H100):
// the cell's range loaded first, the exit axis by two comparisons (ties to the higher axis, as
// exitAxis), and only the stepped axis's boundary recomputed, exactly as uniformStep computes it
// (no incremental tMax += tDelta drift). With BLOCK_SKIP, only an empty cell reads its block's
// occupancy (or radius) and, in an empty block, crosses it as traceUniform does; a cell of an
// empty block is empty, so the same cells are walked.
// One component of uniformStep's boundary distance: (gmin + c·cs − o)·invD.
float axisBoundary(float gmin, int c, float cs, float o, float invD) { return (gmin + float(c) * cs - o) * invD; }

bool traceUniformLean(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                      inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    UniformWalk w;
    if (!uniformBegin(o, d, tMin, tMax, w)) return false;
    RayShear sh = makeShear(o, d);
    ivec3 pos = ivec3(w.pos);
    int maxSteps = w.res.x + w.res.y + w.res.z + 3;
    for (int i = 0; i < maxSteps; ++i) {
        LOOP_TICK();
        if (COUNT_STATS) st.cells++;
        uint b, e;
        uniformCellLoad(w.cell, w.res, b, e);
        if (BLOCK_SKIP && b == e) {
            // An empty cell: if its block is empty, cross the empty space around it as the
            // masked walk does (the same cells follow); occupied cells never read the block.
            uvec3 block = uvec3(w.cell) >> frame.occupancy.w;
            uint radius = blockEmptyRadius(block);
            if (radius != 0u) {
                if (!uniformCrossBlock(block, radius, w)) break;
                continue;
            }
        }
        float tExit = min(min(w.tNext.x, w.tNext.y), w.tNext.z);
        testRange(b, e, sh, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
        if (walkEndsHere(hitPrim, hitT, anyHit, tExit, w.tLeave)) break;
        if (w.tNext.x < w.tNext.y && w.tNext.x < w.tNext.z) {
            w.cell.x += w.stp.x;
            if (uint(w.cell.x) >= uint(w.res.x)) break;
            w.tNext.x = axisBoundary(w.gmin.x, w.cell.x + pos.x, w.cs.x, o.x, w.invD.x);
        } else if (w.tNext.y < w.tNext.z) {
            w.cell.y += w.stp.y;
            if (uint(w.cell.y) >= uint(w.res.y)) break;
            w.tNext.y = axisBoundary(w.gmin.y, w.cell.y + pos.y, w.cs.y, o.y, w.invD.y);
        } else {
            w.cell.z += w.stp.z;
            if (uint(w.cell.z) >= uint(w.res.z)) break;
            w.tNext.z = axisBoundary(w.gmin.z, w.cell.z + pos.z, w.cs.z, o.z, w.invD.z);
        }
    }
    return hitPrim != kMissPrim;
}
