//! A timeline as an MCAP file (<https://mcap.dev>) with Foxglove's
//! well-known schemas, JSON-encoded, so that a run opens in Foxglove and
//! beside ROS 2 bags:
//!
//! | topic | schema | when |
//! |---|---|---|
//! | `/map` | `foxglove.Grid` | once: the static obstacles rasterized at the world's cell, 0 free / 100 blocked |
//! | `/world` | `foxglove.SceneUpdate` | once: static obstacles and the goal |
//! | `/movers` | `foxglove.SceneUpdate` | every frame: the moving obstacles |
//! | `/robot/pose` | `foxglove.PoseInFrame` | every frame |
//! | `/tf` | `foxglove.FrameTransform` | every frame: `world` → `base_link` |
//! | `/robot/plan` | `foxglove.PosesInFrame` | every plan |
//! | `/events` | `foxglove.Log` | every event (replan, stop, collision, goal) |
//!
//! Every pose lies in frame `world` (metres, the world's lower-left corner
//! at the origin, z up). Timelines hold no scans, so there is no
//! `LaserScan` channel.

use super::timeline::{EventKind, Frame, Timeline};
use crate::scenario::{PlacedShape, Shape};
use crate::{Error, Result};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::io::Cursor;

/// The frame every pose is given in.
pub const WORLD_FRAME: &str = "world";

fn err(e: impl std::fmt::Display) -> Error {
    Error::invalid("mcap", e.to_string())
}

/// The timeline as the bytes of an MCAP file.
pub fn to_mcap(t: &Timeline) -> Result<Vec<u8>> {
    let mut w = mcap::Writer::with_options(
        Cursor::new(Vec::new()),
        mcap::WriteOptions::new()
            .profile("")
            .library(concat!("gundamq ", env!("CARGO_PKG_VERSION"))),
    )
    .map_err(err)?;
    let channel = |w: &mut mcap::Writer<_>, topic: &str, schema: &str| -> Result<u16> {
        let id = w
            .add_schema(schema, "jsonschema", schema_of(schema).to_string().as_bytes())
            .map_err(err)?;
        w.add_channel(id, topic, "json", &BTreeMap::new()).map_err(err)
    };
    let map = channel(&mut w, "/map", "foxglove.Grid")?;
    let world = channel(&mut w, "/world", "foxglove.SceneUpdate")?;
    let movers = channel(&mut w, "/movers", "foxglove.SceneUpdate")?;
    let pose = channel(&mut w, "/robot/pose", "foxglove.PoseInFrame")?;
    let tf = channel(&mut w, "/tf", "foxglove.FrameTransform")?;
    let plan = channel(&mut w, "/robot/plan", "foxglove.PosesInFrame")?;
    let events = channel(&mut w, "/events", "foxglove.Log")?;
    let mut sequence = 0u32;
    let mut put = |w: &mut mcap::Writer<_>, channel_id: u16, t: f64, msg: Value| -> Result<()> {
        sequence += 1;
        let ns = (t.max(0.0) * 1e9).round() as u64;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence,
            log_time: ns,
            publish_time: ns,
        };
        w.write_to_known_channel(&header, msg.to_string().as_bytes())
            .map_err(err)
    };
    put(&mut w, map, 0.0, grid(t))?;
    put(&mut w, world, 0.0, world_scene(t))?;
    for f in &t.frames {
        let at = f64::from(f.t);
        put(&mut w, movers, at, movers_scene(t, f))?;
        put(
            &mut w,
            pose,
            at,
            json!({"timestamp": stamp(at), "frame_id": WORLD_FRAME, "pose": pose_of(f.pose)}),
        )?;
        let p = pose_of(f.pose);
        put(
            &mut w,
            tf,
            at,
            json!({"timestamp": stamp(at), "parent_frame_id": WORLD_FRAME, "child_frame_id": "base_link",
                   "translation": p["position"], "rotation": p["orientation"]}),
        )?;
    }
    for p in &t.plans {
        let at = f64::from(p.t);
        let poses: Vec<Value> = p.points.iter().map(|q| pose_of([q[0], q[1], 0.0])).collect();
        put(
            &mut w,
            plan,
            at,
            json!({"timestamp": stamp(at), "frame_id": WORLD_FRAME, "poses": poses}),
        )?;
    }
    for e in &t.events {
        let at = f64::from(e.t);
        let (level, message) = match &e.kind {
            EventKind::Replan { found: true } => (2, "replan".to_string()),
            EventKind::Replan { found: false } => (3, "replan: no path".to_string()),
            EventKind::EmergencyStop => (3, "emergency stop".to_string()),
            EventKind::Collision { at: p, with } => (4, format!("collision with {with} at ({:.2}, {:.2})", p[0], p[1])),
            EventKind::Goal => (2, "goal reached".to_string()),
        };
        let log = json!({"timestamp": stamp(at), "level": level, "message": message, "name": "gundamq",
                         "file": "", "line": 0});
        put(&mut w, events, at, log)?;
    }
    w.finish().map_err(err)?;
    Ok(w.into_inner().into_inner())
}

