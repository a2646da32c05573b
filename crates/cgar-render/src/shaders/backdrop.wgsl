// A camera image behind the scene (augmented reality): one triangle over the whole target,
// the image stretched to it, written before the meshes with no depth — cgar-render.

@group(0) @binding(0) var image: texture_2d<f32>;
@group(0) @binding(1) var image_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

// vertices 0, 1, 2 at clip (−1, −1), (3, −1), (−1, 3): the triangle holds the whole square
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VertexOut {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    var out: VertexOut;
    out.clip = vec4<f32>(p, 0.0, 1.0);
    // the image's row 0 at the top of the target
    out.uv = vec2<f32>(0.5 * p.x + 0.5, 0.5 - 0.5 * p.y);
    return out;
}

// The image holds sRGB-encoded bytes (a camera's); the pass wants linear light.
fn decode_srgb(e: vec3<f32>) -> vec3<f32> {
    let lo = e / 12.92;
    let hi = pow((e + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, e <= vec3<f32>(0.04045));
}

// a grey image (R8): its one channel is the grey of all three
@fragment
fn fs_grey(in: VertexOut) -> @location(0) vec4<f32> {
    let g = textureSample(image, image_sampler, in.uv).r;
    return encode_output(vec4<f32>(decode_srgb(vec3<f32>(g)), 1.0));
}

@fragment
fn fs_rgba(in: VertexOut) -> @location(0) vec4<f32> {
    let c = textureSample(image, image_sampler, in.uv).rgb;
    return encode_output(vec4<f32>(decode_srgb(c), 1.0));
}
