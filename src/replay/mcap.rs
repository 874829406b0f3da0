//! A timeline as an MCAP file (<https://mcap.dev>) with Foxglove's
//! well-known schemas, JSON-encoded, so that a run opens in Foxglove and
//! beside ROS 2 bags:
//!
//! | topic | schema | when |
//! |---|---|---|
//! | `/map` | `foxglove.Grid` | once: the static obstacles rasterized at the world's cell, 0 free / 100 blocked |
//! | `/world` | `foxglove.SceneUpdate` | once: static obstacles and the goal |
//! | `/scene` | `foxglove.SceneUpdate` | every frame: the robot's footprint and the moving obstacles |
//! | `/robot/pose` | `foxglove.PoseInFrame` | every frame |
//! | `/tf` | `foxglove.FrameTransform` | every frame: `world` → `base_link` |
//! | `/robot/plan` | `foxglove.PosesInFrame` | every plan |
//! | `/events` | `foxglove.Log` | every event (replan, stop, collision, goal) |
//! | `/scan` | `foxglove.LaserScan` | every scan, when the timeline has them (`run` with a lidar robot) |
//!
//! Every pose lies in frame `world` (metres, the world's lower-left corner
//! at the origin, z up).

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

/// An MCAP file being written: its channels and the message count.
struct Out {
    w: mcap::Writer<Cursor<Vec<u8>>>,
    sequence: u32,
}

impl Out {
    /// A JSON channel `topic` of Foxglove's schema `schema`.
    fn channel(&mut self, topic: &str, schema: &str) -> Result<u16> {
        let id = self
            .w
            .add_schema(schema, "jsonschema", schema_of(schema).to_string().as_bytes())
            .map_err(err)?;
        self.w.add_channel(id, topic, "json", &BTreeMap::new()).map_err(err)
    }

    /// `msg` on `channel_id`, logged and published at `t` s.
    fn put(&mut self, channel_id: u16, t: f64, msg: Value) -> Result<()> {
        self.sequence += 1;
        let ns = (t.max(0.0) * 1e9).round() as u64;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        self.w
            .write_to_known_channel(&header, msg.to_string().as_bytes())
            .map_err(err)
    }
}

/// The timeline as the bytes of an MCAP file.
pub fn to_mcap(t: &Timeline) -> Result<Vec<u8>> {
    let options = mcap::WriteOptions::new()
        .profile("")
        .library(concat!("gundamq ", env!("CARGO_PKG_VERSION")));
    let mut out = Out {
        w: mcap::Writer::with_options(Cursor::new(Vec::new()), options).map_err(err)?,
        sequence: 0,
    };
    let map = out.channel("/map", "foxglove.Grid")?;
    let world = out.channel("/world", "foxglove.SceneUpdate")?;
    let scene = out.channel("/scene", "foxglove.SceneUpdate")?;
    let pose = out.channel("/robot/pose", "foxglove.PoseInFrame")?;
    let tf = out.channel("/tf", "foxglove.FrameTransform")?;
    let plan = out.channel("/robot/plan", "foxglove.PosesInFrame")?;
    let events = out.channel("/events", "foxglove.Log")?;
    let scan = match t.scans.is_empty() {
        true => None,
        false => Some(out.channel("/scan", "foxglove.LaserScan")?),
    };
    out.put(map, 0.0, grid(t))?;
    out.put(world, 0.0, world_scene(t))?;
    for f in &t.frames {
        let at = f64::from(f.t);
        let p = pose_of(f.pose);
        out.put(scene, at, frame_scene(t, f))?;
        out.put(
            pose,
            at,
            json!({"timestamp": stamp(at), "frame_id": WORLD_FRAME, "pose": p}),
        )?;
        let transform = json!({"timestamp": stamp(at), "parent_frame_id": WORLD_FRAME,
            "child_frame_id": "base_link", "translation": p["position"], "rotation": p["orientation"]});
        out.put(tf, at, transform)?;
    }
    for p in &t.plans {
        let at = f64::from(p.t);
        let poses: Vec<Value> = p.points.iter().map(|q| pose_of([q[0], q[1], 0.0])).collect();
        out.put(
            plan,
            at,
            json!({"timestamp": stamp(at), "frame_id": WORLD_FRAME, "poses": poses}),
        )?;
    }
    for e in &t.events {
        out.put(events, f64::from(e.t), log_of(e))?;
    }
    if let Some(scan) = scan {
        for s in &t.scans {
            out.put(scan, f64::from(s.t), laser_scan(s))?;
        }
    }
    out.w.finish().map_err(err)?;
    Ok(out.w.into_inner().into_inner())
}

/// An event as Foxglove's `Log` line (level 2 info, 3 warning, 4 error).
fn log_of(e: &super::timeline::Event) -> Value {
    let (level, message) = match &e.kind {
        EventKind::Replan { found: true } => (2, "replan".to_string()),
        EventKind::Replan { found: false } => (3, "replan: no path".to_string()),
        EventKind::EmergencyStop => (3, "emergency stop".to_string()),
        EventKind::Collision { at: p, with } => (4, format!("collision with {with} at ({:.2}, {:.2})", p[0], p[1])),
        EventKind::Goal => (2, "goal reached".to_string()),
    };
    json!({"timestamp": stamp(f64::from(e.t)), "level": level, "message": message, "name": "gundamq",
           "file": "", "line": 0})
}

/// A scan as Foxglove's `LaserScan` in the world frame, posed at the
/// scanner. JSON has no infinity: a beam that hit nothing is written 0,
/// below the range minimum, the ROS convention for "no return".
fn laser_scan(s: &super::timeline::ScanRecord) -> Value {
    let n = s.ranges.len().max(1) as f32;
    let ranges: Vec<f32> = s.ranges.iter().map(|&r| if r.is_finite() { r } else { 0.0 }).collect();
    json!({"timestamp": stamp(f64::from(s.t)), "frame_id": WORLD_FRAME, "pose": pose_of(s.origin),
           "start_angle": s.angle_min, "end_angle": s.angle_min + (n - 1.0) * s.angle_increment,
           "ranges": ranges, "intensities": []})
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
const ROBOT_COLOUR: [f64; 4] = [0.12, 0.47, 0.71, 0.8];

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

/// Frame `f`'s robot and moving obstacles: an entity each, replaced
/// every frame; an inactive obstacle is deleted.
fn frame_scene(t: &Timeline, f: &Frame) -> Value {
    let at = f64::from(f.t);
    let body = PlacedShape {
        shape: Shape::Circle {
            radius: t.header.robot.radius,
        },
        position: [f64::from(f.pose[0]), f64::from(f.pose[1])],
        angle: f64::from(f.pose[2]),
    };
    let mut entities = vec![entity("robot".into(), at, &[(body, ROBOT_COLOUR)])];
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
        "foxglove.LaserScan" => object(json!({"timestamp": time, "frame_id": string, "pose": pose,
            "start_angle": num, "end_angle": num, "ranges": array(num.clone()), "intensities": array(num.clone())})),
        "foxglove.Grid" => object(json!({"timestamp": time, "frame_id": string, "pose": pose,
            "column_count": {"type": "integer"}, "cell_size": {"type": "object"}, "row_stride": {"type": "integer"},
            "cell_stride": {"type": "integer"}, "fields": array(json!({"type": "object"})),
            "data": {"type": "string", "contentEncoding": "base64"}})),
        _ => object(json!({"deletions": array(json!({"type": "object"})),
            "entities": array(json!({"type": "object"}))})),
    }
}
