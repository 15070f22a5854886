// The camera model of the CLI: the primary ray through the pixel centre (frame.right and
// frame.up carry tan(fov/2)·W/H and tan(fov/2)), and the gamma-encoded RGBA8 pixel.
vec3 primaryDirection(uvec2 px) {
    vec2 size = vec2(frame.image.xy);
    float sx = 2.0 * (float(px.x) + 0.5) / size.x - 1.0;
    float sy = 1.0 - 2.0 * (float(px.y) + 0.5) / size.y;
    return normalize(frame.forward.xyz + sx * frame.right.xyz + sy * frame.up.xyz);
}

uint packColor(vec3 c) {
    uvec3 q = uvec3(clamp(pow(c, vec3(1.0 / 2.2)), 0.0, 1.0) * 255.0 + 0.5);
    return q.r | (q.g << 8) | (q.b << 16) | (255u << 24);
}

vec3 missColor(uvec2 px) {
    return mix(vec3(0.02, 0.02, 0.03), vec3(0.10, 0.12, 0.16), float(px.y) / float(frame.image.y));
}
