// Skinning in the vertex shader (cgar-render's skinned meshes): each vertex follows up to four
// joints, blended linearly (Skript 6.2.3: v' = Σ ωᵢ Mᵢ v) or as dual quaternions (Kavan et
// al. 2007), the same rules as cgar-sim's skin_lbs / skin_normals_lbs / skin_dqs on the CPU.
// Appended to lit.wgsl, followed by the palette's binding (skin_storage.wgsl or
// skin_uniform.wgsl: a storage buffer, or a uniform array within WebGL2's limits).

struct Joint {
    // jointMatrix = global(joint) · inverse bind matrix (linear blend skinning)
    matrix: mat4x4<f32>,
    // the same motion as a unit dual quaternion real + ε dual, xyzw (dual quaternion skinning)
    real: vec4<f32>,
    dual: vec4<f32>,
};

struct SkinIn {
    @location(3) joints: vec4<u32>,
    @location(4) weights: vec4<f32>,
};

struct Skinned {
    position: vec3<f32>,
    normal: vec3<f32>,
};

// quaternion q = (xyz, w) applied to v: v + 2 q.xyz × (q.xyz × v + w v)
fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    return v + 2.0 * cross(q.xyz, cross(q.xyz, v) + q.w * v);
}

fn skin_linear(p: vec3<f32>, n: vec3<f32>, j: vec4<u32>, w: vec4<f32>) -> Skinned {
    // the blend of the four matrices, then one transform (equal to Σ ωᵢ (Mᵢ p) up to rounding)
    let m = palette.joints[j.x].matrix * w.x + palette.joints[j.y].matrix * w.y
        + palette.joints[j.z].matrix * w.z + palette.joints[j.w].matrix * w.w;
    var out: Skinned;
    out.position = (m * vec4<f32>(p, 1.0)).xyz;
    // the normal by the blended linear part's cofactor matrix (det · M⁻ᵀ), as on the CPU
    let a = m[0].xyz;
    let b = m[1].xyz;
    let c = m[2].xyz;
    out.normal = mat3x3<f32>(cross(b, c), cross(c, a), cross(a, b)) * n;
    return out;
}

fn skin_dual_quaternion(p: vec3<f32>, n: vec3<f32>, j: vec4<u32>, w: vec4<f32>) -> Skinned {
    // antipodal quaternions are the same rotation: each joint's sign is aligned with the first
    let q0 = palette.joints[j.x].real;
    var real = vec4<f32>(0.0);
    var dual = vec4<f32>(0.0);
    for (var k = 0u; k < 4u; k = k + 1u) {
        let joint = palette.joints[j[k]];
        let s = select(1.0, -1.0, dot(q0, joint.real) < 0.0) * w[k];
        real = real + joint.real * s;
        dual = dual + joint.dual * s;
    }
    let len = length(real);
    real = real / len;
    dual = dual / len;
    // translation t = 2 · dual · conj(real), its vector part
    let t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
    var out: Skinned;
    out.position = rotate(real, p) + t;
    out.normal = rotate(real, n);
    return out;
}

// header.x: 0 linear blend, 1 dual quaternions
fn skin_vertex(p: vec3<f32>, n: vec3<f32>, j: vec4<u32>, w: vec4<f32>) -> Skinned {
    if palette.header.x == 1u {
        return skin_dual_quaternion(p, n, j, w);
    }
    return skin_linear(p, n, j, w);
}

@vertex
fn vs_skinned(v: VertexIn, s: SkinIn) -> VertexOut {
    let skinned = skin_vertex(v.position, v.normal, s.joints, s.weights);
    return lit_vertex(skinned.position, skinned.normal, v.uv);
}

// Read-back of what vs_skinned computes (tests, debugging): vertex i becomes the point at
// pixel (i mod width, i div width) of two float targets holding its skinned position and
// normal in object space.
struct Captured {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) position: vec3<f32>,
    @location(1) @interpolate(flat) normal: vec3<f32>,
};

struct CaptureTargets {
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
};

// x = the capture target's width in pixels, y = its height
@group(1) @binding(3) var<uniform> capture_size: vec4<u32>;

@vertex
fn vs_capture(@builtin(vertex_index) i: u32, v: VertexIn, s: SkinIn) -> Captured {
    let skinned = skin_vertex(v.position, v.normal, s.joints, s.weights);
    let size = vec2<f32>(capture_size.xy);
    let pixel = vec2<f32>(f32(i % capture_size.x), f32(i / capture_size.x)) + 0.5;
    var out: Captured;
    out.clip = vec4<f32>(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y, 0.0, 1.0);
    out.position = skinned.position;
    out.normal = skinned.normal;
    return out;
}

@fragment
fn fs_capture(c: Captured) -> CaptureTargets {
    var out: CaptureTargets;
    out.position = vec4<f32>(c.position, 1.0);
    out.normal = vec4<f32>(c.normal, 0.0);
    return out;
}
