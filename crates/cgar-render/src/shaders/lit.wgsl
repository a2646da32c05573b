// Lit triangles: Blinn-Phong with one directional light and up to four point lights
// (cgar-render), per pixel, per vertex (Gouraud) or per face (flat).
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
    // x = number of point lights, y = shading model (0 per pixel, 1 Gouraud, 2 flat)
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

// Gouraud (the vertex stage lights the vertices) or not: a pipeline constant, one pipeline
// each, because lavapipe (Mesa 22.3) compiled a vertex shader whose control flow read a
// uniform again at every draw — 0.8 ms a draw, and memory it never gave back.
override GOURAUD: bool = false;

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
    // Gouraud: the vertex's lit colour (base colour without the texel)
    @location(3) gouraud: vec3<f32>,
};

// Blinn-Phong at world point p with unit normal n and base colour base: the directional
// light's ambient, diffuse and specular parts and each point light's (cgar_render::shading
// computes the same on the CPU). The point lights' loop runs to `bound`; lights from
// frame.point_count.x on add nothing, so the vertex stage can loop to a constant.
fn light_at(n: vec3<f32>, p: vec3<f32>, base: vec3<f32>, bound: u32) -> vec3<f32> {
    let l = normalize(-frame.light_direction.xyz);
    let v = normalize(frame.eye_in_world.xyz - p);
    let h = normalize(l + v);
    let diffuse = max(dot(n, l), 0.0);
    let spec = select(0.0, pow(max(dot(n, h), 0.0), object.specular.y), diffuse > 0.0);
    let ambient = frame.light_color.a;
    var rgb = base * (ambient + (1.0 - ambient) * diffuse) * frame.light_color.rgb
        + object.specular.x * spec * frame.light_color.rgb;
    for (var i = 0u; i < bound; i = i + 1u) {
        let on = select(0.0, 1.0, i < frame.point_count.x);
        let d = frame.point_position[i].xyz - p;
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
        rgb = rgb + (base * ndl + object.specular.x * sp) * frame.point_color[i].rgb * (att * on);
    }
    return rgb;
}

// A vertex in object space to clip space and world space (shared with skin.wgsl's entry).
fn lit_vertex(position: vec3<f32>, normal: vec3<f32>, uv: vec2<f32>) -> VertexOut {
    var out: VertexOut;
    let world = object.world_from_object * vec4<f32>(position, 1.0);
    out.clip = frame.clip_from_world * world;
    out.world_position = world.xyz;
    out.world_normal = (object.normal_from_object * vec4<f32>(normal, 0.0)).xyz;
    out.uv = uv;
    out.gouraud = vec3<f32>(0.0);
    if GOURAUD {
        let n = normalize(out.world_normal);
        out.gouraud = light_at(n, out.world_position, object.base_color.rgb, 4u);
    }
    return out;
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    return lit_vertex(v.position, v.normal, v.uv);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let texel = textureSample(base_texture, base_sampler, in.uv);
    let smooth_n = normalize(in.world_normal);
    // flat: the triangle's own normal from the screen-space derivatives of the position,
    // turned to the side the vertex normals face (derivatives before any branch)
    var face_n = normalize(cross(dpdx(in.world_position), dpdy(in.world_position)));
    face_n = select(face_n, -face_n, dot(face_n, smooth_n) < 0.0);
    let model = frame.point_count.y;
    var rgb: vec3<f32>;
    if model == 1u {
        rgb = in.gouraud * texel.rgb;
    } else {
        let n = select(smooth_n, face_n, model == 2u);
        let base = object.base_color.rgb * texel.rgb;
        rgb = light_at(n, in.world_position, base, min(frame.point_count.x, 4u));
    }
    return encode_output(vec4<f32>(rgb, object.base_color.a * texel.a));
}
