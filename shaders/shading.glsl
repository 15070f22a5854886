// Lambert shading from the frame's lights (points and directions, one hard shadow ray per lit light
// and hit; area lights and emissive triangles, LIGHT_SAMPLES shadow rays each: soft shadows) (the camera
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

// A corner's shading normal, unit length (0 where it has none), from its packed word.
vec3 cornerNormal(uint w) { return w == kZeroNormal ? vec3(0.0) : normalize(unpackOctNormal(w)); }

// The shading normal at barycentrics b (SMOOTH_NORMALS: the corners' normals interpolated), turned
// to the side of the facing geometric normal n; n itself otherwise.
vec3 shadingNormal(uint prim, vec2 b, vec3 n) {
    if (!SMOOTH_NORMALS) return n;
    vec3 s = (1.0 - b.x - b.y) * cornerNormal(cornerNormals[3u * prim]) + b.x * cornerNormal(cornerNormals[3u * prim + 1u]) +
             b.y * cornerNormal(cornerNormals[3u * prim + 2u]);
    float len = length(s);
    if (!(len > 0.0)) return n;
    s /= len;
    return dot(s, n) < 0.0 ? -s : s;
}

// Texel (x, y) of the texture at `first` (width w) as linear reflectance (shared/layout.h kTexelGamma).
vec3 texelColor(uint first, uint w, uint x, uint y) {
    return pow(unpackUnorm4x8(texels[first + y * w + x]).rgb, vec3(kTexelGamma));
}

// The diffuse colour at barycentrics b of triangle prim (TEXTURES): its material's texture,
// sampled bilinearly at the interpolated texture coordinates with wrapping, as scene/texture.h
// describes and sampleTexture computes for the oracle; `albedo` where the material has none.
vec3 textureAlbedo(Material mat, uint prim, vec2 b, vec3 albedo) {
    if (!TEXTURES || mat.texInfo.x == kNoTexture) return albedo;
    vec2 uv = (1.0 - b.x - b.y) * cornerUVs[3u * prim] + b.x * cornerUVs[3u * prim + 1u] + b.y * cornerUVs[3u * prim + 2u];
    uint first = mat.texInfo.x, w = mat.texInfo.y, h = mat.texInfo.z;
    uv -= floor(uv);
    float x = uv.x * float(w) - 0.5, y = (1.0 - uv.y) * float(h) - 0.5;
    float x0 = floor(x), y0 = floor(y);
    float fx = x - x0, fy = y - y0;
    uint i0 = uint(int(x0) + int(w)) % w, i1 = (i0 + 1u) % w;
    uint j0 = uint(int(y0) + int(h)) % h, j1 = (j0 + 1u) % h;
    vec3 top = mix(texelColor(first, w, i0, j0), texelColor(first, w, i1, j0), fx);
    vec3 bottom = mix(texelColor(first, w, i0, j1), texelColor(first, w, i1, j1), fx);
    return mix(top, bottom, fy);
}

float maxComponent(vec3 v) { return max(v.x, max(v.y, v.z)); }

// ---- light samples (SOFT_SHADOWS) ---------------------------------------------------------
// The oracle (engine/reference/shade_reference.cpp) draws the same samples: the random numbers
// come from shared/layout.h (sampleRandom, unitFloat) and the arithmetic below is repeated there.

// Sample s of n over the unit square, stratified (m: shared/layout.h squareSide(n), from the
// host): jittered cells of an m x m grid where n = m·m, else n strips along x.
vec2 stratified(uint s, uint n, uint m, float r1, float r2) {
    if (m != 0u) return vec2((float(s % m) + r1) / float(m), (float(s / m) + r2) / float(m));
    return vec2((float(s) + r1) / float(n), r2);
}

// Samples light li casts per hit: LIGHT_SAMPLES for an area light (li == LIGHT_COUNT: the
// emissive triangles), one for a point or a direction.
uint lightSampleCount(uint li) {
    if (!SOFT_SHADOWS) return 1u;
    if (li >= LIGHT_COUNT) return LIGHT_SAMPLES;
    uint kind = lightKind(frame.lightInfo.y, li);
    return (kind == kLightSphere || kind == kLightRect) ? LIGHT_SAMPLES : 1u;
}

