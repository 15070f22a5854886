// traceScene: the walk of the grid this pipeline was built for (GRID_KIND, a specialization
// constant), so each pipeline variant holds one walk.
#include "dda_uniform.glsl"
#include "dda_adaptive.glsl"

bool traceScene(vec3 o, vec3 d, float tMin, float tMax, bool anyHit, uint skipPrim,
                inout float hitT, inout uint hitPrim, inout vec2 hitBary, inout TraceStats st) {
    if (GRID_KIND == kGridAdaptive) return traceAdaptive(o, d, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
    return traceUniform(o, d, tMin, tMax, anyHit, skipPrim, hitT, hitPrim, hitBary, st);
}
