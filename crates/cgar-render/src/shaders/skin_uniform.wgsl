// The joint palette of skin.wgsl in a uniform buffer, for devices without storage buffers in
// the vertex stage (WebGL2): 128 joints of 96 bytes fit WebGL2's 16 KiB uniform blocks.
struct Palette {
    // x: the skinning method (0 linear blend, 1 dual quaternions), y: the joint count
    header: vec4<u32>,
    joints: array<Joint, 128>,
};

@group(2) @binding(0) var<uniform> palette: Palette;