// The emissive triangle whose selection range holds the 24-bit number u (binary search).
uint pickLightTri(uint u) {
    uint lo = 0u, hi = frame.sampling.x - 1u;
    while (lo < hi) {
        LOOP_TICK();
        uint mid = (lo + hi) / 2u;
        if (lightTris[mid].cdfHi > u) hi = mid; else lo = mid + 1u;
    }
    return lo;
}

// Light li (< LIGHT_COUNT) as a point or a direction: q, its position or (directional) the
// direction its rays travel, and its intensity.
void pointLight(uint li, out vec3 q, out bool directional, out float intensity) {
    directional = lightKind(frame.lightInfo.y, li) == kLightDirectional;
    q = frame.lights[li].xyz;
    intensity = frame.lights[li].w;
}

// Sample s of light li seen from p (the hit on triangle hp): q, the point it shines from (or,
// `directional`, the direction its rays travel), and what it sends: intensity (a scalar, times
// `tint` for emissive triangles) with n·l still to apply. False: nothing reaches p (behind a
// rectangle, or the triangle p lies on). `far` marks a target on a triangle, whose shadow ray
// stops short of it (kLightTriReach).
bool sampleLight(uint li, uint s, vec3 p, uint hp, uvec3 key, out vec3 q, out bool directional,
                 out float intensity, out vec3 tint, out bool far) {
    tint = vec3(1.0);
    far = false;
    directional = false;
    uint n = lightSampleCount(li);
    uint kind = li < LIGHT_COUNT ? lightKind(frame.lightInfo.y, li) : kLightPoint;
    if (li < LIGHT_COUNT && (!SOFT_SHADOWS || kind == kLightPoint || kind == kLightDirectional)) {
        pointLight(li, q, directional, intensity);
        return true;
    }
    uint sk = lightSampleKey(key.z, li, s, 0u);
    float r1 = unitFloat(sampleRandom(frame.sampling.y, key.x, key.y, sk));
    float r2 = unitFloat(sampleRandom(frame.sampling.y, key.x, key.y, sk + 1u));
    vec2 u = stratified(s, n, n == 1u ? 1u : frame.sampling.z, r1, r2);
    if (li < LIGHT_COUNT) {
        vec4 lt = frame.lights[li];
        intensity = lt.w / float(n);
        if (kind == kLightSphere) {
            float z = 1.0 - 2.0 * u.x, rxy = sqrt(max(0.0, 1.0 - z * z)), phi = 6.2831853071795864 * u.y;
            q = lt.xyz + frame.lightEdgeU[li].w * vec3(rxy * cos(phi), rxy * sin(phi), z);
        } else {
            vec3 eu = frame.lightEdgeU[li].xyz, ev = frame.lightEdgeV[li].xyz;
            q = lt.xyz + u.x * eu + u.y * ev;
            if (dot(cross(eu, ev), p - q) <= 0.0) return false;  // behind the rectangle
        }
        return true;
    }
    // An emissive triangle, chosen by area with the stratified u.x (so the n samples spread over
    // the triangles in proportion to their areas instead of clumping), and a uniform point on it
    // from u.x rescaled within the triangle's range and u.y: radiance Ke from there lights p by
    // Ke·cos'·(area / p) / (pi·r²) per sample (times n·l and albedo below).
    float fx = u.x * 16777216.0;
    LightTri lt = lightTris[pickLightTri(min(uint(fx), 16777215u))];
    float ux = clamp((fx - float(lt.cdfLo)) / float(lt.cdfHi - lt.cdfLo), 0.0, 1.0);
    uint base = 3u * lt.prim;
    vec3 v0 = triVert(base).xyz, v1 = triVert(base + 1u).xyz, v2 = triVert(base + 2u).xyz;
    float su = sqrt(ux);
    q = (1.0 - su) * v0 + (su * (1.0 - u.y)) * v1 + (su * u.y) * v2;
    far = true;
    intensity = 0.0;
    vec3 toQ = q - p;
    float r2len = dot(toQ, toQ);
    vec3 ng = cross(v1 - v0, v2 - v0);
    float ngl = length(ng);
    if (lt.prim == hp || !(r2len > 0.0) || !(ngl > 0.0)) return false;
    vec4 emission = materials[floatBitsToUint(triVert(base).w)].emission;
    float facing = dot(ng / ngl, toQ);
    if (emission.a == kEmitFrontOnly && facing >= 0.0) return false;  // behind a front-only emitter
    float cosL = abs(facing) / sqrt(r2len);
    intensity = cosL * lt.areaOverP / (3.14159265358979324 * r2len * float(n));
    tint = emission.rgb;
    return true;
}

