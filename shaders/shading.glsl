// Lambert shading from one point light with one hard shadow ray per primary hit (the camera
// ray, surface, Lambert term and pixel outputs in pixel.glsl, shared with baseline.comp).
#include "pixel.glsl"

// Offsets a point off a surface along its normal by a few float ulps (Wächter & Binder,
// Ray Tracing Gems ch. 6; constants in shared/layout.h): robust at any scale, unlike a fixed
// epsilon.
vec3 offsetRay(vec3 p, vec3 n) {
    const float kOrigin = kOffsetOrigin, kFloatScale = kOffsetFloatScale, kIntScale = kOffsetIntScale;
    ivec3 of = ivec3(kIntScale * n);
    vec3 pi = vec3(intBitsToFloat(floatBitsToInt(p.x) + ((p.x < 0.0) ? -of.x : of.x)),
                   intBitsToFloat(floatBitsToInt(p.y) + ((p.y < 0.0) ? -of.y : of.y)),
                   intBitsToFloat(floatBitsToInt(p.z) + ((p.z < 0.0) ? -of.z : of.z)));
    return vec3(abs(p.x) < kOrigin ? p.x + kFloatScale * n.x : pi.x,
                abs(p.y) < kOrigin ? p.y + kFloatScale * n.y : pi.y,
                abs(p.z) < kOrigin ? p.z + kFloatScale * n.z : pi.z);
}

// Debug views (DEBUG_VIEW, one pipeline variant each): the facing normal, the primary hit's
// distance, or a heat map of the cells (voxels) visited or triangles tested by the pixel's rays
// (heatRamp in shared/layout.h, full scale at frame.shading.z). The values are meant as shown,
// so they are linearised here for packColor's gamma.
vec3 debugColor(uvec2 px, uint prim, float t, vec3 n, TraceStats st) {
    vec3 shown;
    if (DEBUG_VIEW == kViewCells || DEBUG_VIEW == kViewTris) {
        float count = float(DEBUG_VIEW == kViewCells ? st.cells : st.tris);
        shown = heatRamp(count / frame.shading.z).rgb;
    } else if (prim == kMissPrim) {
        return missColor(px);
    } else if (DEBUG_VIEW == kViewNormals) {
        shown = n * 0.5 + 0.5;
    } else {
        shown = vec3(clamp(1.0 - t / frame.shading.w, 0.0, 1.0));
    }
    return pow(shown, vec3(2.2));
}

void shadePixel(uvec2 px) {
    if (px.x >= frame.image.x || px.y >= frame.image.y) return;
    TraceStats st = TraceStats(0u, 0u);

    // One walk per ray of the pixel: the primary ray, then (SHADOWS) its shadow ray. One call
    // site keeps the shader small (the walk is inlined once).
    vec3 o = frame.eye.xyz;
    vec3 d = primaryDirection(px);
    float segEnd = 1.0 / 0.0;
    bool shadowRay = false;
    uint skip = kMissPrim;

    float t = 1.0 / 0.0;        // primary hit
    uint prim = kMissPrim;
    vec3 albedo = vec3(0.0), n = vec3(0.0);
    float ndl = 0.0, visible = 1.0;
    uint rays = 0u;
    int passes = SHADOWS ? 2 : 1;
    for (int pass = 0; pass < passes; ++pass) {
        LOOP_TICK();
        float ht = 1.0 / 0.0;
        uint hp = kMissPrim;
        vec2 hb = vec2(0.0);
        bool h = traceScene(o, d, 0.0, segEnd, shadowRay, skip, ht, hp, hb, st);
        rays++;
        if (shadowRay) {
            if (h) visible = 0.0;
            break;
        }
        t = ht;
        prim = hp;
        if (!h) break;
        // Surface point from barycentrics (more accurate than o + t·d), the facing normal,
        // the light, and the shadow ray toward it.
        vec3 v0 = triVerts[3u * prim].xyz, v1 = triVerts[3u * prim + 1u].xyz, v2 = triVerts[3u * prim + 2u].xyz;
        vec3 p = v0 + hb.x * (v1 - v0) + hb.y * (v2 - v0);
        hitSurface(prim, d, n, albedo);
        vec3 l = normalize(frame.light.xyz - p);
        ndl = max(dot(n, l), 0.0);
        if (!SHADOWS || ndl <= 0.0) break;
        // The shadow ray's origin (OFFSET_MODE; the robust offset unless the accuracy sweep
        // asks for a fixed epsilon along the normal or none).
        if (OFFSET_MODE == kOffsetRobust) o = offsetRay(p, n);
        else if (OFFSET_MODE == kOffsetFixed) o = p + frame.shading.y * n;
        else o = p;
        d = normalize(frame.light.xyz - o);
        segEnd = length(frame.light.xyz - o);
        shadowRay = true;
        skip = prim;
    }

    vec3 color = prim == kMissPrim ? missColor(px) : lambert(albedo, ndl, visible);
    if (DEBUG_VIEW != kViewShaded) color = debugColor(px, prim, t, n, st);
    writePixel(px, color, t, prim, rays, st.cells, st.tris);
}
