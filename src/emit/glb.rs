//! glTF 2.0 binary (.glb): the JSON document built with gltf-json, packed with its buffer in
//! the GLB container (a 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded
//! with zeros).
//!
//! A scene holds one root node named after the segment or body, with a child node per
//! segment copy (names from the spec; a segment has one), each with its own mesh of flat-shaded
//! triangles: positions in metres (glTF's unit) with exact accessor min/max, unit face
//! normals, u32 indices. Each copy's SMA anchors are empty child nodes of the copy's node,
//! named `COPY/ANCHOR` (`hitch_segment_2/sma[-x]`), their translation the anchor's position
//! (the copy's node has no transform: its vertices are in the solid's frame). A body's material is named after the body. With `debug_voids` the
//! voids come along as translucent nodes of their own (`NAME voids`). Output is deterministic.

use std::collections::BTreeMap;
use std::collections::HashMap;

use gltf_json as json;
use json::validation::{Checked::Valid, USize64};

use crate::geometry::{Mesh, Solid};

/// The silicone's colour: a pale, warm translucent-silicone look, fully opaque.
const SILICONE: [f32; 4] = [0.93, 0.62, 0.45, 1.0];
/// The voids' colour, translucent.
const VOID: [f32; 4] = [0.25, 0.55, 1.0, 0.35];

/// One node's triangles, flat-shaded: vertices split so each carries its face's normal.
struct Flat {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    indices: Vec<u32>,
}

fn flat(mesh: &Mesh) -> Flat {
    let mut out = Flat { positions: Vec::new(), normals: Vec::new(), indices: Vec::new() };
    let mut seen: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let n = mesh.normal(t).map(|c| c as f32);
        // Re-normalize in f32 so the validator's unit-length check holds exactly enough.
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if len > 0.0 { n.map(|c| c / len) } else { n };
        for &v in tri {
            let key = (v, n.map(f32::to_bits));
            let index = *seen.entry(key).or_insert_with(|| {
                out.positions.push(mesh.vertices[v as usize].map(|c| c as f32));
                out.normals.push(n);
                (out.positions.len() - 1) as u32
            });
            out.indices.push(index);
        }
    }
    out
}

/// The binary buffer and the JSON objects that describe it.
struct Builder {
    root: json::Root,
    bin: Vec<u8>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], target: json::buffer::Target) -> json::Index<json::buffer::View> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: Some(Valid(target)),
            extensions: None,
            extras: Default::default(),
        })
    }

    fn vec3(&mut self, data: &[[f32; 3]], bounds: bool) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = data.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        let view = self.view(&bytes, json::buffer::Target::ArrayBuffer);
        let (min, max) = if bounds {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for p in data {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            // Exactly the f32 values, written as f64 so nothing rounds on the way.
            let value = |v: [f32; 3]| json::Value::from(v.iter().map(|&c| f64::from(c)).collect::<Vec<f64>>());
            (Some(value(lo)), Some(value(hi)))
        } else {
            (None, None)
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(data.len()),
            component_type: Valid(json::accessor::GenericComponentType(json::accessor::ComponentType::F32)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Vec3),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn indices(&mut self, data: &[u32]) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = data.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, json::buffer::Target::ElementArrayBuffer);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(data.len()),
            component_type: Valid(json::accessor::GenericComponentType(json::accessor::ComponentType::U32)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn material(&mut self, name: String, color: [f32; 4]) -> json::Index<json::Material> {
        let translucent = color[3] < 1.0;
        self.root.push(json::Material {
            name: Some(name),
            alpha_mode: Valid(if translucent {
                json::material::AlphaMode::Blend
            } else {
                json::material::AlphaMode::Opaque
            }),
            double_sided: translucent,
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(color),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.6),
                ..Default::default()
            },
            ..Default::default()
        })
    }

    fn new() -> Builder {
        let mut b = Builder { root: json::Root::default(), bin: Vec::new() };
        b.root.asset.generator = Some(format!("softbot {}", env!("CARGO_PKG_VERSION")));
        b
    }

    /// The GLB: a scene `name` of one root node `name` over `children`, and the buffer.
    fn finish(mut self, name: &str, children: Vec<json::Index<json::Node>>) -> Vec<u8> {
        let root_node =
            self.root.push(json::Node { name: Some(name.to_string()), children: Some(children), ..Default::default() });
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_string()),
            nodes: vec![root_node],
        });
        self.root.scene = Some(scene);
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        let text = json::serialize::to_string(&self.root).expect("the glTF document serializes");
        container(text.into_bytes(), self.bin)
    }

    /// A node named `name` with the triangles of `mesh`, or `None` for no triangles.
    fn node(
        &mut self,
        name: String,
        mesh: &Mesh,
        material: json::Index<json::Material>,
    ) -> Option<json::Index<json::Node>> {
        if mesh.is_empty() {
            return None;
        }
        let f = flat(mesh);
        let positions = self.vec3(&f.positions, true);
        let normals = self.vec3(&f.normals, false);
        let indices = self.indices(&f.indices);
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), positions);
        attributes.insert(Valid(json::mesh::Semantic::Normals), normals);
        let mesh = self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(indices),
                material: Some(material),
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        Some(self.root.push(json::Node { mesh: Some(mesh), name: Some(name), ..Default::default() }))
    }
}

/// The .glb of a checked solid: a node per segment copy; with `debug_voids`, the voids too.
pub fn glb(solid: &Solid, debug_voids: bool) -> Vec<u8> {
    let mut b = Builder::new();
    let material = b.material(solid.name.clone(), SILICONE);
    let mut children = Vec::new();
    for (c, name) in solid.copies.iter().enumerate() {
        let part = solid.mesh.subset(|t| solid.copy_of_triangle[t] as usize == c);
        let Some(node) = b.node(name.clone(), &part, material) else {
            continue;
        };
        let anchors: Vec<json::Index<json::Node>> = solid
            .anchors
            .iter()
            .filter(|a| a.0 as usize == c)
            .map(|(_, anchor, p)| {
                b.root.push(json::Node {
                    name: Some(format!("{name}/{anchor}")),
                    translation: Some(p.map(|v| v as f32)),
                    ..Default::default()
                })
            })
            .collect();
        if !anchors.is_empty() {
            b.root.nodes[node.value()].children = Some(anchors);
        }
        children.push(node);
    }
    if debug_voids && !solid.voids.is_empty() {
        let voids = b.material(format!("{} voids", solid.name), VOID);
        for (c, name) in solid.copies.iter().enumerate() {
            let part = solid.voids.subset(|t| solid.copy_of_void_triangle[t] as usize == c);
            children.extend(b.node(format!("{name} voids"), &part, voids));
        }
    }
    b.finish(&solid.name, children)
}

/// The GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded).
fn container(mut json_chunk: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    while json_chunk.len() % 4 != 0 {
        json_chunk.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + json_chunk.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_chunk.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json_chunk);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

/// A .glb of named meshes under one root node `name`, each with its own colour (a
/// translucent colour is blended, double-sided): a mold part laid flat, or a mold assembled.
pub fn meshes(name: &str, parts: &[(String, &Mesh, [f32; 4])]) -> Vec<u8> {
    let mut b = Builder::new();
    let mut children = Vec::new();
    for (part, mesh, color) in parts {
        let material = b.material(part.clone(), *color);
        children.extend(b.node(part.clone(), mesh, material));
    }
    b.finish(name, children)
}