// What a light adds at a hit (before its shadow ray): Lambert with the shading normal ns (ndl,
// its cosine, 0 below kMinLitCosine) and the Blinn-Phong highlight (SPECULAR), for the light
// direction l, the light's intensity, the incoming direction d, the path's weight w and the
// surface's albedo and specular colour and exponent.
vec3 lightAdd(vec3 l, float intensity, vec3 ns, vec3 d, vec3 w, vec3 albedo, vec4 spec, out float ndl) {
    ndl = dot(ns, l);
    ndl = ndl > kMinLitCosine ? ndl : 0.0;
    vec3 add = w * albedo * ((1.0 - frame.shading.x) * intensity * ndl);
    if (SPECULAR && ndl > 0.0 && spec.a > 0.0) {
        vec3 hv = normalize(l - d);
        add += w * spec.rgb * intensity * pow(max(dot(ns, hv), 0.0), spec.a);
    }
    return add;
}

// The origin of a shadow ray from hit point p with facing normal n (OFFSET_MODE: the robust
// offset unless the accuracy sweep asks for a fixed epsilon along the normal or none).
vec3 shadowOrigin(vec3 p, vec3 n) {
    if (OFFSET_MODE == kOffsetRobust) return offsetRay(p, n);
    if (OFFSET_MODE == kOffsetFixed) return p + frame.shading.y * n;
    return p;
}

// The shadow ray from hit point p (facing normal n) toward light sample q (l: the unit direction
// to it; directional: q is a direction, the ray unbounded; far: q lies on an emissive triangle,
// which the ray stops short of): origin, direction and where the segment ends.
void shadowSegment(vec3 p, vec3 n, vec3 q, vec3 l, bool directional, bool far, out vec3 o, out vec3 dir,
                   out float end) {
    o = shadowOrigin(p, n);
    dir = directional ? l : normalize(q - o);
    end = directional ? 1.0 / 0.0 : length(q - o);
    if (EMISSIVE_LIGHTS && far) end *= kLightTriReach;
}

// With no shadow rays and no area lights (every light a point or a direction, one sample) no
// light waits for a ray: the lights are added where the hit is shaded (addLightsAtHit).
const bool LIGHTS_AT_HIT = !SHADOWS && !SOFT_SHADOWS;

// Adds each light's Lambert (and highlight) term at hit point p, in light order. LIGHT_COUNT is
// a constant of the pipeline, so the loop unrolls into straight code: llvmpipe runs a loop whose
// trip count it reads from memory, or any loop in the shading after the walk, far slower.
void addLightsAtHit(vec3 p, vec3 ns, vec3 d, vec3 w, vec3 albedo, vec4 spec, inout vec3 color) {
    for (uint li = 0u; li < LIGHT_COUNT; ++li) {
        vec3 q;
        bool directional;
        float intensity, ndl;
        pointLight(li, q, directional, intensity);
        color += lightAdd(directional ? -q : normalize(q - p), intensity, ns, d, w, albedo, spec, ndl);
    }
}

// A hit and what it passes on: the surface point (from barycentrics, more accurate than o + t·d),
// the facing normal n, the shading normal ns, the diffuse albedo, the material, the weight left
// for direct light (local) and the mirror and glass weights.
struct Surface {
    vec3 p, n, ns, albedo, local, mirrorW;
    float trans;
    Material mat;
};

