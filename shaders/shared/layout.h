// gridtrace GPU layout: the one place where buffer layouts, push constants, binding indices
// and specialization-constant ids are declared. Included by C++ (engine/) and by GLSL (shaders/).
// C++ checks sizes and offsets with static_asserts at the bottom; GLSL uses std430/std140 with
// only 16-byte vector members, so both sides agree without padding rules coming into play.
#ifndef GT_LAYOUT_H
#define GT_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
namespace gt::gpu {
using uint = std::uint32_t;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
#define GT_CONST inline constexpr uint
#define GT_CONSTF inline constexpr float
#define GT_FN inline constexpr
#else
#define GT_CONST const uint
#define GT_CONSTF const float
#define GT_FN
#endif

// ---- workgroup shape -------------------------------------------------------------------------
GT_CONST kTileSize = 8;  // 8x8 invocations per workgroup, one pixel each

// ---- descriptor sets and bindings ------------------------------------------------------------
// Two sets. kSetFrame: what a frame writes and the scene it shades (one set per renderer; the
// frame parameters and the counters take a dynamic offset per frame slot). kSetGrid: one grid's
// arrays and lookup data (one set per resident grid and lookup variant, so a frame binds
// whichever grid is shown). Binding numbers are unique across both sets.
GT_CONST kSetFrame = 0;
GT_CONST kSetGrid = 1;

GT_CONST kBindingFrame = 0;      // [frame] uniform FrameParams (dynamic offset: the frame slot's)
GT_CONST kBindingTriangles = 1;  // [frame] vec4[3 * numTriangles]: v0 (w = material id bits), v1, v2
GT_CONST kBindingCellStart = 2;  // [grid] uint[numCells + 1]: refs of cell c are [start[c], start[c+1])
GT_CONST kBindingRefs = 3;       // [grid] uint[]: triangle indices
GT_CONST kBindingOccupancy = 4;  // [grid] uint[]: the grid's lookup data, which kSpecSharedCache copies into
                                 // shared memory once per workgroup:
                                 // uniform grid: one bit per block of 2^shift cells per axis
                                 // (kSpecEmptyRadii: one byte per block, gt::Occupancy::radii);
                                 // adaptive grid with the tree lookup: per coarse cell of 2^shift
                                 // sub-voxels per axis, the deepest split-tree node containing it
                                 // (where descents start); unused by the adaptive map lookup
GT_CONST kBindingMaterials = 5;  // [frame] Material[]
GT_CONST kBindingColor = 6;      // [frame] storage image, r32ui view of an RGBA8 image: packColor() per
                                 // pixel (R in the low byte), row 0 = top; the window blits it, the
                                 // CLI copies it to the host
GT_CONST kBindingHitT = 7;       // [frame] float[width * height]: +inf for a miss
GT_CONST kBindingHitPrim = 8;    // [frame] uint[width * height]: 0xFFFFFFFF for a miss
GT_CONST kBindingCounters = 9;   // [frame] TraceCounters (dynamic offset: the frame slot's)
GT_CONST kBindingVoxels = 10;    // [grid] uvec4[voxels + 1]: AdaptiveVoxel, then a sentinel
GT_CONST kBindingTree = 11;      // [grid] uvec2[]: split tree (see engine/accel/adaptive_grid.h)
GT_CONST kBindingVoxelMap = 12;  // [grid] uint[]: voxel index per sub-voxel (map lookup)
GT_CONST kBindingRefTris = 13;   // [grid] vec4[3 * refs]: each reference's triangle inline, in reference
                                 // order: v0 (w = triangle index bits), v1, v2
GT_CONST kBindingTileOwners = 14; // [frame] uint[tilesX * tilesY] (kSpecTileOwners): the workgroup that shaded
                                 // each tile, packTileOwner(gl_WorkGroupID.xy); a debug output that
                                 // lets tests check the interleaved deal
GT_CONST kBindingNormals = 15;   // [frame] uint[3 * numTriangles] (kFxSmoothNormals): per-corner shading normal
                                 // (packOctNormal, unpackOctNormal), corners in triangle order; one
                                 // dummy word otherwise
GT_CONST kBindingTexCoords = 16; // [frame] vec2[3 * numTriangles] (kFxTextures): per-corner texture coordinates
                                 // (OBJ vt: u right, v up), corners in triangle order; one dummy otherwise
GT_CONST kBindingTexels = 17;    // [frame] uint[] (kFxTextures): every texture's texels, RGBA8 (R in the low
                                 // byte), row 0 = the image's top, one texture after another; where each
                                 // starts and its size are in Material::texInfo; one dummy word otherwise
GT_CONST kBindingLightTris = 18; // [frame] LightTri[max(1, emissive triangles)] (kFxSoftShadows with kFxEmission):
                                 // the emissive triangles sampled as lights, with their area-weighted
                                 // selection ranges; one dummy entry where the scene has none
// Texel views (kSpecTexelLoads): the arrays the walk reads, each its storage binding's buffer
// again as a uniform texel buffer (kTexelBindings below gives each view's source and texel).
GT_CONST kBindingRefTrisTexel = 19;  // [grid] kBindingRefTris as RGBA32F
GT_CONST kBindingVoxelsTexel = 20;   // [grid] kBindingVoxels as RGBA32UI
GT_CONST kBindingAccum = 22;     // [frame] vec4[width * height] (kSpecAccumulate): the running mean of the
                                 // frames traced since the view last changed, linear colour (xyz)
GT_CONST kBindingVoxelMapTexel = 25; // [grid] kBindingVoxelMap as R32UI
GT_CONST kBindingCellStartTexel = 26; // [grid] kBindingCellStart as R32UI
GT_CONST kBindingRefsTexel = 27;      // [grid] kBindingRefs as R32UI
GT_CONST kBindingOccupancyTexel = 28; // [grid] kBindingOccupancy as R32UI
GT_CONST kBindingTreeTexel = 29;      // [grid] kBindingTree as RG32UI
GT_CONST kBindingTrianglesTexel = 30; // [frame] kBindingTriangles as RGBA32F
GT_CONST kBindingCount = 31;     // one more than the highest binding number
// Large grids: the references past the first chunk, in kRefChunkSlots further descriptors of one
// binding array (not in kBindings). A device binds at most
// maxStorageBufferRange bytes per descriptor (128 MiB on llvmpipe), so a reference array larger
// than that is one buffer bound in chunks of 2^kSpecRefChunkShift references: chunk 0 at
// kBindingRefs, chunk c >= 1 at element c - 1 of kBindingRefChunks (unused elements bind chunk 0
// again). gridRef() in bindings.glsl is the one reader. Not in kBindings (a table of single
// descriptors, one per binding number); kChunkBindings below lists it.
GT_CONST kBindingRefChunks = 21;  // [grid] uint[] x kRefChunkSlots: reference chunks 1..kRefChunkSlots
GT_CONST kRefChunkSlots = 7;      // so at most 8 chunks: 1 GiB of references on llvmpipe
// The scene's triangles (kBindingTriangles) likewise: chunk 0 at kBindingTriangles, chunk c >= 1
// at element c - 1 of kBindingTriChunks, 2^kSpecTriChunkShift vec4s each; triVert() in
// bindings.glsl is the one reader. Three slots: llvmpipe binds at most 32 storage buffers a
// stage, and four chunks of its 128 MiB range hold 11 M triangles.
GT_CONST kBindingTriChunks = 23;  // [frame] vec4[] x kTriChunkSlots: triangle chunks 1..kTriChunkSlots
GT_CONST kTriChunkSlots = 3;
// The uniform grid's cell starts (kBindingCellStart) likewise: chunk 0 at kBindingCellStart,
// chunk c >= 1 at element c - 1 of kBindingCellChunks, 2^kSpecCellChunkShift entries each;
// gridCellStart() in bindings.glsl is the one reader. Two slots: three chunks of 128 MiB hold 100 M
// cells (lambda 4 at 25 M triangles).
GT_CONST kBindingCellChunks = 24; // [grid] uint[] x kCellChunkSlots: cell-start chunks 1..kCellChunkSlots
GT_CONST kCellChunkSlots = 2;

// ---- specialization constant ids -------------------------------------------------------------
GT_CONST kSpecShadows = 0;      // bool: trace one shadow ray per primary hit
GT_CONST kSpecSharedCache = 1;  // bool: the lookup data (kBindingOccupancy) cached in shared memory
GT_CONST kSpecPersistent = 2;   // bool: fixed groupsX x groupsY workgroups, interleaved tiles
GT_CONST kSpecDumpHits = 3;     // bool: write HitT / HitPrim
GT_CONST kSpecCountStats = 4;   // bool: count cells visited / triangles tested
GT_CONST kSpecSharedWords = 5;  // uint: size of the shared lookup array in 32-bit words
GT_CONST kSpecLoopGuard = 6;    // uint: flag pixels past this many loop iterations (0 = off); see bindings.glsl
GT_CONST kSpecGridKind = 7;     // uint: kGridUniform or kGridAdaptive
GT_CONST kSpecTreeLookup = 8;   // bool: adaptive lookups descend the split tree (else the map)
GT_CONST kSpecInlineTris = 9;   // bool: read triangles from kBindingRefTris (no reference indirection)
GT_CONST kSpecEmptyRadii = 10;  // bool: kBindingOccupancy holds per-block empty radii (bytes), not bits
GT_CONST kSpecBaselineWoop = 11; // bool: baseline.comp uses the watertight test (else Moller-Trumbore)
GT_CONST kSpecTileOwners = 12;  // bool: write kBindingTileOwners
GT_CONST kSpecSkipEmpty = 13;   // bool: uniform grid: an empty cell checks its occupancy block and crosses
                                // empty blocks in one step (off where the grid has too few empty blocks
                                // for the check to pay; the same cells' triangles are tested either way)
GT_CONST kSpecDebugView = 14;   // uint: what a pixel shows, one of kView* below; the heat maps count
                                // per pixel, so only their variants carry the counting code

// ---- debug views (kSpecDebugView) ----------------------------------------------------------
GT_CONST kViewShaded = 0;   // Lambert + shadow (the renderer's image)
GT_CONST kViewNormals = 1;  // the facing normal, n * 0.5 + 0.5
GT_CONST kViewDepth = 2;    // primary hit distance, white near to black at FrameParams::shading.w
GT_CONST kViewCells = 3;    // heat map: cells (voxels) visited by the pixel's rays
GT_CONST kViewTris = 4;     // heat map: triangles tested by the pixel's rays
GT_CONST kViewCount = 5;

GT_CONST kSpecOffsetMode = 15;  // uint: where a shadow ray starts (kOffsetRobust, kOffsetFixed, kOffsetNone)
GT_CONST kSpecEffects = 16;     // uint: the effect set compiled in, kFx* bits below (what the scene calls for,
                                // less what --effects switched off); an absent effect casts no ray
GT_CONST kSpecMaxDepth = 17;    // uint: secondary bounces a path may take (0: primary and shadow rays only)
GT_CONST kSpecLightSamples = 18; // uint: shadow-ray samples per hit on each area light (kFxSoftShadows), >= 1
GT_CONST kSpecSpp = 19;          // uint: camera rays per pixel (kFxMultiSample where > 1), >= 1
GT_CONST kSpecLightCount = 20;   // uint: the frame's lights in FrameParams::lights (<= kMaxLights), fixed per scene,
                                 // so the shading's loop over them has a constant trip count and unrolls
GT_CONST kSpecTraceOnly = 21;   // bool: the camera ray only, its t and triangle written (kBindingHitT/HitPrim),
                                // no shading and no other ray: the work a trace-only tracer times

GT_CONST kSpecRefChunkShift = 22; // uint: references per chunk of kBindingRefs/kBindingRefChunks = 2^shift;
                                // 0 = one chunk (no split: gridRef reads kBindingRefs directly)
GT_CONST kSpecAccumulate = 23;  // bool: progressive refinement (the window at rest): each pixel's colour joins
                                // the running mean in kBindingAccum with weight FrameParams::forward.w, and
                                // the pixel shows the mean
// Frames the running mean of kSpecAccumulate averages evenly; past them it becomes a moving
// average over about this many frames (the window keeps refining without a float sum growing).
GT_CONST kAccumulateFrames = 1024;
GT_CONST kSpecTriChunkShift = 24; // uint: vec4s per chunk of kBindingTriangles/kBindingTriChunks = 2^shift;
                                  // 0 = one chunk (triVert reads kBindingTriangles directly)
GT_CONST kSpecCellChunkShift = 25; // uint: entries per chunk of kBindingCellStart/kBindingCellChunks = 2^shift;
                                   // 0 = one chunk (gridCellStart reads kBindingCellStart directly)
GT_CONST kSpecTexelLoads = 26;  // bool: the walks and the shading read the grid's arrays and the triangles
                                // through their texel views (kBinding*Texel) instead of as storage buffers
                                // (only where no array is bound in chunks and each fits the device's
                                // maxTexelBufferElements)

// kSpecEffects bits. Shadows stay kSpecShadows (their own switch since the first kernel).
GT_CONST kFxReflection = 1u;     // mirror rays (mirror materials, and glass's Fresnel reflection)
GT_CONST kFxRefraction = 2u;     // refracted rays through glass (Schlick Fresnel, total internal reflection, Beer)
GT_CONST kFxSpecular = 4u;       // Blinn-Phong highlights
GT_CONST kFxEmission = 8u;       // emissive surfaces add their radiance
GT_CONST kFxSmoothNormals = 16u; // interpolated shading normals (kBindingNormals)
GT_CONST kFxTextures = 32u;      // diffuse textures (kBindingTexCoords, kBindingTexels, Material::texInfo)
GT_CONST kFxSoftShadows = 64u;   // area lights (spheres, rectangles) and, with kFxEmission, emissive triangles
                                 // sampled kSpecLightSamples times per hit, one shadow ray per sample;
                                 // off: each area light shines as a point at its centre
GT_CONST kFxMultiSample = 128u;  // kSpecSpp stratified, jittered camera rays per pixel, averaged
GT_CONST kFxAll = 255u;
// A secondary ray is cast only where its throughput (largest channel) is above this.
GT_CONSTF kMinThroughput = 1.0f / 512.0f;
// Secondary rays a pixel may hold pending at once (glass splits one ray into two).
GT_CONST kRayStack = 8;
// Lights a frame carries (FrameParams::lights); scene files may list at most this many.
GT_CONST kMaxLights = 4;

// Light kinds, two bits per light in FrameParams::lightInfo.y (light i at bits 2i, 2i+1).
GT_CONST kLightPoint = 0;
GT_CONST kLightDirectional = 1;
GT_CONST kLightSphere = 2;  // lights[i].xyz centre, lightEdgeU[i].w radius
GT_CONST kLightRect = 3;    // lights[i].xyz corner, lightEdgeU[i].xyz and lightEdgeV[i].xyz its edges; it
                            // shines to the side of cross(U, V)
GT_FN uint lightKind(uint kinds, uint i) { return (kinds >> (2u * i)) & 3u; }

// The random numbers of sampling (light samples, sub-pixel jitter): one integer hash, the same
// code on the GPU and in the oracle, so both draw the same sequence. pcgHash is the PCG hash
// (Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 2020); sampleRandom chains it over
// the frame seed, the pixel, the pixel's camera sample and a sample key; unitFloat maps the top
// 24 bits to [0, 1) exactly (both sides get the same float).
GT_FN uint pcgHash(uint x) {
    uint state = x * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
GT_FN uint sampleRandom(uint seed, uint pixel, uint cameraSample, uint key) {
    return pcgHash(key + pcgHash(cameraSample + pcgHash(pixel + pcgHash(seed))));
}
GT_FN float unitFloat(uint r) { return float(r >> 8u) * (1.0f / 16777216.0f); }
// Sample keys: light sample s of light li at the path's hit h, dimension k (0..2); the camera
// jitter's two dimensions.
GT_FN uint lightSampleKey(uint hit, uint li, uint s, uint k) { return ((hit * 8u + li) * 4096u + s) * 4u + k; }
GT_CONST kJitterKey = 0xFFFFFFF0u;
// Stratification of sample s of n over the unit square: an m x m grid of jittered cells where
// n = m·m, else n strips along the first dimension (the second free). Returns m, or 0 for strips.
// The host computes it (FrameParams::sampling.zw) so that the shader runs no loop for it.
GT_FN uint squareSide(uint n) {
    uint m = 1u;
    while ((m + 1u) * (m + 1u) <= n) ++m;
    return m * m == n ? m : 0u;
}
// Light samples per hit at most (the keys above hold 4096; llvmpipe's loop limit bounds it lower).
GT_CONST kMaxLightSamples = 1024;
// A shadow ray toward a point on an emissive triangle stops at this fraction of the distance, so
// that it does not find the triangle it aims at.
GT_CONSTF kLightTriReach = 1.0f - 1.0f / 1024.0f;
GT_CONST kMaxSpp = 1024;
// A light sample lights a hit only where n·l exceeds this (a cosine of 89.99 degrees): below it
// its share is under 1/8192 of the light's, and n·l is then mostly rounding (a lamp's
// coplanar triangles lighting each other), which float and double would decide differently.
GT_CONSTF kMinLitCosine = 1.0f / 8192.0f;

// One emissive triangle sampled as a light (kBindingLightTris): chosen where a light sample's
// stratified first coordinate, times 2^24, lies in [cdfLo, cdfHi) (area-weighted, the last ending
// at 2^24), then a uniform point on it from that coordinate rescaled to the range; areaOverP is its area over its probability (cdfHi − cdfLo) / 2^24, in float, the estimator's
// weight. FrameParams::sampling.x counts them.
struct LightTri {
    uint prim;
    uint cdfLo;
    uint cdfHi;
    float areaOverP;
};

// kSpecOffsetMode values: the robust offset (offsetRay, Wächter & Binder; the default), a fixed
// distance along the normal (FrameParams.shading.y, world units), or the hit point itself. Every
// mode skips the triangle the shadow ray leaves. The accuracy sweep (gridtrace accuracy) measures
// what each costs in acne and light leaks.
GT_CONST kOffsetRobust = 0;
GT_CONST kOffsetFixed = 1;
GT_CONST kOffsetNone = 2;

// The workgroup id as kBindingTileOwners stores it.
GT_FN uint packTileOwner(uint groupX, uint groupY) { return groupX | (groupY << 16u); }

// ---- uniform-grid lookup data in kBindingOccupancy (written by gt::buildOccupancy and
// gt::addEmptyRadii, read by dda_uniform.glsl and the CPU walk through these functions) ------
// Bits: block i (x + bx·(y + by·z)) is occupied when bit occupancyShift(i) of word
// occupancyWord(i) is set.
GT_FN uint occupancyWord(uint block) { return block >> 5u; }
GT_FN uint occupancyShift(uint block) { return block & 31u; }
GT_FN bool occupancyBit(uint word, uint block) { return ((word >> occupancyShift(block)) & 1u) != 0u; }
// Empty radii (kSpecEmptyRadii): one byte per block, four to a word, low byte first.
GT_FN uint radiusWord(uint block) { return block >> 2u; }
GT_FN uint radiusShift(uint block) { return (block & 3u) * 8u; }
GT_FN uint radiusByte(uint word, uint block) { return (word >> radiusShift(block)) & 255u; }

GT_CONST kGridUniform = 0;
GT_CONST kGridAdaptive = 1;

GT_CONST kMissPrim = 0xFFFFFFFFu;
GT_CONST kNoLink = 0xFFFFFFFFu;  // AdaptiveGrid::faceLinks: no single neighbour across the face
// AdaptiveGrid::faceLinks index of voxel v's face on axis (0..2), positive side or not.
GT_FN uint voxelLinkIndex(uint voxel, uint axis, bool positive) { return 6u * voxel + 2u * axis + (positive ? 1u : 0u); }

// Shadow-ray origin offset along the normal (Wächter & Binder, Ray Tracing Gems ch. 6):
// kOffsetIntScale float ulps where |coordinate| >= kOffsetOrigin, else kOffsetFloatScale
// absolute. The shadow ray also skips the triangle it leaves, so the offset only has to clear
// neighbouring triangles: 4 ulps (not the chapter's 256, which at 1e5 is 2 units and lifts
// the ray over small occluders) and 2^-20 near the origin (1/65536 is a third of a 1e-4-scale
// box). Measured in tests/stability/robustness_test.cpp.
GT_CONSTF kOffsetOrigin = 1.0f / 1024.0f;
GT_CONSTF kOffsetFloatScale = 1.0f / 1048576.0f;
GT_CONSTF kOffsetIntScale = 4.0f;

struct FrameParams {
    vec4 eye;          // xyz: camera position
    vec4 forward;      // xyz: f = normalize(target - eye), w: this frame's weight in the running mean
                       // (kSpecAccumulate): 1 / (frames in the mean + 1); 1 starts it afresh
    vec4 right;        // xyz: r * tan(fov/2) * W/H
    vec4 up;           // xyz: u * tan(fov/2)
    vec4 gridMin;      // xyz: grid box minimum
    vec4 gridMax;      // xyz: grid box maximum
    vec4 cellSize;     // xyz: (max - min) / res (adaptive: sub-voxel size)
    vec4 invCellSize;  // xyz: res / (max - min)
    uvec4 gridRes;     // xyz: cells per axis (adaptive: lattice), w: total cells (adaptive: voxels)
    vec4 light;        // xyz: point light position, w: intensity
    vec4 shading;      // x: ambient term, y: fixed shadow-ray offset (world units, kSpecOffsetMode ==
                       // kOffsetFixed), z: heat-map count shown as the ramp's top (kViewCells/kViewTris),
                       // w: depth view's far distance
    uvec4 image;       // x: width, y: height, z: tilesX, w: tilesY
    uvec4 schedule;    // x: groupsX, y: groupsY, z: numTriangles, w: unused
    uvec4 occupancy;   // xyz: blocks (coarse cells) per axis, w: log2 of their edge in cells
    // The lights the shading loop visits (light above is lights[0] as a point, for the baseline
    // kernel): xyz: a point light's position or the direction a directional light's rays travel
    // (unit), a sphere's centre or a rectangle's corner, w: intensity; lightInfo x: count (at most
    // kMaxLights; the shaders read the same number as kSpecLightCount), y: each light's kind (kLight*, two bits each, lightKind), z: the sky term's
    // strength (float bits; 0 but where the light follows the camera, scene.h kDefaultSky).
    vec4 lights[kMaxLights];
    uvec4 lightInfo;
    // Area lights (kLightSphere: w radius; kLightRect: the two edges, xyz).
    vec4 lightEdgeU[kMaxLights];
    vec4 lightEdgeV[kMaxLights];
    // x: emissive triangles in kBindingLightTris (0: none sampled), y: the frame's random seed
    // (fixed, TraceOptions::seed, so that a frame renders the same twice), z: squareSide of the
    // light samples, w: squareSide of the camera samples.
    uvec4 sampling;
};

// One adaptive-grid voxel in 16 bytes, read with one aligned 16-byte load (the host's
// gt::AdaptiveVoxel keeps more): the lattice box the walk crosses it by, [lo, hi) — the voxel's
// walk box (its own box, or grown over neighbours listing only its triangles) — as 16-bit
// fields, lo and hi - 1 (lattice coordinates < 2^16), and the start of its references.
// References are stored in voxel order, so a voxel's end is the next voxel's refStart; the array
// ends with one sentinel whose refStart is the number of references. The renderer packs the
// fields and dda_adaptive.glsl unpacks them with the two functions below.
struct AdaptiveVoxel {
    uint loXY;      // lo.x | lo.y << 16
    uint loZhiX;    // lo.z | (hi.x - 1) << 16
    uint hiYZ;      // (hi.y - 1) | (hi.z - 1) << 16
    uint refStart;  // references [refStart, next voxel's refStart)
};
// Two lattice coordinates (< 2^16) in one word of AdaptiveVoxel, and back.
GT_FN uint packLatticePair(uint low, uint high) { return low | (high << 16u); }
GT_FN uint latticeLow(uint word) { return word & 0xFFFFu; }
GT_FN uint latticeHigh(uint word) { return word >> 16u; }

// The heat maps' colour ramp (kViewCells, kViewTris): x in [0, 1] from dark blue through
// cyan, green and yellow to red, piecewise linear over five stops. The shader colours pixels
// with it and the window's legend draws the same ramp.
GT_FN vec4 heatRamp(float x) {
    float s = (x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x)) * 4.0f;
    float r = s < 2.0f ? 0.0f : (s < 3.0f ? s - 2.0f : 1.0f);
    float g = s < 1.0f ? s : (s < 3.0f ? 1.0f : 4.0f - s);
    float b = s < 1.0f ? 0.35f + 0.65f * s : (s < 2.0f ? 2.0f - s : 0.0f);
    return vec4(r, g, b, 1.0f);
}

// A shading normal in one word (kBindingNormals): its octahedral coordinates (the unit
// normal divided by |x| + |y| + |z|, the lower half folded over the upper) as two signed
// fixed-point numbers of 15 fraction bits, x in the low half; kZeroNormal for a corner without
// one (degenerate triangles: the shading keeps the geometric normal). Directions within 1e-4
// rad; 12 bytes a triangle where float vectors took 48. The shader and the oracle decode
// alike (power-of-two scale and exact operations), so both shade with the same normals.
GT_CONST kZeroNormal = 0x80008000u;
GT_CONSTF kOctNormalScale = 32768.0f;
GT_FN vec3 unpackOctNormal(uint w) {
    if (w == kZeroNormal) return vec3(0.0f);
    float x = float(int(w << 16u) >> 16) * (1.0f / kOctNormalScale);
    float y = float(int(w) >> 16) * (1.0f / kOctNormalScale);
    float z = 1.0f - (x < 0.0f ? -x : x) - (y < 0.0f ? -y : y);
    float t = z < 0.0f ? -z : 0.0f;
    x += x >= 0.0f ? -t : t;
    y += y >= 0.0f ? -t : t;
    return vec3(x, y, z);  // not unit length: normalized before interpolating
}

struct Material {
    vec4 albedo;    // rgb: diffuse reflectance, a: unused
    vec4 specular;  // rgb: Blinn-Phong colour (Ks), a: exponent (Ns)
    vec4 mirror;    // rgb: mirror reflectance, a: transmission (fraction refracted)
    vec4 absorb;    // rgb: transmittance per unit distance inside (Tf, Beer), a: index of refraction
    vec4 emission;  // rgb: emitted radiance (Ke), a: kEmitFrontOnly where it emits to the front
                    // side only (the side of cross(v1 - v0, v2 - v0)), kEmitBothSides otherwise
    uvec4 texInfo;  // kFxTextures: x: first texel's index in kBindingTexels (kNoTexture: untextured, the
                    // albedo shades), y: width, z: height (texels), w: unused
};
// Material::emission.a: which sides of its triangles a material emits to.
GT_CONSTF kEmitBothSides = 0.0f;
GT_CONSTF kEmitFrontOnly = 1.0f;
// Material::texInfo.x of an untextured material.
GT_CONST kNoTexture = 0xFFFFFFFFu;

// How a texel's 8-bit channel c becomes a linear reflectance (the inverse of packColor's gamma,
// so that a texture shows its own colours where it is fully lit): (c / 255)^kTexelGamma. The
// shader (shading.glsl textureAlbedo) and the oracle (scene/texture.h sampleTexture) decode alike.
GT_CONSTF kTexelGamma = 2.2f;

struct TraceCounters {
    uint rays;          // rays traced (all kinds)
    uint cellsVisited;  // DDA steps over all rays
    uint trisTested;    // ray-triangle tests over all rays
    uint hits;          // primary rays that hit
    uint loopLimited;   // pixels whose invocation passed the loop guard (results not trusted)
    uint raysPrimary;   // camera rays
    uint raysShadow;    // shadow rays (from every hit that is lit)
    uint raysReflection;  // mirror and Fresnel-reflected rays
    uint raysRefraction;  // refracted rays
    uint pad0, pad1, pad2;
};

#ifdef __cplusplus
static_assert(sizeof(FrameParams) == (16 + 3 * kMaxLights) * 16);
static_assert(offsetof(FrameParams, lightEdgeU) == (15 + kMaxLights) * 16);
static_assert(offsetof(FrameParams, sampling) == (15 + 3 * kMaxLights) * 16);
static_assert(sizeof(LightTri) == 16);
static_assert(offsetof(FrameParams, lights) == 14 * 16);
static_assert(offsetof(FrameParams, eye) == 0);
static_assert(offsetof(FrameParams, gridRes) == 8 * 16);
static_assert(offsetof(FrameParams, light) == 9 * 16);
static_assert(offsetof(FrameParams, image) == 11 * 16);
static_assert(offsetof(FrameParams, occupancy) == 13 * 16);
static_assert(sizeof(Material) == 6 * 16);
static_assert(offsetof(Material, texInfo) == 5 * 16);
static_assert(offsetof(Material, absorb) == 3 * 16);
static_assert(sizeof(AdaptiveVoxel) == 16);
static_assert(offsetof(AdaptiveVoxel, hiYZ) == 8);
static_assert(offsetof(AdaptiveVoxel, refStart) == 12);
static_assert(sizeof(TraceCounters) == 48);
static_assert(offsetof(TraceCounters, raysRefraction) == 32);
static_assert(offsetof(TraceCounters, loopLimited) == 16);
static_assert(offsetof(TraceCounters, trisTested) == 8);

// Each binding's set and descriptor type, in binding order: the renderer builds both set
// layouts from this table, and the GLSL declarations (bindings.glsl) follow it.
enum class BindingType : uint { UniformDynamic, Storage, StorageDynamic, StorageImage, UniformTexel };
struct BindingDecl {
    uint binding, set;
    BindingType type;
};
inline constexpr BindingDecl kBindings[] = {
    {kBindingFrame, kSetFrame, BindingType::UniformDynamic},
    {kBindingTriangles, kSetFrame, BindingType::Storage},
    {kBindingCellStart, kSetGrid, BindingType::Storage},
    {kBindingRefs, kSetGrid, BindingType::Storage},
    {kBindingOccupancy, kSetGrid, BindingType::Storage},
    {kBindingMaterials, kSetFrame, BindingType::Storage},
    {kBindingColor, kSetFrame, BindingType::StorageImage},
    {kBindingHitT, kSetFrame, BindingType::Storage},
    {kBindingHitPrim, kSetFrame, BindingType::Storage},
    {kBindingCounters, kSetFrame, BindingType::StorageDynamic},
    {kBindingVoxels, kSetGrid, BindingType::Storage},
    {kBindingTree, kSetGrid, BindingType::Storage},
    {kBindingVoxelMap, kSetGrid, BindingType::Storage},
    {kBindingRefTris, kSetGrid, BindingType::Storage},
    {kBindingTileOwners, kSetFrame, BindingType::Storage},
    {kBindingNormals, kSetFrame, BindingType::Storage},
    {kBindingTexCoords, kSetFrame, BindingType::Storage},
    {kBindingTexels, kSetFrame, BindingType::Storage},
    {kBindingLightTris, kSetFrame, BindingType::Storage},
    {kBindingRefTrisTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingVoxelsTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingAccum, kSetFrame, BindingType::Storage},
    {kBindingVoxelMapTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingCellStartTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingRefsTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingOccupancyTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingTreeTexel, kSetGrid, BindingType::UniformTexel},
    {kBindingTrianglesTexel, kSetFrame, BindingType::UniformTexel},
};
// Each texel view's storage binding (whose buffer it views) and texel: 4 bytes a component,
// `components` of them (1, 2 or 4), float or unsigned. bindings.glsl declares each view with the
// matching sampler type (samplerBuffer for float, usamplerBuffer for unsigned); the validation
// layer checks view format against sampler type on every dispatch the tests record.
struct TexelBindingDecl {
    uint binding, source, components;
    bool isFloat;
};
inline constexpr TexelBindingDecl kTexelBindings[] = {
    {kBindingRefTrisTexel, kBindingRefTris, 4, true},     {kBindingVoxelsTexel, kBindingVoxels, 4, false},
    {kBindingVoxelMapTexel, kBindingVoxelMap, 1, false},  {kBindingCellStartTexel, kBindingCellStart, 1, false},
    {kBindingRefsTexel, kBindingRefs, 1, false},          {kBindingOccupancyTexel, kBindingOccupancy, 1, false},
    {kBindingTreeTexel, kBindingTree, 2, false},          {kBindingTrianglesTexel, kBindingTriangles, 4, true},
};
constexpr const TexelBindingDecl* texelBinding(uint binding) {
    for (const TexelBindingDecl& t : kTexelBindings)
        if (t.binding == binding) return &t;
    return nullptr;
}
constexpr bool texelTableMatches() {
    uint views = 0;
    for (const BindingDecl& d : kBindings) {
        if (d.type != BindingType::UniformTexel) continue;
        const TexelBindingDecl* t = texelBinding(d.binding);
        if (!t) return false;
        bool sourceInSet = false;
        for (const BindingDecl& s : kBindings) sourceInSet |= s.binding == t->source && s.set == d.set && s.type == BindingType::Storage;
        if (!sourceInSet) return false;
        ++views;
    }
    return views == sizeof(kTexelBindings) / sizeof(kTexelBindings[0]);
}
static_assert(texelTableMatches(), "every texel view has one kTexelBindings row naming a storage binding of its own set");
// Binding numbers ascend (numbers kept for later bindings may be missing) and stay below kBindingCount.
// Bindings of several descriptors (a binding array), outside kBindings.
struct ChunkBindingDecl {
    uint binding, set, count;
};
inline constexpr ChunkBindingDecl kChunkBindings[] = {
    {kBindingRefChunks, kSetGrid, kRefChunkSlots},
    {kBindingTriChunks, kSetFrame, kTriChunkSlots},
    {kBindingCellChunks, kSetGrid, kCellChunkSlots},
};
constexpr bool bindingTableInOrder() {
    uint next = 0;
    for (const BindingDecl& d : kBindings) {
        if (d.binding < next || d.binding >= kBindingCount || d.set > kSetGrid) return false;
        next = d.binding + 1u;
    }
    return next == kBindingCount;
}
static_assert(bindingTableInOrder(), "kBindings lists each binding once, in ascending order, in set 0 or 1");
// Storage buffers the trace kernels bind, single and in chunk arrays: within the 32 a stage
// that llvmpipe allows (maxPerStageDescriptorStorageBuffers, the smallest among the devices the
// project runs on): 30 with the chunk slots above, so two are left for a further binding or slot.
GT_CONST kMaxStageStorageBuffers = 32;
constexpr uint stageStorageBuffers() {
    uint n = 0;
    for (const BindingDecl& d : kBindings) n += d.type == BindingType::Storage || d.type == BindingType::StorageDynamic;
    for (const ChunkBindingDecl& c : kChunkBindings) n += c.count;
    return n;
}
static_assert(stageStorageBuffers() <= kMaxStageStorageBuffers,
              "more storage buffers than llvmpipe binds a stage: take chunk slots away first");
static_assert(kViewCount == 5 && kSpecDebugView == 14);
static_assert(kRefChunkSlots == 7, "gridRef() in bindings.glsl names each slot in a case of its own");
static_assert(kTriChunkSlots == 3, "triVert() in bindings.glsl names each slot in a case of its own");
static_assert(kCellChunkSlots == 2, "gridCellStart() in bindings.glsl names each slot in a case of its own");
}  // namespace gt::gpu
#endif
#undef GT_CONST
#undef GT_CONSTF
#undef GT_FN
#endif  // GT_LAYOUT_H
