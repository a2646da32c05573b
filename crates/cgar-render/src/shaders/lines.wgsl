// Unlit coloured lines (bones, springs, normals, axes, frusta) — cgar-render.

struct Frame {
    clip_from_world: mat4x4<f32>,
    eye_in_world: vec4<f32>,
    light_direction: vec4<f32>,
    light_color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = frame.clip_from_world * vec4<f32>(v.position, 1.0);
    out.color = v.color;
    return out;
}

// 1 when the target is a plain 8-bit format (WebGL2 has no sRGB views): the shader then
// encodes sRGB itself, as an sRGB target would on write. Set by the renderer per format.
override ENCODE_SRGB: u32 = 0u;

fn encode_output(c: vec4<f32>) -> vec4<f32> {
    if ENCODE_SRGB == 0u {
        return c;
    }
    let x = clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    let lo = x * 12.92;
    let hi = 1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055;
    return vec4<f32>(select(hi, lo, x <= vec3<f32>(0.0031308)), c.a);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return encode_output(in.color);
}
