#version 460
// gridtrace: one compute dispatch per frame. Each 8x8 workgroup renders 8x8-pixel tiles, one
// pixel per invocation. PERSISTENT: a fixed groupsX x groupsY set of workgroups; workgroup
// (a, b) renders tiles (a + i·groupsX, b + j·groupsY), the interleaved deal of the method, and
// loads the grid's occupancy bits into shared memory once for all its tiles. Otherwise one
// workgroup per tile (the baseline).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require

#include "bindings.glsl"
#include "triangle.glsl"
#include "dda_uniform.glsl"
#include "dda_adaptive.glsl"
#include "shading.glsl"

layout(local_size_x = kTileSize, local_size_y = kTileSize, local_size_z = 1) in;

void main() {
    // Shared-memory voxel cache: every invocation of the group helps load the occupancy words.
    if (SHARED_CACHE) {
        uint words = min(frame.schedule.w, SHARED_WORDS);
        for (uint i = gl_LocalInvocationIndex; i < words; i += kTileSize * kTileSize) {
            LOOP_TICK();
            sOccupancy[i] = occupancy[i];
        }
        barrier();
    }

    if (PERSISTENT) {
        for (uint ty = gl_WorkGroupID.y; ty < frame.image.w; ty += frame.schedule.y) {
            LOOP_TICK();
            for (uint tx = gl_WorkGroupID.x; tx < frame.image.z; tx += frame.schedule.x) {
                LOOP_TICK();
                shadePixel(uvec2(tx, ty) * kTileSize + gl_LocalInvocationID.xy);
            }
        }
    } else {
        shadePixel(gl_WorkGroupID.xy * kTileSize + gl_LocalInvocationID.xy);
    }
}
