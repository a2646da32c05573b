//! Shipped models read; malformed ones are errors naming the fault, never panics. The
//! expectations come from the files' JSON (counts, transforms) read by hand, not from the
//! reader.

use std::path::PathBuf;

use glam::{Mat4, Vec3};
use serde_json::{Value, json};

use super::*;

use crate::test_support::model_path as asset;

fn simple_skin() -> Value {
    let text = std::fs::read_to_string(asset("SimpleSkin/SimpleSkin.gltf")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn read(v: &Value) -> Result<GltfDocument> {
    GltfDocument::from_slice(v.to_string().as_bytes(), "mutant.gltf")
}

fn problem(v: &Value) -> String {
    match read(v) {
        Ok(_) => panic!("the mutant was accepted"),
        Err(e) => {
            assert_eq!(e.file(), "mutant.gltf");
            e.to_string()
        }
    }
}

#[test]
fn simple_skin_reads_as_its_json_says() {
    let doc = GltfDocument::load(asset("SimpleSkin/SimpleSkin.gltf")).unwrap();
    // the JSON: 3 nodes, node 1 → child 2 translated (0, 1, 0); one mesh of 10 vertices and
    // 24 indices with joints and weights; a skin of joints [1, 2]; one rotation channel of
    // 12 linear keys ending at 5.5 s
    assert_eq!(doc.nodes.len(), 3);
    assert_eq!(doc.scene.as_deref(), Some(&[0, 1][..]));
    assert_eq!(
        (doc.nodes[2].parent, doc.nodes[1].children.as_slice()),
        (Some(1), &[2][..])
    );
    assert_eq!((doc.nodes[0].mesh, doc.nodes[0].skin), (Some(0), Some(0)));
    let world = doc.world_from_node();
    assert_eq!(world[2], Mat4::from_translation(Vec3::Y));
    assert_eq!(world[1], Mat4::IDENTITY);
    let p = &doc.meshes[0].primitives[0];
    assert_eq!((p.positions.len(), p.indices.len()), (10, 24));
    assert_eq!((p.joints.len(), p.weights.len()), (10, 10));
    assert!(p.normals.is_empty() && p.uvs.is_empty());
    assert_eq!(p.topology, Topology::Triangles);
    assert_eq!(p.positions[0], Vec3::new(-0.5, 0.0, 0.0));
    assert_eq!(doc.skins[0].joints, [1, 2]);
    assert_eq!(doc.skins[0].inverse_bind.len(), 2);
    let ch = &doc.animations[0].channels[0];
    assert_eq!(
        (ch.node, ch.property, ch.interpolation),
        (2, Property::Rotation, Interpolation::Linear)
    );
    assert_eq!((ch.times.len(), ch.values.len()), (12, 12));
    assert_eq!(doc.animations[0].duration, 5.5);
}

#[test]
fn every_shipped_gltf_reads_and_the_glb_equals_its_gltf() {
    for rel in [
        "AnimatedTriangle/AnimatedTriangle.gltf",
        "Box/Box.gltf",
        "BoxTextured/BoxTextured.gltf",
        "CesiumMan/CesiumMan.gltf",
        "RiggedFigure/RiggedFigure.gltf",
        "RiggedSimple/RiggedSimple.gltf",
        "SimpleSkin/SimpleSkin.gltf",
    ] {
        let doc = GltfDocument::load(asset(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(doc.scene.is_some(), "{rel}");
        for m in &doc.meshes {
            for p in &m.primitives {
                assert!(
                    p.indices.iter().all(|&i| (i as usize) < p.positions.len()),
                    "{rel}"
                );
            }
        }
        for im in &doc.images {
            assert_eq!(
                im.rgba.len(),
                im.width as usize * im.height as usize * 4,
                "{rel}"
            );
        }
    }
    let textured = GltfDocument::load(asset("BoxTextured/BoxTextured.gltf")).unwrap();
    assert_eq!(textured.images.len(), 1);
    assert_eq!(textured.materials[0].base_color_image, Some(0));
    let bare = GltfDocument::load_with(
        asset("BoxTextured/BoxTextured.gltf"),
        ReadParams { images: false },
    )
    .unwrap();
    assert!(bare.images.is_empty());
    assert_eq!(bare.meshes, textured.meshes);

    // from bytes (a browser's file picker): the embedded data: image decodes too
    let bytes = std::fs::read(asset("BoxTextured/BoxTextured.gltf")).unwrap();
    let in_memory = GltfDocument::from_slice(&bytes, "BoxTextured.gltf").unwrap();
    assert_eq!(in_memory, textured);

    let gltf = GltfDocument::load(asset("RiggedFigure/RiggedFigure.gltf")).unwrap();
    let glb = GltfDocument::load(asset("RiggedFigure/RiggedFigure.glb")).unwrap();
    assert_eq!(gltf, glb);
}

#[test]
fn an_out_of_range_position_index_is_an_error_not_a_panic() {
    // gltf-json's validation indexes accessors[POSITION] unchecked: this one would panic there
    let mut v = simple_skin();
    v["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99);
    let e = problem(&v);
    assert!(
        e.contains("POSITION names accessor 99, but the file has 7"),
        "{e}"
    );
}

#[test]
fn every_kind_of_dangling_index_is_named() {
    let cases: [(&str, Value, &str); 6] = [
        (
            "/nodes/0/mesh",
            json!(5),
            "node 0 names mesh 5, but the file has 1",
        ),
        (
            "/skins/0/joints",
            json!([1, 7]),
            "skin 0's joints names node 7",
        ),
        (
            "/animations/0/channels/0/sampler",
            json!(3),
            "sampler of the animation 3",
        ),
        (
            "/animations/0/samplers/0/output",
            json!(70),
            "names accessor 70",
        ),
        (
            "/accessors/2/bufferView",
            json!(9),
            "accessor 2 names buffer view 9",
        ),
        (
            "/bufferViews/0/buffer",
            json!(4),
            "buffer view 0 names buffer 4, but the file has 4",
        ),
    ];
    for (pointer, value, expect) in cases {
        let mut v = simple_skin();
        *v.pointer_mut(pointer).unwrap() = value;
        let e = problem(&v);
        assert!(e.contains(expect), "{pointer}: {e}");
    }
}

#[test]
fn a_node_cycle_is_a_cycle_and_two_parents_are_two_parents() {
    let mut v = simple_skin();
    v["nodes"][2]["children"] = json!([1]);
    let e = problem(&v);
    assert!(e.contains("cycle"), "{e}");

    let mut v = simple_skin();
    v["nodes"][0]["children"] = json!([2]);
    let e = problem(&v);
    assert!(e.contains("node 2 has two parents"), "{e}");
}

#[test]
fn byte_ranges_are_checked_and_named() {
    // an accessor offset far past its view (the second fuzz regression): no overflow, no panic
    let mut v = simple_skin();
    v["accessors"][1]["byteOffset"] = json!(999_999_999_998u64);
    let e = problem(&v);
    assert!(
        e.contains("accessor 1") && e.contains("reads past buffer view 1"),
        "{e}"
    );

    // one element too many for its view: the reader would return nothing
    let mut v = simple_skin();
    v["accessors"][1]["count"] = json!(11);
    let e = problem(&v);
    assert!(
        e.contains(
            "accessor 1 (11 elements of 12 bytes from byte 0) reads past buffer view 1 (120 bytes)"
        ),
        "{e}"
    );

    // a view past its buffer
    let mut v = simple_skin();
    v["bufferViews"][1]["byteLength"] = json!(1000);
    let e = problem(&v);
    assert!(
        e.contains("buffer view 1") && e.contains("reaches past buffer 0"),
        "{e}"
    );

    // a fuzz regression: count 0 made the gltf crate compute 0 − 1
    let mut v = simple_skin();
    v["accessors"][4]["count"] = json!(0);
    let e = problem(&v);
    assert!(e.contains("accessor 4 has count 0"), "{e}");

    // a stride narrower than the elements
    let mut v = simple_skin();
    v["bufferViews"][2]["byteStride"] = json!(4);
    let e = problem(&v);
    assert!(e.contains("stride 4"), "{e}");
}

#[test]
fn wrong_accessor_shapes_and_sparse_types_are_errors() {
    // the first fuzz regression: the animation's output is the index accessor
    let mut v = simple_skin();
    v["animations"][0]["samplers"][0]["output"] = json!(0);
    let e = problem(&v);
    assert!(e.contains("output accessor 0 is Scalar"), "{e}");

    // sparse indices must be unsigned integers (the gltf crate has `unreachable!` otherwise)
    let mut v = simple_skin();
    v["accessors"][1]["sparse"] = json!({
        "count": 1,
        "indices": {"bufferView": 0, "componentType": 5126},
        "values": {"bufferView": 1}
    });
    let e = problem(&v);
    assert!(e.contains("sparse indices"), "{e}");
}

#[test]
fn values_the_gltf_crate_would_unwrap_are_checked() {
    // a fuzz regression: gltf-json does not validate channel targets, gltf unwraps the path
    // a path or interpolation glTF 2.0 does not define is an extension's (the schema allows
    // any string; the Khronos validator accepts the file): the channel is skipped
    let mut v = simple_skin();
    v["animations"][0]["channels"][0]["target"]["path"] = json!("ro:tation");
    let d = read(&v).unwrap();
    assert!(d.animations[0].channels.is_empty());
    let mut v = simple_skin();
    v["animations"][0]["samplers"][0]["interpolation"] = json!("SMOOTH");
    assert!(read(&v).unwrap().animations[0].channels.is_empty());
    // another major version is not read
    let mut v = simple_skin();
    v["asset"]["version"] = json!("3.0");
    let e = problem(&v);
    assert!(e.contains("asset version \"3.0\""), "{e}");
    v["asset"]["version"] = json!("2.1");
    assert!(read(&v).is_ok());
    // a fuzz regression: a base colour of 8e38 (infinite as f32) reached the renderer
    let mut v = simple_skin();
    v["materials"] = json!([{"pbrMetallicRoughness": {"baseColorFactor": [8e38, 0, 0, 1]}}]);
    v["meshes"][0]["primitives"][0]["material"] = json!(0);
    let e = problem(&v);
    assert!(e.contains("material 0's base colour factor"), "{e}");
}

#[test]
fn not_gltf_at_all_is_a_syntax_error_and_a_missing_file_an_io_error() {
    let e = GltfDocument::from_slice(b"{ not json", "x.gltf").unwrap_err();
    assert!(matches!(e, GltfError::Syntax { .. }), "{e}");
    let e = GltfDocument::from_slice(b"glTF\x02\0\0\0\xff\xff\xff\x7f", "x.glb").unwrap_err();
    assert!(matches!(e, GltfError::Syntax { .. }), "{e}");
    let e = GltfDocument::load("/nonexistent/cgar.gltf").unwrap_err();
    assert!(
        matches!(e, GltfError::Io { .. }) && e.file().contains("cgar.gltf"),
        "{e}"
    );
}

#[test]
fn the_fuzz_regressions_are_errors_or_skip_what_is_unknown() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fuzz-regressions");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        match GltfDocument::load(&path) {
            Err(e) => assert!(!e.problem().contains("panicked"), "{name}: {e}"),
            // an unknown target path is an extension's: the file loads without that channel
            // (the Khronos validator accepts it too, tests/gltf_differential.rs)
            Ok(doc) => {
                assert!(name.contains("unknown-target-path"), "{name} loaded");
                assert!(doc.animations.iter().all(|a| a.channels.len() < 3));
            }
        }
        seen += 1;
    }
    assert!(seen >= 2);
}

/// Every pixel layout a PNG can decode to arrives as RGBA8, by hand: grey → (g, g, g, 255),
/// grey + alpha → (g, g, g, a), RGB → (r, g, b, 255), RGBA unchanged. The 3 × 1 image is a file
/// beside a copy of BoxTextured, whose texture now points at it.
#[test]
fn every_png_layout_reads_as_rgba8() {
    let dir = std::env::temp_dir().join(format!("cgar-gltf-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(asset("BoxTextured/BoxTextured.gltf")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["images"][0] = json!({"uri": "pixels.png"});
    let gltf = dir.join("box.gltf");
    std::fs::write(&gltf, v.to_string()).unwrap();
    let png = dir.join("pixels.png");
    let cases: [(image::DynamicImage, [u8; 12]); 4] = [
        (
            image::DynamicImage::ImageLuma8(
                image::GrayImage::from_raw(3, 1, vec![10, 200, 7]).unwrap(),
            ),
            [10, 10, 10, 255, 200, 200, 200, 255, 7, 7, 7, 255],
        ),
        (
            image::DynamicImage::ImageLumaA8(
                image::GrayAlphaImage::from_raw(3, 1, vec![10, 20, 200, 30, 7, 40]).unwrap(),
            ),
            [10, 10, 10, 20, 200, 200, 200, 30, 7, 7, 7, 40],
        ),
        (
            image::DynamicImage::ImageRgb8(
                image::RgbImage::from_raw(3, 1, vec![1, 2, 3, 4, 5, 6, 7, 8, 9]).unwrap(),
            ),
            [1, 2, 3, 255, 4, 5, 6, 255, 7, 8, 9, 255],
        ),
        (
            image::DynamicImage::ImageRgba8(
                image::RgbaImage::from_raw(3, 1, (1..=12).collect()).unwrap(),
            ),
            [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12],
        ),
    ];
    for (img, want) in cases {
        img.save(&png).unwrap();
        let doc = GltfDocument::load(&gltf).unwrap();
        assert_eq!(doc.images.len(), 1);
        let got = &doc.images[0];
        assert_eq!((got.width, got.height), (3, 1));
        assert_eq!(got.rgba, want, "{:?}", img.color());
        // without image decoding the document has none
        let bare = GltfDocument::load_with(&gltf, ReadParams { images: false }).unwrap();
        assert!(bare.images.is_empty());
    }
    // bytes in memory have no folder: an image file beside them cannot be found, an
    // embedded (data: URI) one is decoded
    let e = GltfDocument::from_slice(v.to_string().as_bytes(), "box.gltf").unwrap_err();
    assert!(matches!(e, GltfError::Unsupported { .. }), "{e}");
    let embedded = GltfDocument::from_slice(text.as_bytes(), "BoxTextured.gltf").unwrap();
    assert_eq!(
        (embedded.images[0].width, embedded.images[0].height),
        (256, 256)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A glTF file of one node drawing mesh 0, whose primitive's POSITION is accessor 0, with
/// one buffer `bin` of `len` bytes beside it; `rest` adds the views, accessors and anything
/// else (its keys are merged in).
fn one_node_file(bin: &str, len: usize, rest: Value) -> Value {
    let mut v = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"uri": bin, "byteLength": len}]
    });
    if let (Some(o), Value::Object(extra)) = (v.as_object_mut(), rest) {
        o.extend(extra);
    }
    v
}

/// A hand-made file with a sparse accessor: three positions, of which the sparse part
/// replaces the first with (7, 8, 9) (or all three). Reading it gives the replaced values; a
/// sparse count above the accessor's, or sparse values past their view, are errors that say
/// so.
#[test]
fn sparse_accessors_replace_their_elements_and_are_bounded() {
    let dir = std::env::temp_dir().join(format!("cgar-gltf-sparse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut bin = Vec::new();
    for x in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&x.to_le_bytes());
    }
    bin.extend_from_slice(&[0, 1, 2, 0]); // sparse indices (u8) 0, 1, 2 (increasing), padded
    for x in [7.0f32, 8.0, 9.0, 4.0, 5.0, 6.0, 1.0, 2.0, 3.0] {
        bin.extend_from_slice(&x.to_le_bytes());
    }
    std::fs::write(dir.join("data.bin"), &bin).unwrap();
    let file = |sparse_count: usize, values_length: usize| {
        let v = one_node_file(
            "data.bin",
            76,
            json!({"bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": 36},
                {"buffer": 0, "byteOffset": 36, "byteLength": 4},
                {"buffer": 0, "byteOffset": 40, "byteLength": values_length}
            ],
            "accessors": [{
                "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                "min": [0, 0, 0], "max": [7, 8, 9],
                "sparse": {
                    "count": sparse_count,
                    "indices": {"bufferView": 1, "componentType": 5121},
                    "values": {"bufferView": 2}
                }
            }]}),
        );
        let path = dir.join("sparse.gltf");
        std::fs::write(&path, v.to_string()).unwrap();
        GltfDocument::load(&path)
    };
    let doc = file(1, 12).unwrap();
    let p = &doc.meshes[0].primitives[0];
    assert_eq!(
        p.positions,
        [Vec3::new(7.0, 8.0, 9.0), Vec3::X, Vec3::Y],
        "the sparse value replaces element 0"
    );
    // a sparse part may replace every element
    let all = file(3, 36).unwrap();
    assert_eq!(
        all.meshes[0].primitives[0].positions,
        [
            Vec3::new(7.0, 8.0, 9.0),
            Vec3::new(4.0, 5.0, 6.0),
            Vec3::new(1.0, 2.0, 3.0)
        ]
    );
    let e = file(4, 12).unwrap_err().to_string();
    assert!(e.contains("replaces 4 of its 3 elements sparsely"), "{e}");
    let e = file(1, 8).unwrap_err().to_string();
    assert!(e.contains("sparse indices or values read past"), "{e}");
    // an infinite value among the positions is refused, not handed on
    let mut inf = bin.clone();
    inf[40..44].copy_from_slice(&f32::INFINITY.to_le_bytes());
    std::fs::write(dir.join("data.bin"), &inf).unwrap();
    let e = file(1, 12).unwrap_err().to_string();
    assert!(e.contains("POSITION") && e.contains("non-finite"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Node transforms that are not finite, or a rotation of length zero, are errors naming the
/// node; a TRS node reads as its numbers.
#[test]
fn node_transforms_are_checked_and_read() {
    let mut v = simple_skin();
    v["nodes"][2]["translation"] = json!([1.5, -2.0, 0.25]);
    v["nodes"][2]["scale"] = json!([2.0, 2.0, 2.0]);
    let d = read(&v).unwrap();
    assert_eq!(d.nodes[2].translation, Vec3::new(1.5, -2.0, 0.25));
    assert_eq!(d.nodes[2].scale, Vec3::splat(2.0));
    let mut v = simple_skin();
    v["nodes"][1]["rotation"] = json!([0.0, 0.0, 0.0, 0.0]);
    let e = problem(&v);
    assert!(e.contains("node 1 has a non-finite transform"), "{e}");
    let mut v = simple_skin();
    v["nodes"][2]["translation"] = json!([1e39, 0.0, 0.0]);
    let e = problem(&v);
    assert!(e.contains("node 2 has a non-finite transform"), "{e}");
    let mut v = simple_skin();
    v["nodes"][2]["scale"] = json!([1.0, 4e38, 1.0]);
    assert!(problem(&v).contains("node 2"));
}

/// Enumerations the specification closes (a primitive's mode, an accessor's component type
/// and type) are refused by name when they hold something else; a mode other than triangles
/// reads as `Topology::Other`, and a skin without inverse binds gets identities, one per
/// joint.
#[test]
fn closed_enumerations_modes_and_default_inverse_binds() {
    for (path, value, what) in [
        (("meshes", 0, "primitives"), json!(9), "mode"),
        (("accessors", 1, ""), json!(5999), "component type"),
        (("accessors", 1, "type"), json!("VEC7"), "type"),
    ] {
        let mut v = simple_skin();
        let slot = match path {
            ("meshes", m, "primitives") => &mut v["meshes"][m]["primitives"][0]["mode"],
            ("accessors", a, "") => &mut v["accessors"][a]["componentType"],
            (_, a, field) => &mut v["accessors"][a][field],
        };
        *slot = value;
        let e = problem(&v);
        assert!(
            e.contains(what) && e.contains("is not a value glTF 2.0 defines"),
            "{e}"
        );
    }
    // 23 indices are not whole triangles, but are whole enough for another mode
    let mut v = simple_skin();
    let idx = v["meshes"][0]["primitives"][0]["indices"].as_u64().unwrap() as usize;
    v["accessors"][idx]["count"] = json!(23);
    let e = problem(&v);
    assert!(e.contains("23 indices do not make whole triangles"), "{e}");
    v["meshes"][0]["primitives"][0]["mode"] = json!(0); // POINTS
    assert_eq!(read(&v).unwrap().meshes[0].primitives[0].indices.len(), 23);
    let mut v = simple_skin();
    v["meshes"][0]["primitives"][0]["mode"] = json!(1); // LINES
    assert_eq!(
        read(&v).unwrap().meshes[0].primitives[0].topology,
        Topology::Other
    );
    let mut v = simple_skin();
    v["skins"][0]
        .as_object_mut()
        .unwrap()
        .remove("inverseBindMatrices");
    let d = read(&v).unwrap();
    assert_eq!(d.skins[0].inverse_bind, vec![Mat4::IDENTITY; 2]);
    // the shipped file's own inverse binds are not identities: it is the file's data that came back
    assert_ne!(
        read(&simple_skin()).unwrap().skins[0].inverse_bind,
        vec![Mat4::IDENTITY; 2]
    );
}

/// A hand-made clip: node 0's translation as a cubic spline over key times `times`, three
/// VEC3 values per key (in-tangent, value, out-tangent). Read back as written; a key time
/// that goes back or is not finite is an error, and so is a spline of one value per key.
#[test]
fn cubic_spline_channels_read_as_written_and_key_times_are_checked() {
    let dir = std::env::temp_dir().join(format!("cgar-gltf-spline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let clip = |times: [f32; 2], per_key: usize| {
        let mut bin = Vec::new();
        // one triangle for the node's mesh, so the file is a whole scene
        for x in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            bin.extend_from_slice(&x.to_le_bytes());
        }
        for t in times {
            bin.extend_from_slice(&t.to_le_bytes());
        }
        let n = 2 * per_key;
        for k in 0..n {
            for c in 0..3 {
                bin.extend_from_slice(&((10 * k + c) as f32).to_le_bytes());
            }
        }
        std::fs::write(dir.join("clip.bin"), &bin).unwrap();
        let v = one_node_file(
            "clip.bin",
            bin.len(),
            json!({"bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": 36},
                {"buffer": 0, "byteOffset": 36, "byteLength": 8},
                {"buffer": 0, "byteOffset": 44, "byteLength": 12 * n}
            ],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR",
                 "min": [0], "max": [1]},
                {"bufferView": 2, "componentType": 5126, "count": n, "type": "VEC3"}
            ],
            "animations": [{
                "samplers": [{"input": 1, "output": 2, "interpolation": "CUBICSPLINE"}],
                "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]
            }]}),
        );
        let path = dir.join("clip.gltf");
        std::fs::write(&path, v.to_string()).unwrap();
        GltfDocument::load(&path)
    };
    let d = clip([0.0, 1.5], 3).unwrap();
    let ch = &d.animations[0].channels[0];
    assert_eq!(
        (ch.node, ch.property, ch.interpolation),
        (0, Property::Translation, Interpolation::CubicSpline)
    );
    assert_eq!(ch.times, [0.0, 1.5]);
    let want: Vec<glam::Vec4> = (0..6)
        .map(|k| {
            glam::Vec4::new(
                (10 * k) as f32,
                (10 * k + 1) as f32,
                (10 * k + 2) as f32,
                0.0,
            )
        })
        .collect();
    assert_eq!(ch.values, want);
    assert_eq!(d.animations[0].duration, 1.5);
    // equal key times (a jump) are allowed; times that go back are not
    assert_eq!(
        clip([0.5, 0.5], 3).unwrap().animations[0].channels[0].times,
        [0.5, 0.5]
    );
    let e = clip([1.0, 0.5], 3).unwrap_err().to_string();
    assert!(e.contains("the key times go back"), "{e}");
    let e = clip([0.0, f32::NAN], 3).unwrap_err().to_string();
    assert!(e.contains("not finite"), "{e}");
    let e = clip([0.0, 1.0], 1).unwrap_err().to_string();
    assert!(e.contains("2 values for 2 key times (3 per key)"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// BoxTextured cut into three files as a multi-file picker would give them — the glTF, its
/// buffer (`box data.bin`, referenced percent-encoded) and its texture (referenced in a
/// folder) — reads as the embedded original does: the same meshes, materials and pixels. A
/// missing file is an error naming the reference and the files there are.
#[test]
fn a_file_set_resolves_external_buffers_and_images_like_embedded_ones() {
    let text = std::fs::read_to_string(asset("BoxTextured/BoxTextured.gltf")).unwrap();
    let original = GltfDocument::from_slice(text.as_bytes(), "BoxTextured.gltf").unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    let payload = |uri: &Value| {
        let uri = uri.as_str().unwrap();
        base64::decode(&uri[uri.find(',').unwrap() + 1..]).unwrap()
    };
    let bin = payload(&v["buffers"][0]["uri"]);
    let png = payload(&v["images"][0]["uri"]);
    assert!(png.starts_with(b"\x89PNG"));
    v["buffers"][0]["uri"] = json!("box%20data.bin");
    v["images"][0] = json!({"uri": "textures/logo.png"});
    let gltf = v.to_string().into_bytes();

    let mut files = FileSet::new();
    files.insert("box.gltf", gltf.clone());
    files.insert("box data.bin", bin);
    // the buffer is there, the image not yet
    let e = GltfDocument::from_files(&files, "box.gltf").unwrap_err();
    assert!(matches!(e, GltfError::Io { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("image 0's file textures/logo.png") && msg.contains("box.gltf, box data.bin"),
        "{msg}"
    );
    files.insert("logo.png", png);
    let split = GltfDocument::from_files(&files, "box.gltf").unwrap();
    assert_eq!(split.meshes, original.meshes);
    assert_eq!(split.materials, original.materials);
    assert_eq!(split.images, original.images);
    assert_eq!(split.images[0].width, 256);
    // without its buffer the error names the buffer; a name not in the set is refused
    let no_bin: FileSet = [("box.gltf", gltf), ("logo.png", vec![])]
        .into_iter()
        .collect();
    let e = GltfDocument::from_files(&no_bin, "box.gltf").unwrap_err();
    assert!(
        e.to_string().contains("buffer 0's file box%20data.bin"),
        "{e}"
    );
    assert!(GltfDocument::from_files(&files, "other.gltf").is_err());
    // bytes alone still refuse the external image
    let alone = GltfDocument::from_slice(files.get("box.gltf").unwrap(), "box.gltf");
    assert!(alone.is_err());
}
