// The differential glTF corpus: mutations of three small shipped models (and of a GLB packed
// from one of them) that the Khronos glTF-Validator judges. cgar's test
// `tests/gltf_differential.rs` then demands: a file the validator accepts without errors loads;
// a file with errors is rejected, unless every error is one cgar tolerates on purpose (listed,
// with its reason, in that test).
//
//   node corpus.mjs write  ../../tests/gltf-corpus   # regenerate the files and verdicts.json
//   node corpus.mjs check  ../../tests/gltf-corpus   # re-judge the committed files (CI)
//
// Mutations are structural (JSON fields, indices, enums, lengths) and binary (index values,
// floats, GLB headers), seeded, so the corpus is the same on every run.
import fs from "node:fs";
import path from "node:path";
import validator from "gltf-validator";

const [mode, outDir] = process.argv.slice(2);
if (!["write", "check"].includes(mode) || !outDir) {
  console.error("usage: node corpus.mjs write|check OUT_DIR");
  process.exit(2);
}
const here = path.dirname(new URL(import.meta.url).pathname);
const models = path.join(here, "../../assets/models");

async function judge(bytes, name) {
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(bytes), {
      uri: name,
      maxIssues: 0,
      externalResourceFunction: () => Promise.reject(new Error("no external resources")),
    });
  } catch (e) {
    // the validator refuses to read the file at all ("could not detect glTF format")
    return ["UNREADABLE"];
  }
  const errors = report.issues.messages.filter((m) => m.severity === 0).map((m) => m.code);
  return [...new Set(errors)].sort();
}

if (mode === "check") {
  const verdicts = JSON.parse(fs.readFileSync(path.join(outDir, "verdicts.json"), "utf8"));
  let stale = 0;
  for (const v of verdicts.files) {
    const got = await judge(fs.readFileSync(path.join(outDir, v.file)), v.file);
    if (JSON.stringify(got) !== JSON.stringify(v.errors)) {
      console.log(JSON.stringify({ file: v.file, committed: v.errors, validator: got }));
      stale++;
    }
  }
  console.log(JSON.stringify({ checked: verdicts.files.length, stale, validator: validator.version() }));
  process.exit(stale ? 1 : 0);
}

// ---- write mode ----
let seed = 20261215;
const random = () => {
  // mulberry32
  seed = (seed + 0x6d2b79f5) | 0;
  let t = seed;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
};
const pick = (a) => a[Math.floor(random() * a.length)];
const clone = (x) => JSON.parse(JSON.stringify(x));

/** The embedded buffer of a model (data URI) as bytes, and a setter. */
function buffer(doc) {
  const uri = doc.buffers[0].uri;
  const bytes = Buffer.from(uri.slice(uri.indexOf(",") + 1), "base64");
  return bytes;
}
function setBuffer(doc, bytes) {
  doc.buffers[0].uri = "data:application/octet-stream;base64," + bytes.toString("base64");
  doc.buffers[0].byteLength = bytes.length;
}
/** Byte offset and element size of accessor `a`'s first element. */
function accessorLayout(doc, a) {
  const acc = doc.accessors[a];
  const view = doc.bufferViews[acc.bufferView];
  const comps = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 }[acc.type];
  const size = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 }[acc.componentType];
  const stride = view.byteStride || comps * size;
  return { start: (view.byteOffset || 0) + (acc.byteOffset || 0), stride, size, comps, acc };
}

