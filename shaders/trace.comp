#version 460
// gridtrace: one compute dispatch per frame. Each 8x8 workgroup renders 8x8-pixel tiles, one
// pixel per invocation. PERSISTENT: a fixed groupsX x groupsY set of workgroups; workgroup
// (a, b) renders tiles (a + i·groupsX, b + j·groupsY), the interleaved deal of the method.
// Otherwise one workgroup per tile. SHARED_CACHE: the workgroup first copies the grid's lookup
// data into shared memory (once for all its tiles when persistent).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require

#include "bindings.glsl"
#include "triangle.glsl"
#include "traverse.glsl"
#include "shading.glsl"

layout(local_size_x = kTileSize, local_size_y = kTileSize, local_size_z = 1) in;

// One invocation's pixel of tile `tile`; TILE_OWNERS records which workgroup shaded the tile.
void shadeTile(uvec2 tile) {
    if (TILE_OWNERS && gl_LocalInvocationIndex == 0u)
        tileOwners[tile.y * frame.image.z + tile.x] = packTileOwner(gl_WorkGroupID.x, gl_WorkGroupID.y);
    shadePixel(tile * kTileSize + gl_LocalInvocationID.xy);
}

void main() {
    // Shared-memory cache: every invocation of the group helps load the lookup words.
    if (SHARED_CACHE) {
        uint words = min(frame.schedule.w, SHARED_WORDS);
        for (uint i = gl_LocalInvocationIndex; i < words; i += kTileSize * kTileSize) {
            LOOP_TICK();
            sOccupancy[i] = lookupWord(i);
        }
        barrier();
    }

    if (PERSISTENT) {
        for (uint ty = gl_WorkGroupID.y; ty < frame.image.w; ty += frame.schedule.y) {
            LOOP_TICK();
            for (uint tx = gl_WorkGroupID.x; tx < frame.image.z; tx += frame.schedule.x) {
                LOOP_TICK();
                shadeTile(uvec2(tx, ty));
            }
        }
    } else {
        shadeTile(gl_WorkGroupID.xy);
    }
}
