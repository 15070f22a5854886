// What both kernels (trace.comp, baseline.comp) do per pixel around their walks: the camera
// ray of the CLI's model, the hit surface and its Lambert term, and the pixel's outputs
// (gamma-encoded RGBA8, the dumped hit, the loop guard and the counters).

// The primary ray through the pixel centre (frame.right and frame.up carry tan(fov/2)·W/H and
// tan(fov/2)).
// The camera ray through point `at` of the pixel ([0, 1)^2 from its top-left corner).
vec3 primaryDirectionAt(uvec2 px, vec2 at) {
    vec2 size = vec2(frame.image.xy);
    float sx = 2.0 * (float(px.x) + at.x) / size.x - 1.0;
    float sy = 1.0 - 2.0 * (float(px.y) + at.y) / size.y;
    return normalize(frame.forward.xyz + sx * frame.right.xyz + sy * frame.up.xyz);
}
vec3 primaryDirection(uvec2 px) { return primaryDirectionAt(px, vec2(0.5)); }

// Triangle prim's unit normal facing the ray direction d (-d for a degenerate triangle) and
// its material's albedo.
void hitSurface(uint prim, vec3 d, out vec3 n, out vec3 albedo) {
    vec3 v0 = triVert(3u * prim).xyz;
    n = cross(triVert(3u * prim + 1u).xyz - v0, triVert(3u * prim + 2u).xyz - v0);
    float len = length(n);
    n = (len > 0.0) ? n / len : -d;
    if (dot(n, d) > 0.0) n = -n;
    albedo = materials[floatBitsToUint(triVert(3u * prim).w)].albedo.rgb;
}

// Lambert from the point light: the ambient term plus the lit part, n·l clamped, times the
// light's visibility (0 in shadow).
vec3 lambert(vec3 albedo, float ndl, float visible) {
    float ambient = frame.shading.x;
    return albedo * (ambient + (1.0 - ambient) * frame.light.w * ndl * visible);
}

vec3 missColor(uvec2 px) {
    return mix(vec3(0.02, 0.02, 0.03), vec3(0.10, 0.12, 0.16), float(px.y) / float(frame.image.y));
}

uint packColor(vec3 c) {
    uvec3 q = uvec3(clamp(pow(c, vec3(1.0 / 2.2)), 0.0, 1.0) * 255.0 + 0.5);
    return q.r | (q.g << 8) | (q.b << 16) | (255u << 24);
}

// The pixel's outputs: its colour (ACCUMULATE: the running mean of the frames since the view
// changed, in linear colour, which a weight of 1 restarts without reading the old mean), the
// primary hit (DUMP_HITS), the loop-guard report and the counters (COUNT_STATS: rays traced,
// cells visited and triangles tested for this pixel).
void writePixel(uvec2 px, vec3 color, float t, uint prim, uint rays, uint cells, uint tris) {
    uint pixel = px.y * frame.image.x + px.x;
    if (ACCUMULATE) {
        float w = frame.forward.w;
        if (w < 1.0) color = mix(accum[pixel].xyz, color, w);
        accum[pixel] = vec4(color, 1.0);
    }
    imageStore(outColor, ivec2(px), uvec4(packColor(color), 0u, 0u, 0u));
    if (DUMP_HITS) {
        outHitT[pixel] = t;
        outHitPrim[pixel] = prim;
    }
    if (LOOP_GUARD != 0u && subgroupAdd(gLoopTicks) >= LOOP_GUARD) atomicAdd(counters.loopLimited, 1u);
    if (COUNT_STATS) {
        atomicAdd(counters.rays, rays);
        atomicAdd(counters.raysPrimary, MULTI_SAMPLE ? SPP : 1u);  // camera rays per pixel
        atomicAdd(counters.cellsVisited, cells);
        atomicAdd(counters.trisTested, tris);
        if (prim != kMissPrim) atomicAdd(counters.hits, 1u);
    }
}
