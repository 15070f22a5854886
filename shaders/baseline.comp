#version 460
// gridtrace's baseline: the floor tracer the benchmark measures the real kernel against, a
// straightforward GLSL uniform-grid tracer written as a textbook would. One workgroup of 8x8
// invocations per 8x8 tile, no shared memory, the grid as built (the bench uses bounding-box
// insertion for it), Amanatides & Woo with incremental tMax += tDelta, the reference
// indirection (refs -> triangles), Moller-Trumbore, Lambert shading from the frame's point light
// (frame.light) with one shadow ray (SHADOWS) from the hit moved off the surface by a fixed
// epsilon along the normal (frame.shading.y). Not watertight (Moller-Trumbore can miss on shared edges) and not the renderer: a
// yardstick only. Two switches move it toward the real kernel, to find what the real kernel's
// extra work costs: BASELINE_WOOP (the watertight test of triangle.glsl) and INLINE_TRIS (each
// reference's own copy of its triangle).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "bindings.glsl"
#include "pixel.glsl"
#include "triangle.glsl"

layout(local_size_x = kTileSize, local_size_y = kTileSize, local_size_z = 1) in;

// The nearest hit of the ray (o, d) before tEnd (anyHit: any hit, for a shadow ray): bestT and
// bestPrim; cells and tris count the cells visited and triangles tested.
bool walk(vec3 o, vec3 d, float tEnd, bool anyHit, out float bestT, out uint bestPrim, inout uint cells, inout uint tris) {
    vec3 gmin = frame.gridMin.xyz, gmax = frame.gridMax.xyz;
    ivec3 res = ivec3(frame.gridRes.xyz);
    bestT = tEnd;
    bestPrim = kMissPrim;
    vec3 invD = 1.0 / d;
    vec3 t0 = (gmin - o) * invD, t1 = (gmax - o) * invD;
    vec3 tNear = min(t0, t1), tFar = max(t0, t1);
    float tEnter = max(max(tNear.x, tNear.y), max(tNear.z, 0.0));
    float tLeave = min(min(min(tFar.x, tFar.y), tFar.z), tEnd);
    if (!(tEnter <= tLeave)) return false;
    RayShear sh = makeShear(o, d);
    vec3 p = o + d * tEnter;
    ivec3 cell = clamp(ivec3(floor((p - gmin) * frame.invCellSize.xyz)), ivec3(0), res - 1);
    ivec3 stp = ivec3(sign(d));
    vec3 tMax = mix((gmin + vec3(cell + ivec3(greaterThan(d, vec3(0.0)))) * frame.cellSize.xyz - o) * invD,
                    vec3(1.0 / 0.0), equal(d, vec3(0.0)));
    vec3 tDelta = abs(frame.cellSize.xyz * invD);
    for (int i = 0; i < res.x + res.y + res.z + 3; ++i) {
        LOOP_TICK();
        if (COUNT_STATS) cells++;
        uint ci = uint(cell.x + res.x * (cell.y + res.y * cell.z));
        uint e = gridCellStart(ci + 1u);
        for (uint k = gridCellStart(ci); k < e; ++k) {
            LOOP_TICK();
            if (COUNT_STATS) tris++;
            uint tri;
            vec3 v0, v1, v2;
            if (INLINE_TRIS) {
                vec4 a = refTris[3u * k];
                tri = floatBitsToUint(a.w);
                v0 = a.xyz;
                v1 = refTris[3u * k + 1u].xyz;
                v2 = refTris[3u * k + 2u].xyz;
            } else {
                tri = gridRef(k);
                v0 = triVert(3u * tri).xyz;
                v1 = triVert(3u * tri + 1u).xyz;
                v2 = triVert(3u * tri + 2u).xyz;
            }
            if (BASELINE_WOOP) {
                float t;
                vec2 bary;
                if (intersectTriangle(sh, v0, v1, v2, 0.0, bestT, t, bary)) {
                    bestT = t;
                    bestPrim = tri;
                }
            } else {
                vec3 e1 = v1 - v0, e2 = v2 - v0;
                vec3 pv = cross(d, e2);
                float det = dot(e1, pv);
                if (det == 0.0) continue;
                float inv = 1.0 / det;
                vec3 tv = o - v0;
                float u = dot(tv, pv) * inv;
                if (u < 0.0 || u > 1.0) continue;
                vec3 qv = cross(tv, e1);
                float v = dot(d, qv) * inv;
                if (v < 0.0 || u + v > 1.0) continue;
                float t = dot(e2, qv) * inv;
                if (t > 0.0 && t < bestT) {
                    bestT = t;
                    bestPrim = tri;
                }
            }
            if (anyHit && bestPrim != kMissPrim) return true;
        }
        float tExit = min(min(tMax.x, tMax.y), tMax.z);
        if (bestT <= tExit || tExit >= tLeave) break;
        if (tMax.x < tMax.y && tMax.x < tMax.z) {
            cell.x += stp.x;
            tMax.x += tDelta.x;
        } else if (tMax.y < tMax.z) {
            cell.y += stp.y;
            tMax.y += tDelta.y;
        } else {
            cell.z += stp.z;
            tMax.z += tDelta.z;
        }
        if (any(lessThan(cell, ivec3(0))) || any(greaterThanEqual(cell, res))) break;
    }
    return bestPrim != kMissPrim;
}

void main() {
    uvec2 px = gl_WorkGroupID.xy * kTileSize + gl_LocalInvocationID.xy;
    if (px.x >= frame.image.x || px.y >= frame.image.y) return;
    uint cells = 0u, tris = 0u, rays = 1u;  // COUNT_STATS
    vec3 o = frame.eye.xyz, d = primaryDirection(px);
    float bestT;
    uint bestPrim;
    vec3 color = missColor(px);
    if (walk(o, d, 1.0 / 0.0, false, bestT, bestPrim, cells, tris)) {
        vec3 n, albedo;
        hitSurface(bestPrim, d, n, albedo);
        vec3 p = o + bestT * d;
        vec3 toLight = frame.light.xyz - p;
        vec3 l = normalize(toLight);
        float ndl = max(dot(n, l), 0.0), visible = 1.0;
        if (SHADOWS && ndl > 0.0) {
            float st;
            uint sp;
            vec3 so = p + frame.shading.y * n;
            visible = walk(so, l, length(frame.light.xyz - so), true, st, sp, cells, tris) ? 0.0 : 1.0;
            rays++;
        }
        color = lambert(albedo, ndl, visible);
    }
    writePixel(px, color, bestT, bestPrim, rays, cells, tris);
}