// Shades the hit (triangle hp at distance ht, barycentrics hb) of a ray of direction d and
// weight w (Beer's absorption applied to w where the ray travelled inside glass): adds its
// emission, the ambient and sky terms and, LIGHTS_AT_HIT, its lights to color.
Surface shadeHit(vec3 d, float ht, uint hp, vec2 hb, bool inside, inout vec3 w, inout vec3 color) {
    Surface sf;
    vec3 v0 = triVert(3u * hp).xyz, v1 = triVert(3u * hp + 1u).xyz, v2 = triVert(3u * hp + 2u).xyz;
    sf.p = v0 + hb.x * (v1 - v0) + hb.y * (v2 - v0);
    hitSurface(hp, d, sf.n, sf.albedo);
    sf.mat = materials[floatBitsToUint(triVert(3u * hp).w)];
    if (TEXTURES) sf.albedo = textureAlbedo(sf.mat, hp, hb, sf.albedo);
    // Beer: what the medium absorbed on the way here.
    if (REFRACTION && inside) w *= pow(sf.mat.absorb.rgb, vec3(ht));
    // Emission, seen from the front of a front-only emitter or from either side.
    if (EMISSION && (sf.mat.emission.a != kEmitFrontOnly || dot(cross(v1 - v0, v2 - v0), d) < 0.0))
        color += w * sf.mat.emission.rgb;
    sf.ns = shadingNormal(hp, hb, sf.n);

    // What this surface passes on: mirror reflectance and, for glass, Fresnel's split.
    sf.mirrorW = REFLECTION ? sf.mat.mirror.rgb : vec3(0.0);
    sf.trans = REFRACTION ? sf.mat.mirror.a : 0.0;
    sf.local = w;
    if (REFLECTION || REFRACTION) sf.local = w * (1.0 - sf.trans) * (vec3(1.0) - sf.mirrorW);

    // Direct light: the ambient and sky terms, and the lights that need no ray.
    if (maxComponent(sf.local) > 0.0) {
        color += sf.local * sf.albedo * (frame.shading.x + uintBitsToFloat(frame.lightInfo.z) * (0.5 + 0.5 * sf.ns.y));
        if (LIGHTS_AT_HIT) addLightsAtHit(sf.p, sf.ns, d, sf.local, sf.albedo, sf.mat.specular, color);
    }
    return sf;
}

// Adds sample si of light li (LIGHT_COUNT: the emissive triangles) at the hit sf (of triangle
// hp, seen along d), with SHADOWS only where its shadow ray reaches the light.
void addLightSample(Surface sf, vec3 d, uint hp, uvec3 key, uint li, uint si, inout vec3 color, inout TraceStats st,
                    inout uint rays, inout uint shadowRays) {
    vec3 q, tint = vec3(1.0);
    bool directional, far = false;
    float intensity;
    if (!SOFT_SHADOWS) pointLight(li, q, directional, intensity);  // sampleLight's first case
    else if (!sampleLight(li, si, sf.p, hp, key, q, directional, intensity, tint, far)) return;
    vec3 l = directional ? -q : normalize(q - sf.p);
    float ndl;
    vec3 add = lightAdd(l, intensity, sf.ns, d, sf.local, sf.albedo, sf.mat.specular, ndl);
    if (EMISSIVE_LIGHTS) add *= tint;
    if (SHADOWS && ndl > 0.0) {
        vec3 so, sd;
        float end;
        shadowSegment(sf.p, sf.n, q, l, directional, far, so, sd, end);
        float ht = 1.0 / 0.0;
        uint sp = kMissPrim;
        vec2 sb = vec2(0.0);
        bool blocked = traceScene(so, sd, 0.0, end, true, hp, ht, sp, sb, st);
        rays++;
        shadowRays++;
        if (blocked) return;
    }
    color += add;
}

// Adds each light sample's term at the hit sf: the path loop's light visit for traceDirect, in
// the same order and arithmetic (points and directions one sample each, area lights and the
// emissive triangles LIGHT_SAMPLES; key: the samples' random-number key). LIGHT_COUNT is a
// pipeline constant: with one point light the loops are a single walk. The emissive triangles
// come last in a loop of their own, whose trip count is the pipeline's LIGHT_SAMPLES: llvmpipe
// runs a loop whose trip count it reads from memory far slower.
void addLightSamples(Surface sf, vec3 d, uint hp, uvec3 key, inout vec3 color, inout TraceStats st, inout uint rays,
                     inout uint shadowRays) {
    for (uint li = 0u; li < LIGHT_COUNT; ++li) {
        LOOP_TICK();
        uint samples = lightSampleCount(li);
        for (uint si = 0u; si < samples; ++si) {
            LOOP_TICK();
            addLightSample(sf, d, hp, key, li, si, color, st, rays, shadowRays);
        }
    }
    if (EMISSIVE_LIGHTS && frame.sampling.x > 0u) {
        for (uint si = 0u; si < LIGHT_SAMPLES; ++si) {
            LOOP_TICK();
            addLightSample(sf, d, hp, key, LIGHT_COUNT, si, color, st, rays, shadowRays);
        }
    }
}

