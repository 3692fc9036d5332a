#pragma once
// GLSL 3.30 core sources of the GPU SPBR renderer, as raw strings so the binary needs
// no files at run time. The vertex shader restates the rules of lucent/spbr/SplatRules.h
// (SplatSideFor, DrawnSide) and the CPU rasterizer's projection (SplatBlock::Project):
// the same projection to pixels, the same Eq. 2 flip and Eqs. 6-7 shading, the same splat
// side rule (k in {floor a, floor a + 1} with E[k^2] = a^2) and the same size draw
// (spbr::SplatSizeDraw, 32-bit on both). The resolve shader restates spbr::ResolveChannel.

namespace lucent::render_gpu::shaders {

inline constexpr const char* kSplatVertex = R"glsl(
#version 330 core
layout(location = 0) in uvec4 aPosition;  // quantised in the chunk box; w = 1: has a normal
layout(location = 1) in vec2 aOctNormal;  // snorm16, normalised by the attribute format
layout(location = 2) in vec4 aColour;     // unorm8
layout(location = 3) in uint aDrawKey;    // spbr::PointDrawKey of the point's global id

uniform samplerBuffer uChunks;  // 2 texels per chunk: box min, step
uniform int uChunkShift;

uniform vec3 uEye, uRight, uUp, uForward;  // offsets from the cloud origin / unit
uniform bool uOrthographic;
uniform float uFocalPx, uPxPerWorld;
uniform vec2 uCentrePx, uViewportPx;
uniform float uSideScale;   // perspective: a = uSideScale / depth; orthographic: a
uniform float uNearDepth;   // perspective: points nearer than this are dropped
uniform float uDepthMin, uDepthMax;  // depth range mapped into this subset's slab
uniform float uSlab, uSlabs;         // this subset's depth slab (later slabs nearer)
uniform int uMaxSplat;
uniform uint uSubsetKey;  // spbr::SplatSizeDraw(seed, subset).SubsetKey()

uniform bool uShade;
uniform vec3 uLight, uBackground;
uniform float uKd, uKa;

flat out vec3 vColour;
invariant gl_Position;

uint Mix32(uint x) {  // lowbias32 (Wellons)
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}

vec3 OctDecode(vec2 e) {
    e = max(e, vec2(-1.0));
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

void Drop() { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); gl_PointSize = 1.0; vColour = vec3(0.0); }

void main() {
    int chunk = gl_VertexID >> uChunkShift;
    vec3 boxMin = texelFetch(uChunks, 2 * chunk).xyz;
    vec3 step = texelFetch(uChunks, 2 * chunk + 1).xyz;
    vec3 p = boxMin + vec3(aPosition.xyz) * step;

    vec3 d = p - uEye;
    float depth = dot(d, uForward);
    float sx, sy, a;
    if (uOrthographic) {
        sx = uCentrePx.x + uPxPerWorld * dot(d, uRight);
        sy = uCentrePx.y - uPxPerWorld * dot(d, uUp);
        a = uSideScale;
    } else {
        if (depth <= uNearDepth) { Drop(); return; }
        float inv = 1.0 / depth;
        sx = uCentrePx.x + uFocalPx * dot(d, uRight) * inv;
        sy = uCentrePx.y - uFocalPx * dot(d, uUp) * inv;
        a = uSideScale * inv;
    }
    int k;
    if (a >= float(uMaxSplat)) {
        k = uMaxSplat;
    } else {
        float lo = floor(a);
        float pHigh = (a * a - lo * lo) / (2.0 * lo + 1.0);
        uint h = Mix32(uSubsetKey + aDrawKey * 0x85EBCA6Bu);  // spbr::SplatSizeDraw
        k = int(lo) + (float(h >> 8) * (1.0 / 16777216.0) < pHigh ? 1 : 0);
    }
    if (k == 0) { Drop(); return; }

    float K = 1.0;
    if (uShade) {
        if (aPosition.w == 0u) {
            K = uKa;  // no normal: stray points stay dim
        } else {
            vec3 n = OctDecode(aOctNormal);
            // Eq. 2: flip n so that n.(e - p) > 0; orthographic: n.(-d) > 0.
            float facing = dot(n, uOrthographic ? uForward : d);
            float lDotN = (facing > 0.0 ? -1.0 : 1.0) * dot(uLight, n);
            K = clamp(uKd * max(0.0, lDotN) + uKa, 0.0, 1.0);  // Eq. 7
        }
    }
    vColour = K * aColour.rgb + (1.0 - K) * uBackground;  // Eq. 6

    // Window coordinates equal the CPU's pixel coordinates, rows from the top, so the
    // framebuffer's row 0 is the image's top row and a k x k point covers the same pixels.
    float z01 = clamp((depth - uDepthMin) / (uDepthMax - uDepthMin), 0.0, 0.99999);
    float zSlab = (uSlabs - 1.0 - uSlab + z01) / uSlabs;
    gl_Position = vec4(2.0 * sx / uViewportPx.x - 1.0, 2.0 * sy / uViewportPx.y - 1.0, 2.0 * zSlab - 1.0, 1.0);
    gl_PointSize = float(k);
}
)glsl";

inline constexpr const char* kSplatFragment = R"glsl(
#version 330 core
flat in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }  // alpha counts the subsets covering
)glsl";

// A full-screen triangle that shows the accumulation: (sum + uncovered * bg) / subsets.
inline constexpr const char* kResolveVertex = R"glsl(
#version 330 core
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)glsl";

inline constexpr const char* kResolveFragment = R"glsl(
#version 330 core
uniform sampler2D uAccumulation;
uniform vec3 uBackground;
uniform float uSubsets;
uniform ivec2 uOffsetPx;  // lower-left corner of the image in the window
out vec4 fragColour;
void main() {
    if (uSubsets < 0.5) { fragColour = vec4(uBackground, 1.0); return; }
    ivec2 size = textureSize(uAccumulation, 0);
    ivec2 px = ivec2(gl_FragCoord.xy) - uOffsetPx;
    if (px.x < 0 || px.y < 0 || px.x >= size.x || px.y >= size.y) discard;
    vec4 sum = texelFetch(uAccumulation, ivec2(px.x, size.y - 1 - px.y), 0);  // image rows from the top
    fragColour = vec4((sum.rgb + (uSubsets - sum.a) * uBackground) / max(uSubsets, 1.0), 1.0);
}
)glsl";

}  // namespace lucent::render_gpu::shaders
