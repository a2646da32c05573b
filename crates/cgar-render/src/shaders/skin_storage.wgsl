// The joint palette of skin.wgsl in a storage buffer: any number of joints.
struct Palette {
    // x: the skinning method (0 linear blend, 1 dual quaternions), y: the joint count
    header: vec4<u32>,
    joints: array<Joint>,
};

@group(2) @binding(0) var<storage, read> palette: Palette;