// The camera sample cs of pixel px (MULTI_SAMPLE): its stratified, jittered point in the pixel.
vec2 jitter(uvec2 px, uint cs) {
    uint pixel = px.y * frame.image.x + px.x;
    float r1 = unitFloat(sampleRandom(frame.sampling.y, pixel, cs, kJitterKey));
    float r2 = unitFloat(sampleRandom(frame.sampling.y, pixel, cs, kJitterKey + 1u));
    return stratified(cs, SPP, frame.sampling.w, r1, r2);
}

// Ray kinds, for the counters.
const uint kRayPrimary = 0u, kRayShadow = 1u, kRayReflection = 2u, kRayRefraction = 3u;

// One camera ray's path where mirrors or glass are compiled in (BOUNCES; frames without them take
// traceDirect): a loop over its rays, not recursion. The camera ray, then for each lit hit its
// shadow rays (SHADOWS; one per light, LIGHT_SAMPLES per area light), and the secondary rays its
// material sends on: a mirror's reflection, glass's Fresnel-weighted reflection and refraction,
// each with its throughput, kept on a small stack (kRayStack) and traced only above
// kMinThroughput and up to MAX_DEPTH bounces. One traceScene call site keeps the shader small
// (the walk is inlined once).
// cs: the pixel's camera sample (the random numbers' key); its first sets t, prim and n0.
vec3 tracePath(uvec2 px, vec3 dir, uint cs, inout TraceStats st, inout uint rays, inout uvec4 kinds,
               inout float t, inout uint prim, inout vec3 n0) {

    // The ray stack: origin, direction, throughput, the triangle it leaves, and depth | kind << 8
    // | inside << 16 (inside: the ray travels in a refracting medium).
    vec3 stO[kRayStack], stD[kRayStack], stW[kRayStack];
    uint stSkip[kRayStack], stInfo[kRayStack];
    int top = 1;
    stO[0] = frame.eye.xyz;
    stD[0] = dir;
    stW[0] = vec3(1.0);
    stSkip[0] = kMissPrim;
    stInfo[0] = kRayPrimary << 8;

    // The last hit's lights still to visit (litNext < LIGHT_COUNT): its point, normals,
    // incoming direction, diffuse weight and albedo, specular colour and exponent; and the
    // pending shadow ray with what its light adds when it reaches the light.
    // litSample: the next sample of light litNext; litHit: lit hits so far (the samples' key).
    uint litNext = 0u, litCount = 0u, litSkip = kMissPrim, litSample = 0u, litHit = 0u;
    uvec3 key = uvec3(px.y * frame.image.x + px.x, cs, 0u);
    vec3 litP = vec3(0.0), litN = vec3(0.0), litNs = vec3(0.0), litD = vec3(0.0), litW = vec3(0.0),
         litAlbedo = vec3(0.0);
    vec4 litSpec = vec4(0.0);
    vec3 shO = vec3(0.0), shD = vec3(0.0), shAdd = vec3(0.0);
    float shEnd = 0.0;

    vec3 color = vec3(0.0);
    bool shadowRay = false;  // the next ray is the pending shadow ray
    for (;;) {
        LOOP_TICK();
        vec3 o, d, w;
        float segEnd = 1.0 / 0.0;
        uint skip, info;
        if (shadowRay) {
            o = shO; d = shD; segEnd = shEnd; skip = litSkip; w = vec3(0.0); info = kRayShadow << 8;
        } else {
            if (top == 0) break;
            --top;
            o = stO[top]; d = stD[top]; w = stW[top]; skip = stSkip[top]; info = stInfo[top];
        }
        uint kind = (info >> 8) & 255u;
        float ht = 1.0 / 0.0;
        uint hp = kMissPrim;
        vec2 hb = vec2(0.0);
        bool h = traceScene(o, d, 0.0, segEnd, shadowRay, skip, ht, hp, hb, st);
        rays++;
        kinds[kind]++;
        if (shadowRay) {
            if (!h) color += shAdd;
        } else if (kind == kRayPrimary && cs == 0u) {
            t = ht;
            prim = hp;
        }
        if (!shadowRay && !h) color += w * missColor(px);
        if (!shadowRay && h) {
            uint depth = info & 255u;
            bool inside = ((info >> 16) & 1u) != 0u;
            Surface sf = shadeHit(d, ht, hp, hb, inside, w, color);
            if (kind == kRayPrimary && cs == 0u) n0 = sf.n;
            vec3 p = sf.p, n = sf.n, ns = sf.ns, mirrorW = sf.mirrorW;
            float trans = sf.trans;
            Material mat = sf.mat;

            // The lights that wait for shadow rays or samples, visited at the end of this iteration.
            if (!LIGHTS_AT_HIT && maxComponent(sf.local) > 0.0) {
                litNext = 0u;
                litCount = LIGHT_COUNT + (EMISSIVE_LIGHTS && frame.sampling.x > 0u ? 1u : 0u);
                litSample = 0u;
                if (SOFT_SHADOWS) ++litHit;
                litP = p; litN = n; litNs = ns; litD = d; litW = sf.local; litAlbedo = sf.albedo;
                litSpec = mat.specular;
                litSkip = hp;
            }

            // Secondary rays, from the offset point on the side they leave by, skipping this triangle.
            if (BOUNCES && depth < MAX_DEPTH) {
                float cosI = min(max(dot(-d, ns), 0.0), 1.0);
                vec3 reflW = w * (1.0 - trans) * mirrorW;
                vec3 refrW = vec3(0.0);
                vec3 refrD = vec3(0.0);
                if (REFRACTION && trans > 0.0) {
                    float ior = mat.absorb.a;
                    float eta = inside ? ior : 1.0 / ior;
                    float k = 1.0 - eta * eta * (1.0 - cosI * cosI);
                    float fr = 1.0;  // total internal reflection where k < 0
                    if (k >= 0.0) {
                        float cosT = sqrt(k);
                        float r0 = (1.0 - ior) / (1.0 + ior);
                        r0 *= r0;
                        float c = inside ? cosT : cosI;  // Schlick with the angle on the thinner side
                        fr = r0 + (1.0 - r0) * pow(1.0 - c, 5.0);
                        refrD = normalize(eta * d + (eta * cosI - cosT) * ns);
                        if (dot(refrD, n) >= 0.0) refrD = refract(d, n, eta);  // stays on the far side
                        if (dot(refrD, refrD) > 0.0) refrW = w * trans * (1.0 - fr);
                        else fr = 1.0;
                    }
                    reflW += w * trans * fr;
                }
                uint next = depth + 1u;
                if (REFLECTION && maxComponent(reflW) > kMinThroughput && top < int(kRayStack)) {
                    vec3 r = reflect(d, ns);
                    if (dot(r, n) <= 0.0) r = reflect(d, n);
                    stO[top] = offsetRay(p, n);
                    stD[top] = r;
                    stW[top] = reflW;
                    stSkip[top] = hp;
                    stInfo[top] = next | (kRayReflection << 8) | ((inside ? 1u : 0u) << 16);
                    ++top;
                }
                if (REFRACTION && maxComponent(refrW) > kMinThroughput && top < int(kRayStack)) {
                    stO[top] = offsetRay(p, -n);
                    stD[top] = refrD;
                    stW[top] = refrW;
                    stSkip[top] = hp;
                    stInfo[top] = next | (kRayRefraction << 8) | ((inside ? 0u : 1u) << 16);
                    ++top;
                }
            }
        }

        // The last hit's next lights: those that need no shadow ray are added here, the first
        // that does is traced by the next iteration.
        shadowRay = false;
        while (litNext < litCount) {
            LOOP_TICK();
            uint li = litNext, si = litSample++;
            if (litSample >= lightSampleCount(li)) {
                litSample = 0u;
                ++litNext;
            }
            vec3 q, tint;
            bool directional, far;
            float intensity;
            key.z = litHit;
            if (!sampleLight(li, si, litP, litSkip, key, q, directional, intensity, tint, far)) continue;
            vec3 l = directional ? -q : normalize(q - litP);
            float ndl;
            vec3 add = lightAdd(l, intensity, litNs, litD, litW, litAlbedo, litSpec, ndl);
            if (EMISSIVE_LIGHTS) add *= tint;
            if (SHADOWS && ndl > 0.0) {
                shadowSegment(litP, litN, q, l, directional, far, shO, shD, shEnd);
                shAdd = add;
                shadowRay = true;
                break;
            }
            color += add;
        }
    }

    return color;
}

