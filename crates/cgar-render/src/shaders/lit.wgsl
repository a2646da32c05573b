// Lit triangles: per-pixel Blinn-Phong with one directional light and up to four point
// lights (cgar-render).
// Conventions: column vectors, clip_from_world = projection · view (cgar-math's GPU pipeline,
// WebGPU depth 0..1).

struct Frame {
    clip_from_world: mat4x4<f32>,
    eye_in_world: vec4<f32>,
    // direction the light travels, world space (w unused)
    light_direction: vec4<f32>,
    // rgb colour, a = ambient factor
    light_color: vec4<f32>,
    // point lights: xyz position, w range
    point_position: array<vec4<f32>, 4>,
    // rgb colour × intensity
    point_color: array<vec4<f32>, 4>,
    // x = number of point lights
    point_count: vec4<u32>,
};

struct Object {
    world_from_object: mat4x4<f32>,
    // inverse transpose of world_from_object's linear part (in a mat4 for alignment)
    normal_from_object: mat4x4<f32>,
    base_color: vec4<f32>,
    // x = specular strength, y = shininess exponent
    specular: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> object: Object;
// base-colour texture (a 1×1 white one when the material has none) and its filter
@group(1) @binding(1) var base_texture: texture_2d<f32>;
@group(1) @binding(2) var base_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = object.world_from_object * vec4<f32>(v.position, 1.0);
    out.clip = frame.clip_from_world * world;
    out.world_position = world.xyz;
    out.world_normal = (object.normal_from_object * vec4<f32>(v.normal, 0.0)).xyz;
    out.uv = v.uv;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.world_normal);
    let l = normalize(-frame.light_direction.xyz);
    let v = normalize(frame.eye_in_world.xyz - in.world_position);
    let h = normalize(l + v);
    let diffuse = max(dot(n, l), 0.0);
    let spec = select(0.0, pow(max(dot(n, h), 0.0), object.specular.y), diffuse > 0.0);
    let texel = textureSample(base_texture, base_sampler, in.uv);
    let base = object.base_color.rgb * texel.rgb;
    let ambient = frame.light_color.a;
    var rgb = base * (ambient + (1.0 - ambient) * diffuse) * frame.light_color.rgb
        + object.specular.x * spec * frame.light_color.rgb;
    for (var i = 0u; i < min(frame.point_count.x, 4u); i = i + 1u) {
        let d = frame.point_position[i].xyz - in.world_position;
        let dist2 = max(dot(d, d), 1e-4);
        let lp = d * inverseSqrt(dist2);
        let range = frame.point_position[i].w;
        // inverse square, windowed smoothly to zero at the range
        let x = dist2 / (range * range);
        let window = clamp(1.0 - x * x, 0.0, 1.0);
        let att = window * window / dist2;
        let ndl = max(dot(n, lp), 0.0);
        let hp = normalize(lp + v);
        let sp = select(0.0, pow(max(dot(n, hp), 0.0), object.specular.y), ndl > 0.0);
        rgb = rgb + (base * ndl + object.specular.x * sp) * frame.point_color[i].rgb * att;
    }
    return encode_output(vec4<f32>(rgb, object.base_color.a * texel.a));
}
