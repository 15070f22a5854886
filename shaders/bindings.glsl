// Descriptor bindings and specialization constants of trace.comp (ids from shared/layout.h).
#include "shared/layout.h"

layout(constant_id = kSpecShadows) const bool SHADOWS = true;
layout(constant_id = kSpecSharedCache) const bool SHARED_CACHE = false;
layout(constant_id = kSpecPersistent) const bool PERSISTENT = false;
layout(constant_id = kSpecDumpHits) const bool DUMP_HITS = false;
layout(constant_id = kSpecCountStats) const bool COUNT_STATS = false;
layout(constant_id = kSpecSharedWords) const uint SHARED_WORDS = 1;
layout(constant_id = kSpecLoopGuard) const uint LOOP_GUARD = 0;
layout(constant_id = kSpecGridKind) const uint GRID_KIND = kGridUniform;
layout(constant_id = kSpecTreeLookup) const bool TREE_LOOKUP = false;
layout(constant_id = kSpecTraceOnly) const bool TRACE_ONLY = false;
layout(constant_id = kSpecAccumulate) const bool ACCUMULATE = false;
layout(constant_id = kSpecInlineTris) const bool INLINE_TRIS = true;
layout(constant_id = kSpecTexelLoads) const bool TEXEL_LOADS = false;
layout(constant_id = kSpecEmptyRadii) const bool EMPTY_RADII = false;
layout(constant_id = kSpecBaselineWoop) const bool BASELINE_WOOP = false;
layout(constant_id = kSpecTileOwners) const bool TILE_OWNERS = false;
layout(constant_id = kSpecSkipEmpty) const bool SKIP_EMPTY = true;
layout(constant_id = kSpecDebugView) const uint DEBUG_VIEW = kViewShaded;
// Per-pixel counting of cells and triangles: for the counters, and in the heat-map variants.
const bool COUNT_PIXEL = COUNT_STATS || DEBUG_VIEW == kViewCells || DEBUG_VIEW == kViewTris;
layout(constant_id = kSpecOffsetMode) const uint OFFSET_MODE = kOffsetRobust;
// The scene's effect set (kFx* bits): each effect's code is compiled in only where it is set.
layout(constant_id = kSpecEffects) const uint EFFECTS = 0u;
layout(constant_id = kSpecMaxDepth) const uint MAX_DEPTH = 0u;
layout(constant_id = kSpecRefChunkShift) const uint REF_CHUNK_SHIFT = 0u;
layout(constant_id = kSpecTriChunkShift) const uint TRI_CHUNK_SHIFT = 0u;
layout(constant_id = kSpecCellChunkShift) const uint CELL_CHUNK_SHIFT = 0u;
const bool REFLECTION = (EFFECTS & kFxReflection) != 0u;
const bool REFRACTION = (EFFECTS & kFxRefraction) != 0u;
const bool SPECULAR = (EFFECTS & kFxSpecular) != 0u;
const bool EMISSION = (EFFECTS & kFxEmission) != 0u;
const bool SMOOTH_NORMALS = (EFFECTS & kFxSmoothNormals) != 0u;
const bool TEXTURES = (EFFECTS & kFxTextures) != 0u;
const bool BOUNCES = (REFLECTION || REFRACTION) && MAX_DEPTH > 0u;
layout(constant_id = kSpecLightSamples) const uint LIGHT_SAMPLES = 1u;
layout(constant_id = kSpecSpp) const uint SPP = 1u;
layout(constant_id = kSpecLightCount) const uint LIGHT_COUNT = 0u;
const bool SOFT_SHADOWS = (EFFECTS & kFxSoftShadows) != 0u;
const bool MULTI_SAMPLE = (EFFECTS & kFxMultiSample) != 0u && SPP > 1u;
// Emissive triangles sampled as lights (they are area lights, and they emit).
const bool EMISSIVE_LIGHTS = SOFT_SHADOWS && EMISSION;