/// A time as Foxglove's JSON `Time`.
fn stamp(t: f64) -> Value {
    let ns = (t.max(0.0) * 1e9).round() as u64;
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

/// `[x, y, θ]` as a `Pose` in the plane (a rotation about z).
fn pose_of(p: [f32; 3]) -> Value {
    let [x, y, th] = p.map(f64::from);
    let (s, c) = (0.5 * th).sin_cos();
    json!({"position": {"x": x, "y": y, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": s, "w": c}})
}

/// The static obstacles on the world's cells, row by row from the origin.
fn grid(t: &Timeline) -> Value {
    use base64::Engine as _;
    let h = &t.header;
    let cols = (h.size[0] / h.resolution).ceil().max(1.0) as usize;
    let rows = (h.size[1] / h.resolution).ceil().max(1.0) as usize;
    let mut data = vec![0u8; cols * rows];
    for r in 0..rows {
        for c in 0..cols {
            let p = [(c as f64 + 0.5) * h.resolution, (r as f64 + 0.5) * h.resolution];
            if h.statics.iter().any(|s| s.contains(p)) {
                data[r * cols + c] = 100;
            }
        }
    }
    json!({
        "timestamp": stamp(0.0), "frame_id": WORLD_FRAME, "pose": pose_of([0.0; 3]),
        "column_count": cols, "cell_size": {"x": h.resolution, "y": h.resolution},
        "row_stride": cols, "cell_stride": 1,
        "fields": [{"name": "occupancy", "offset": 0, "type": 1}],
        "data": base64::engine::general_purpose::STANDARD.encode(&data),
    })
}

const STATIC_COLOUR: [f64; 4] = [0.27, 0.27, 0.27, 1.0];
const MOVER_COLOUR: [f64; 4] = [1.0, 0.5, 0.05, 0.8];

fn colour(c: [f64; 4]) -> Value {
    json!({"r": c[0], "g": c[1], "b": c[2], "a": c[3]})
}

/// A placed shape as a scene entity's primitives: a cylinder, a cube, or
/// a polygon's outline as a closed line strip.
fn primitives(s: &PlacedShape, rgba: [f64; 4], height: f64) -> (Vec<Value>, Vec<Value>, Vec<Value>) {
    let pose = pose_of([s.position[0] as f32, s.position[1] as f32, s.angle as f32]);
    match &s.shape {
        Shape::Circle { radius } => {
            let d = 2.0 * radius;
            let c = json!({"pose": pose, "size": {"x": d, "y": d, "z": height}, "bottom_scale": 1.0,
                           "top_scale": 1.0, "color": colour(rgba)});
            (vec![c], vec![], vec![])
        }
        Shape::Box { half } => {
            let c = json!({"pose": pose, "size": {"x": 2.0 * half[0], "y": 2.0 * half[1], "z": height},
                           "color": colour(rgba)});
            (vec![], vec![c], vec![])
        }
        Shape::Polygon { points } => {
            let pts: Vec<Value> = points
                .iter()
                .chain(points.first())
                .map(|p| json!({"x": p[0], "y": p[1], "z": 0.0}))
                .collect();
            let l = json!({"type": 0, "pose": pose, "thickness": 2.0, "scale_invariant": true,
                           "points": pts, "color": colour(rgba), "colors": [], "indices": []});
            (vec![], vec![], vec![l])
        }
    }
}

fn entity(id: String, at: f64, shapes: &[(PlacedShape, [f64; 4])]) -> Value {
    let (mut cylinders, mut cubes, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    for (s, rgba) in shapes {
        let (c, b, l) = primitives(s, *rgba, 0.5);
        cylinders.extend(c);
        cubes.extend(b);
        lines.extend(l);
    }
    json!({"timestamp": stamp(at), "frame_id": WORLD_FRAME, "id": id, "lifetime": {"sec": 0, "nsec": 0},
           "frame_locked": false, "metadata": [], "arrows": [], "cubes": cubes, "spheres": [],
           "cylinders": cylinders, "lines": lines, "triangles": [], "texts": [], "models": []})
}

fn world_scene(t: &Timeline) -> Value {
    let h = &t.header;
    let statics: Vec<(PlacedShape, [f64; 4])> = h.statics.iter().map(|s| (s.clone(), STATIC_COLOUR)).collect();
    let goal = PlacedShape {
        shape: Shape::Circle {
            radius: h.goal_tolerance,
        },
        position: h.goal,
        angle: 0.0,
    };
    json!({"deletions": [], "entities": [
        entity("statics".into(), 0.0, &statics),
        entity("goal".into(), 0.0, &[(goal, [0.17, 0.63, 0.17, 0.4])]),
    ]})
}

/// The moving obstacles of frame `f`: an entity each, replaced every
/// frame; an inactive one is deleted.
fn movers_scene(t: &Timeline, f: &Frame) -> Value {
    let at = f64::from(f.t);
    let mut entities = Vec::new();
    let mut deletions = Vec::new();
    for (i, (shape, pose)) in t.header.movers.iter().zip(&f.movers).enumerate() {
        let id = format!("mover-{i}");
        match pose {
            Some(p) => {
                let placed = PlacedShape {
                    shape: shape.clone(),
                    position: [f64::from(p[0]), f64::from(p[1])],
                    angle: f64::from(p[2]),
                };
                entities.push(entity(id, at, &[(placed, MOVER_COLOUR)]));
            }
            None => deletions.push(json!({"timestamp": stamp(at), "type": 0, "id": id})),
        }
    }
    json!({"deletions": deletions, "entities": entities})
}

/// The JSON Schema of each Foxglove message this writer uses, with the
/// fields it fills (Foxglove recognises the schema by name).
fn schema_of(name: &str) -> Value {
    let num = json!({"type": "number"});
    let time = json!({"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}});
    let vec3 = json!({"type": "object", "properties": {"x": num, "y": num, "z": num}});
    let quat = json!({"type": "object", "properties": {"x": num, "y": num, "z": num, "w": num}});
    let pose = json!({"type": "object", "properties": {"position": vec3, "orientation": quat}});
    let string = json!({"type": "string"});
    let array = |items: Value| json!({"type": "array", "items": items});
    let object = |props: Value| json!({"title": name, "type": "object", "properties": props});
    match name {
        "foxglove.PoseInFrame" => object(json!({"timestamp": time, "frame_id": string, "pose": pose})),
        "foxglove.PosesInFrame" => object(json!({"timestamp": time, "frame_id": string, "poses": array(pose)})),
        "foxglove.FrameTransform" => object(json!({"timestamp": time, "parent_frame_id": string,
            "child_frame_id": string, "translation": vec3, "rotation": quat})),
        "foxglove.Log" => object(
            json!({"timestamp": time, "level": {"type": "integer"}, "message": string,
            "name": string, "file": string, "line": {"type": "integer"}}),
        ),
        "foxglove.Grid" => object(json!({"timestamp": time, "frame_id": string, "pose": pose,
            "column_count": {"type": "integer"}, "cell_size": {"type": "object"}, "row_stride": {"type": "integer"},
            "cell_stride": {"type": "integer"}, "fields": array(json!({"type": "object"})),
            "data": {"type": "string", "contentEncoding": "base64"}})),
        _ => object(json!({"deletions": array(json!({"type": "object"})),
            "entities": array(json!({"type": "object"}))})),
    }
}
