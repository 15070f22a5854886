// 3DDDA through the uniform grid (Amanatides & Woo 1987), the same cells as the CPU traversal
// in engine/accel/uniform_grid_dda.cpp.
//
// Rules (docs/traversal.md):
// - The ray is clipped to the grid box; a direction component of +0 or -0 never steps on that
//   axis (its boundary distance is +inf) and such a ray misses if its origin is outside that slab.
// - The entry cell is floor((p - min) / cellSize) of the entry point, clamped into the grid.
// - Each step moves across the nearest boundary; on equal distances the axis with the higher
//   index (z, then y, then x) steps first, so the cells meeting at an edge or corner are each
//   visited (with zero length), none skipped and none twice. Only the stepped axis's boundary
//   is recomputed, exactly as (min + c·cellSize − o)·invD: no incremental tMax += tDelta drift.
// - A hit found in a cell ends the walk only when its t is not beyond the cell's exit, so the
//   first hit accepted is the nearest; hits beyond stay candidates for later cells.
// - An empty cell reads its occupancy block (2^shift cells per axis); if the block is empty it
//   is crossed in one step: from the block's exit distance and axis (same tie rule), the next
//   cell is the neighbour across that face; on the other axes floor() of the exit point,
//   clamped into the block and never behind the current cell, so progress is monotone on
//   every axis. With empty radii (EMPTY_RADII) a block of radius D is crossed with the whole
//   cube of blocks within Chebyshev distance D - 1 of it (all empty), by the same rule.
//   Occupied cells never read their block. (SKIP_EMPTY off: where the grid has too few empty
//   blocks for the check to pay, empty cells are stepped through one by one instead; the
//   triangles tested are the same.)
// - The walk takes at most nx + ny + nz + 3 steps (each step advances one axis by >= 1 cell).
#include "walk_common.glsl"

// Occupancy bit of a block: from shared memory when the workgroup cached it, else from the
// storage buffer.
bool blockOccupied(uvec3 block) {
    uint i = block.x + frame.occupancy.x * (block.y + frame.occupancy.y * block.z);
    return occupancyBit(SHARED_CACHE ? sOccupancy[occupancyWord(i)] : lookupWord(occupancyWord(i)), i);
}

// 0 for an occupied block; else how far the empty space around it reaches, in blocks: 1 for
// the block alone, D for the cube of blocks within D - 1 of it (EMPTY_RADII).
uint blockEmptyRadius(uvec3 block) {
    if (!EMPTY_RADII) return blockOccupied(block) ? 0u : 1u;
    uint i = block.x + frame.occupancy.x * (block.y + frame.occupancy.y * block.z);
    return radiusByte(lookupWord(radiusWord(i)), i);
}

// State of one ray's walk through the uniform grid.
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

// One component of a cell boundary's distance: (gmin + c·cs − o)·invD.
float axisBoundary(float gmin, int c, float cs, float o, float invD) { return (gmin + float(c) * cs - o) * invD; }

// Closest hit (anyHit = false) or any hit (shadow rays, anyHit = true) with tMin < t < tMax.
// skipPrim is never reported (the surface a shadow ray leaves). The textbook's control flow:
// the cell's range loaded first, the exit axis by two comparisons (ties to the higher axis, as
// exitAxis), only the stepped axis's boundary recomputed.
bool traceUniform(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                  inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    UniformWalk w;
    if (!uniformBegin(o, d, tMin, tMax, w)) return false;
    RayShear sh = makeShear(o, d);
    ivec3 pos = ivec3(w.pos);
    int maxSteps = w.res.x + w.res.y + w.res.z + 3;
    for (int i = 0; i < maxSteps; ++i) {
        LOOP_TICK();
        if (COUNT_PIXEL) st.cells++;
        uint ci = uint(w.cell.x) + uint(w.res.x) * (uint(w.cell.y) + uint(w.res.y) * uint(w.cell.z));
        uint b = gridCellStart(ci), e = gridCellStart(ci + 1u);
        if (SKIP_EMPTY && b == e) {
            // An empty cell: if its block is empty, cross the empty space around it.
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
