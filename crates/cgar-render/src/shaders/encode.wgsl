// Shared by every shader of the crate (prepended by shaders.rs; WGSL has no includes).
//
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