// One camera ray's colour where nothing bounces (no BOUNCES): the camera ray, its hit's
// shading, then its lights' samples and their shadow rays traced in turn, without the path loop,
// whose pending-ray state would stay live across every walk (on a GPU: registers, so
// occupancy). The same order and arithmetic as tracePath; the same arguments.
vec3 traceDirect(uvec2 px, vec3 d, uint cs, inout TraceStats st, inout uint rays, inout uvec4 kinds,
                 inout float t, inout uint prim, inout vec3 n0) {
    float ht = 1.0 / 0.0;
    uint hp = kMissPrim;
    vec2 hb = vec2(0.0);
    bool h = traceScene(frame.eye.xyz, d, 0.0, 1.0 / 0.0, false, kMissPrim, ht, hp, hb, st);
    rays++;
    kinds[kRayPrimary]++;
    if (cs == 0u) {
        t = ht;
        prim = hp;
    }
    if (!h) return missColor(px);
    vec3 color = vec3(0.0), w = vec3(1.0);
    Surface sf = shadeHit(d, ht, hp, hb, false, w, color);
    if (cs == 0u) n0 = sf.n;
    // The samples' key: the pixel, its camera sample and the lit hit (the first, where sampled).
    uvec3 key = uvec3(px.y * frame.image.x + px.x, cs, SOFT_SHADOWS ? 1u : 0u);
    if (!LIGHTS_AT_HIT && maxComponent(sf.local) > 0.0) addLightSamples(sf, d, hp, key, color, st, rays, kinds[kRayShadow]);
    return color;
}