// Each mutation edits a parsed document in place; `name` describes it for the file name.
const jsonMutations = [
  ["accessor-count-up", (d) => { const a = pick(d.accessors); a.count += 1 + Math.floor(random() * 50); }],
  ["accessor-count-zero", (d) => { pick(d.accessors).count = 0; }],
  ["accessor-offset-far", (d) => { pick(d.accessors).byteOffset = 100000; }],
  ["accessor-offset-misaligned", (d) => { const a = d.accessors.find((x) => x.componentType === 5126) || d.accessors[0]; a.byteOffset = (a.byteOffset || 0) + 1; }],
  ["view-length-short", (d) => { const v = pick(d.bufferViews); v.byteLength = Math.max(1, Math.floor(v.byteLength / 2)); }],
  ["view-length-long", (d) => { pick(d.bufferViews).byteLength += 4096; }],
  ["view-offset-far", (d) => { pick(d.bufferViews).byteOffset = 1 << 20; }],
  ["view-buffer-missing", (d) => { pick(d.bufferViews).buffer = 7; }],
  ["position-missing-accessor", (d) => { d.meshes[0].primitives[0].attributes.POSITION = 999; }],
  ["indices-missing-accessor", (d) => { d.meshes[0].primitives[0].indices = 998; }],
  ["node-mesh-missing", (d) => { const n = d.nodes.find((x) => x.mesh !== undefined) || d.nodes[0]; n.mesh = 50; }],
  ["scene-node-missing", (d) => { d.scenes[0].nodes = [77]; }],
  ["child-missing", (d) => { d.nodes[0].children = [(d.nodes[0].children || []).concat([90])].flat(); }],
  ["node-cycle", (d) => { if (d.nodes.length > 1) { d.nodes[1].children = [0]; d.nodes[0].children = [1]; } else { d.nodes[0].children = [0]; } }],
  ["component-type-invalid", (d) => { pick(d.accessors).componentType = 5130; }],
  ["position-type-vec2", (d) => { d.accessors[d.meshes[0].primitives[0].attributes.POSITION].type = "VEC2"; }],
  ["accessor-type-invalid", (d) => { pick(d.accessors).type = "VEC7"; }],
  ["accessor-count-missing", (d) => { delete pick(d.accessors).count; }],
  ["asset-version-missing", (d) => { delete d.asset.version; }],
  ["asset-version-3", (d) => { d.asset.version = "3.0"; }],
  ["mode-invalid", (d) => { d.meshes[0].primitives[0].mode = 9; }],
  ["base-colour-out-of-range", (d) => { d.materials = d.materials || [{}]; d.materials[0].pbrMetallicRoughness = { baseColorFactor: [2.0, 0.5, 0.5, 1.0] }; d.meshes[0].primitives[0].material = 0; }],
  ["material-missing", (d) => { d.meshes[0].primitives[0].material = 40; }],
  ["buffer-length-mismatch", (d) => { d.buffers[0].byteLength += 64; }],
  ["stride-too-small", (d) => { const v = d.bufferViews.find((x) => x.target === 34962) || d.bufferViews[0]; v.byteStride = 4; }],
];
// Only where the model has the part.
const animMutations = [
  ["channel-path-unknown", (d) => { d.animations[0].channels[0].target.path = "colour"; }],
  ["channel-node-missing", (d) => { d.animations[0].channels[0].target.node = 66; }],
  ["sampler-missing", (d) => { d.animations[0].channels[0].sampler = 12; }],
  ["interpolation-unknown", (d) => { d.animations[0].samplers[0].interpolation = "SMOOTH"; }],
  ["interpolation-cubic-count", (d) => { d.animations[0].samplers[0].interpolation = "CUBICSPLINE"; }],
  ["sampler-input-missing", (d) => { d.animations[0].samplers[0].input = 55; }],
];
const skinMutations = [
  ["skin-joint-missing", (d) => { d.skins[0].joints.push(44); }],
  ["skin-ibm-missing", (d) => { d.skins[0].inverseBindMatrices = 33; }],
  ["node-skin-missing", (d) => { const n = d.nodes.find((x) => x.skin !== undefined); n.skin = 9; }],
];
// Binary mutations of the embedded buffer.
const binaryMutations = [
  ["index-out-of-range", (d) => {
    const p = d.meshes[0].primitives[0];
    if (p.indices === undefined) return false;
    const l = accessorLayout(d, p.indices);
    const b = buffer(d);
    const at = l.start + l.stride * Math.floor(random() * l.acc.count);
    if (l.size === 2) b.writeUInt16LE(60000, at); else if (l.size === 4) b.writeUInt32LE(60000, at); else b.writeUInt8(250, at);
    setBuffer(d, b);
  }],
  ["position-nan", (d) => {
    const l = accessorLayout(d, d.meshes[0].primitives[0].attributes.POSITION);
    const b = buffer(d);
    b.writeFloatLE(NaN, l.start + l.stride * Math.floor(random() * l.acc.count));
    setBuffer(d, b);
  }],
  ["position-huge", (d) => {
    const l = accessorLayout(d, d.meshes[0].primitives[0].attributes.POSITION);
    const b = buffer(d);
    b.writeFloatLE(Infinity, l.start + 4);
    setBuffer(d, b);
  }],
  ["buffer-truncated", (d) => { const b = buffer(d); setBuffer(d, b.subarray(0, Math.floor(b.length / 3))); d.buffers[0].byteLength = b.length; }],
];
// Changes that keep the file valid: it must still load.
const validMutations = [
  ["names-and-extras", (d) => { d.nodes.forEach((n, i) => { n.name = `node ${i}`; n.extras = { cgar: i }; }); }],
  ["unused-node", (d) => { d.nodes.push({ name: "unused", translation: [1, 2, 3] }); }],
  ["material-valid", (d) => { d.materials = [{ pbrMetallicRoughness: { baseColorFactor: [0.2, 0.4, 0.6, 1.0] } }]; d.meshes[0].primitives[0].material = 0; }],
  ["copyright", (d) => { d.asset.copyright = "cgar test corpus"; }],
];

