// A texture copied 1:1 into part of a render target (cgar-render's TextureBlit): one
// triangle covers the viewport, each fragment loads the texel under it. No filtering, no
// blending: the target's pixels become the source's.

// 1 when the target is an sRGB format: the source's bytes are sRGB-encoded colours in a plain
// format, decoded here so that the target's encoding on write gives the same bytes back.
override DECODE_SRGB: u32 = 0u;

struct Placement {
    // the target pixel of the source's texel (0, 0)
    origin: vec2<i32>,
    // the source's size in texels
    size: vec2<i32>,
};

@group(0) @binding(0) var source: texture_2d<f32>;
@group(0) @binding(1) var<uniform> placement: Placement;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // (−1, −1), (3, −1), (−1, 3): one triangle over the whole viewport
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(floor(p.xy)) - placement.origin;
    if any(texel < vec2<i32>(0)) || any(texel >= placement.size) {
        discard;
    }
    let c = textureLoad(source, texel, 0);
    if DECODE_SRGB == 0u {
        return c;
    }
    let lo = c.rgb / 12.92;
    let hi = pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(hi, lo, c.rgb <= vec3<f32>(0.04045)), c.a);
}