// Camera sample cs's colour: its path where something bounces, else the direct light alone.
vec3 traceCamera(uvec2 px, vec3 d, uint cs, inout TraceStats st, inout uint rays, inout uvec4 kinds,
                 inout float t, inout uint prim, inout vec3 n0) {
    if (BOUNCES) return tracePath(px, d, cs, st, rays, kinds, t, prim, n0);
    return traceDirect(px, d, cs, st, rays, kinds, t, prim, n0);
}

// One pixel: its camera rays (SPP of them, jittered, where MULTI_SAMPLE; else one through the
// centre), their colours averaged; the outputs and counters.
void shadePixel(uvec2 px) {
    if (px.x >= frame.image.x || px.y >= frame.image.y) return;
    TraceStats st = TraceStats(0u, 0u);
    if (TRACE_ONLY) {
        // The camera ray alone: its t and triangle (the renderer keeps them), a flat grey or the
        // miss colour for the image; no shading and no other ray.
        float ht = 1.0 / 0.0;
        uint hp = kMissPrim;
        vec2 hb = vec2(0.0);
        bool h = traceScene(frame.eye.xyz, primaryDirection(px), 0.0, 1.0 / 0.0, false, kMissPrim, ht, hp, hb, st);
        writePixel(px, h ? vec3(0.5) : missColor(px), ht, hp, 1u, st.cells, st.tris);
        return;
    }
    float t = 1.0 / 0.0;  // the first camera ray's hit
    uint prim = kMissPrim;
    vec3 n0 = vec3(0.0);
    uint rays = 0u;
    uvec4 kinds = uvec4(0u);
    vec3 color;
    if (MULTI_SAMPLE) {
        color = vec3(0.0);
        for (uint cs = 0u; cs < SPP; ++cs) {
            LOOP_TICK();
            color += traceCamera(px, primaryDirectionAt(px, jitter(px, cs)), cs, st, rays, kinds, t, prim, n0);
        }
        color /= float(SPP);
    } else {
        color = traceCamera(px, primaryDirection(px), 0u, st, rays, kinds, t, prim, n0);
    }
    if (DEBUG_VIEW != kViewShaded) color = debugColor(px, prim, t, n0, st);
    writePixel(px, color, t, prim, rays, st.cells, st.tris);
    if (COUNT_STATS) {
        atomicAdd(counters.raysShadow, kinds[kRayShadow]);
        atomicAdd(counters.raysReflection, kinds[kRayReflection]);
        atomicAdd(counters.raysRefraction, kinds[kRayRefraction]);
    }
}