// Loop guard for Mesa's llvmpipe: it ends every loop of an invocation once the loops of that
// invocation have run 65535 iterations in total (LP_MAX_TGSI_LOOP_ITERATIONS, shared by all
// loops), silently. Each SIMD iteration is counted once (by the elected lane); a pixel whose
// subgroup total passed LOOP_GUARD is reported so the host can re-render or refuse.
uint gLoopTicks = 0u;
#define LOOP_TICK() if (LOOP_GUARD != 0u && subgroupElect()) gLoopTicks++

// Set kSetFrame: the frame, the scene, the outputs.
layout(std140, set = kSetFrame, binding = kBindingFrame) uniform FrameBlock { FrameParams frame; };
layout(std430, set = kSetFrame, binding = kBindingTriangles) restrict readonly buffer TriangleBlock { vec4 triVerts[]; };
layout(std430, set = kSetFrame, binding = kBindingTriChunks) restrict readonly buffer TriChunkBlock { vec4 v[]; } triChunks[kTriChunkSlots];
layout(std430, set = kSetFrame, binding = kBindingMaterials) restrict readonly buffer MaterialBlock { Material materials[]; };
layout(set = kSetFrame, binding = kBindingColor, r32ui) uniform restrict writeonly uimage2D outColor;
layout(std430, set = kSetFrame, binding = kBindingHitT) writeonly buffer HitTBlock { float outHitT[]; };
layout(std430, set = kSetFrame, binding = kBindingHitPrim) writeonly buffer HitPrimBlock { uint outHitPrim[]; };
layout(std430, set = kSetFrame, binding = kBindingCounters) buffer CounterBlock { TraceCounters counters; };
layout(std430, set = kSetFrame, binding = kBindingTileOwners) writeonly buffer TileOwnerBlock { uint tileOwners[]; };
layout(std430, set = kSetFrame, binding = kBindingNormals) restrict readonly buffer NormalBlock { uint cornerNormals[]; };
layout(std430, set = kSetFrame, binding = kBindingTexCoords) restrict readonly buffer TexCoordBlock { vec2 cornerUVs[]; };
layout(std430, set = kSetFrame, binding = kBindingTexels) restrict readonly buffer TexelBlock { uint texels[]; };
layout(std430, set = kSetFrame, binding = kBindingLightTris) restrict readonly buffer LightTriBlock { LightTri lightTris[]; };
layout(std430, set = kSetFrame, binding = kBindingAccum) restrict buffer AccumBlock { vec4 accum[]; };
// Set kSetGrid: the grid a frame walks.
layout(std430, set = kSetGrid, binding = kBindingCellStart) restrict readonly buffer CellBlock { uint cellStart[]; };
layout(std430, set = kSetGrid, binding = kBindingRefs) restrict readonly buffer RefBlock { uint refs[]; };
layout(std430, set = kSetGrid, binding = kBindingOccupancy) restrict readonly buffer OccBlock { uint occupancy[]; };
layout(std430, set = kSetGrid, binding = kBindingVoxels) restrict readonly buffer VoxelBlock { uvec4 voxels[]; };  // AdaptiveVoxel
layout(std430, set = kSetGrid, binding = kBindingTree) restrict readonly buffer TreeBlock { uvec2 treeNodes[]; };
layout(std430, set = kSetGrid, binding = kBindingVoxelMap) restrict readonly buffer VoxelMapBlock { uint voxelMap[]; };
layout(std430, set = kSetGrid, binding = kBindingRefTris) restrict readonly buffer RefTriBlock { vec4 refTris[]; };
// The same arrays as texel views (kSpecTexelLoads; layout.h). llvmpipe reads a storage buffer at
// per-lane offsets one lane at a time, each with its own bounds check and branch, but fetches
// texels for all lanes at once.
layout(set = kSetGrid, binding = kBindingRefTrisTexel) uniform samplerBuffer refTrisTexel;
layout(set = kSetGrid, binding = kBindingVoxelsTexel) uniform usamplerBuffer voxelsTexel;
layout(set = kSetGrid, binding = kBindingVoxelMapTexel) uniform usamplerBuffer voxelMapTexel;
layout(set = kSetGrid, binding = kBindingCellStartTexel) uniform usamplerBuffer cellStartTexel;
layout(set = kSetGrid, binding = kBindingRefsTexel) uniform usamplerBuffer refsTexel;
layout(set = kSetGrid, binding = kBindingOccupancyTexel) uniform usamplerBuffer occupancyTexel;
layout(set = kSetGrid, binding = kBindingTreeTexel) uniform usamplerBuffer treeTexel;
layout(set = kSetFrame, binding = kBindingTrianglesTexel) uniform samplerBuffer trianglesTexel;
layout(std430, set = kSetGrid, binding = kBindingRefChunks) restrict readonly buffer RefChunkBlock { uint d[]; } refChunks[kRefChunkSlots];
layout(std430, set = kSetGrid, binding = kBindingCellChunks) restrict readonly buffer CellChunkBlock { uint d[]; } cellChunks[kCellChunkSlots];