/** Packs a .gltf document (embedded buffer) into a GLB. */
function toGlb(doc) {
  const d = clone(doc);
  const bin = buffer(d);
  delete d.buffers[0].uri;
  d.buffers[0].byteLength = bin.length;
  let json = Buffer.from(JSON.stringify(d));
  json = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
  const binPad = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4, 0)]);
  const total = 12 + 8 + json.length + 8 + binPad.length;
  const h = Buffer.alloc(12);
  h.writeUInt32LE(0x46546c67, 0); h.writeUInt32LE(2, 4); h.writeUInt32LE(total, 8);
  const jh = Buffer.alloc(8); jh.writeUInt32LE(json.length, 0); jh.writeUInt32LE(0x4e4f534a, 4);
  const bh = Buffer.alloc(8); bh.writeUInt32LE(binPad.length, 0); bh.writeUInt32LE(0x004e4942, 4);
  return Buffer.concat([h, jh, json, bh, binPad]);
}
const glbMutations = [
  ["glb-valid", (g) => g],
  ["glb-total-length", (g) => { g.writeUInt32LE(g.readUInt32LE(8) + 8, 8); return g; }],
  ["glb-magic", (g) => { g.writeUInt32LE(0x46546c68, 0); return g; }],
  ["glb-version", (g) => { g.writeUInt32LE(3, 4); return g; }],
  ["glb-json-chunk-long", (g) => { g.writeUInt32LE(g.readUInt32LE(12) + 400, 12); return g; }],
  ["glb-json-chunk-unaligned", (g) => { g.writeUInt32LE(g.readUInt32LE(12) - 1, 12); return g; }],
  ["glb-truncated", (g) => g.subarray(0, g.length - 20)],
  ["glb-bin-chunk-long", (g) => { const j = g.readUInt32LE(12); const at = 20 + j; g.writeUInt32LE(g.readUInt32LE(at) + 64, at); return g; }],
];

fs.mkdirSync(outDir, { recursive: true });
for (const f of fs.readdirSync(outDir)) if (/\.(gltf|glb)$/.test(f)) fs.rmSync(path.join(outDir, f));
const files = [];
let n = 0;
async function emit(name, bytes) {
  const file = `${String(n++).padStart(3, "0")}-${name}`;
  fs.writeFileSync(path.join(outDir, file), bytes);
  files.push({ file, errors: await judge(bytes, file) });
}
const bases = [
  ["box", "Box/Box.gltf"],
  ["triangle", "AnimatedTriangle/AnimatedTriangle.gltf"],
  ["simpleskin", "SimpleSkin/SimpleSkin.gltf"],
];
for (const [short, rel] of bases) {
  const base = JSON.parse(fs.readFileSync(path.join(models, rel), "utf8"));
  await emit(`${short}-unchanged.gltf`, Buffer.from(JSON.stringify(base)));
  const list = [...jsonMutations, ...binaryMutations, ...validMutations];
  if (base.animations) list.push(...animMutations);
  if (base.skins) list.push(...skinMutations);
  for (const [mname, m] of list) {
    const d = clone(base);
    let ok;
    try { ok = m(d); } catch { ok = false; }
    if (ok === false) continue;
    await emit(`${short}-${mname}.gltf`, Buffer.from(JSON.stringify(d)));
  }
}
const boxDoc = JSON.parse(fs.readFileSync(path.join(models, "Box/Box.gltf"), "utf8"));
for (const [mname, m] of glbMutations) {
  await emit(`box-${mname}.glb`, m(toGlb(boxDoc)));
}
fs.writeFileSync(
  path.join(outDir, "verdicts.json"),
  JSON.stringify({ validator: `gltf-validator ${validator.version()}`, files }, null, 1) + "\n",
);
console.log(JSON.stringify({ written: files.length, with_errors: files.filter((f) => f.errors.length).length }));
