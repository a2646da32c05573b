// Camera-facing billboards with per-particle colour and size (fire, particles) — cgar-render.
// Each instance is one particle, drawn as one triangle around its disc (the equilateral one
// whose incircle is the disc): lavapipe rasterises a sprite of a few pixels in whole 4×4
// blocks, so a quad's two triangles shaded the same blocks twice (20 000 sprites in the app's
// fire: 72 → 61 ms a frame). The corners are expanded in clip space by the projection's
// scale, so `size` is a world-space diameter at the particle's depth; uv is the same affine
// function of the pixel as with a quad, so every pixel inside the disc gets the same colour.

struct Frame {
    clip_from_world: mat4x4<f32>,
    eye_in_world: vec4<f32>,
    light_direction: vec4<f32>,
    light_color: vec4<f32>,
};

struct Points {
    // x = clip_from_camera[0][0], y = clip_from_camera[1][1]
    projection_scale: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> points: Points;

struct Instance {
    @location(0) center: vec3<f32>,
    @location(1) size: f32,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32, p: Instance) -> VertexOut {
    var corners = array<vec2<f32>, 3>(
        vec2<f32>(-1.7320508, -1.0), vec2<f32>(1.7320508, -1.0), vec2<f32>(0.0, 2.0),
    );
    let corner = corners[index];
    var out: VertexOut;
    var clip = frame.clip_from_world * vec4<f32>(p.center, 1.0);
    // clip.w is the view depth: offsetting x, y by scale·r keeps r a world-space radius
    clip.x = clip.x + corner.x * 0.5 * p.size * points.projection_scale.x;
    clip.y = clip.y + corner.y * 0.5 * p.size * points.projection_scale.y;
    out.clip = clip;
    out.uv = corner;
    out.color = p.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    // a soft round sprite: full inside, fading to zero at the rim
    let r = length(in.uv);
    if r > 1.0 {
        discard;
    }
    let falloff = 1.0 - smoothstep(0.5, 1.0, r);
    return encode_output(vec4<f32>(in.color.rgb, in.color.a * falloff));
}

// For premultiplied colours (PointBlend::Premultiplied): the falloff scales rgb and alpha alike.
@fragment
fn fs_premultiplied(in: VertexOut) -> @location(0) vec4<f32> {
    let r = length(in.uv);
    if r > 1.0 {
        discard;
    }
    let falloff = 1.0 - smoothstep(0.5, 1.0, r);
    return encode_output(in.color * falloff);
}