// Vertex i of the scene's triangles (3·triangle + corner; the one reader of kBindingTriangles):
// one array, or chunks of 2^TRI_CHUNK_SHIFT vec4s where the scene passes the device's
// per-descriptor range (layout.h), each named by a constant index.
vec4 triVert(uint i) {
    if (TEXEL_LOADS) return texelFetch(trianglesTexel, int(i));
    if (TRI_CHUNK_SHIFT == 0u) return triVerts[i];
    uint j = i & ((1u << TRI_CHUNK_SHIFT) - 1u);
    switch (i >> TRI_CHUNK_SHIFT) {
        case 0u: return triVerts[j];
        case 1u: return triChunks[0].v[j];
        case 2u: return triChunks[1].v[j];
        default: return triChunks[2].v[j];
    }
}

// Reference k of the grid (the one reader of kBindingRefs): one array, or chunks of
// 2^REF_CHUNK_SHIFT where the array passes the device's per-descriptor range (layout.h). Each
// chunk is named by a constant index, which needs no descriptor-indexing feature.
uint gridRef(uint k) {
    if (TEXEL_LOADS) return texelFetch(refsTexel, int(k)).x;
    if (REF_CHUNK_SHIFT == 0u) return refs[k];
    uint j = k & ((1u << REF_CHUNK_SHIFT) - 1u);
    switch (k >> REF_CHUNK_SHIFT) {
        case 0u: return refs[j];
        case 1u: return refChunks[0].d[j];
        case 2u: return refChunks[1].d[j];
        case 3u: return refChunks[2].d[j];
        case 4u: return refChunks[3].d[j];
        case 5u: return refChunks[4].d[j];
        case 6u: return refChunks[5].d[j];
        default: return refChunks[6].d[j];
    }
}

// Entry i of the uniform grid's cell starts (the one reader of kBindingCellStart; cell c lists
// references [gridCellStart(c), gridCellStart(c + 1))): one array, or chunks of
// 2^CELL_CHUNK_SHIFT where it passes the device's per-descriptor range (layout.h).
uint gridCellStart(uint i) {
    if (TEXEL_LOADS) return texelFetch(cellStartTexel, int(i)).x;
    if (CELL_CHUNK_SHIFT == 0u) return cellStart[i];
    uint j = i & ((1u << CELL_CHUNK_SHIFT) - 1u);
    switch (i >> CELL_CHUNK_SHIFT) {
        case 0u: return cellStart[j];
        case 1u: return cellChunks[0].d[j];
        default: return cellChunks[1].d[j];
    }
}

// The grid's lookup data (occupancy bits or tree start nodes), loaded once per workgroup (SHARED_CACHE).
shared uint sOccupancy[SHARED_WORDS];
// Word i of the lookup data (kBindingOccupancy) and node i of the split tree, from memory.
uint lookupWord(uint i) { return TEXEL_LOADS ? texelFetch(occupancyTexel, int(i)).x : occupancy[i]; }
uvec2 treeNode(uint i) { return TEXEL_LOADS ? texelFetch(treeTexel, int(i)).xy : treeNodes[i]; }
