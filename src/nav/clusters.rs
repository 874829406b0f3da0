//! A lidar scan's points as obstacles: the points the static map does not
//! explain, clustered, cut into pieces, each a disc or a thin box (the
//! rules are [`super::perception`]'s module doc).

use crate::scenario::Shape;
use crate::sim::lidar::Scan;

/// How scan points become obstacles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterConfig {
    /// A point this close to a static shape is the map's, m (beyond the
    /// scanner's own noise, added to it at three standard deviations).
    pub static_tolerance: f64,
    /// Consecutive points farther apart than this belong to different
    /// clusters, m.
    pub gap: f64,
    /// The radius of a cluster of one point, and the least of any, m.
    pub min_radius: f64,
    /// The least thickness of a flat piece's box, m.
    pub min_thickness: f64,
    /// A cluster whose points span more than this is split into pieces
    /// that do not, each its own disc (a barrier arm is a row of small
    /// discs, not one that covers the road), m.
    pub max_piece: f64,
    /// A disc matches the previous scan's nearest track within this, m.
    pub gate: f64,
    /// A track unseen this long is dropped, s.
    pub forget_after: f64,
}

impl Default for ClusterConfig {
    fn default() -> Self {
        ClusterConfig {
            static_tolerance: 0.06,
            gap: 0.3,
            min_radius: 0.1,
            min_thickness: 0.1,
            max_piece: 1.0,
            gate: 0.8,
            forget_after: 1.0,
        }
    }
}

/// One cluster of a scan as a disc.
#[derive(Clone, Debug, PartialEq)]
pub struct Blob {
    pub position: [f64; 2],
    /// A disc around `position` that bounds the outline.
    pub radius: f64,
    /// A flat piece's outline, a thin box along its points, and its
    /// angle (`None`: the disc).
    pub outline: Option<(Shape, f64)>,
}

/// A scan point: where it is, and its range.
type Point = ([f64; 2], f64);

/// The pieces of `scan`'s points that `on_map` does not explain, each as
/// a disc or a thin box ([`super::perception`]).
pub fn blobs(scan: &Scan, on_map: impl Fn([f64; 2]) -> bool, cfg: &ClusterConfig) -> Vec<Blob> {
    clusters(scan, on_map, cfg.gap)
        .iter()
        .flat_map(|c| pieces(c, cfg.max_piece))
        .map(|piece| blob(piece, scan, cfg))
        .collect()
}

/// Runs of consecutive beams' points no farther than `gap` apart, the
/// points `on_map` explains left out.
fn clusters(scan: &Scan, on_map: impl Fn([f64; 2]) -> bool, gap: f64) -> Vec<Vec<Point>> {
    let [ox, oy, th] = scan.origin;
    let n = scan.ranges.len();
    let point = |j: usize| -> Option<Point> {
        let r = scan.ranges[j] as f64;
        if !r.is_finite() {
            return None;
        }
        let a = th + scan.angle_min + j as f64 * scan.angle_increment;
        let p = [ox + r * a.cos(), oy + r * a.sin()];
        (!on_map(p)).then_some((p, r))
    };
    let points: Vec<Option<Point>> = (0..n).map(point).collect();
    let apart = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) > gap;
    let mut clusters: Vec<Vec<Point>> = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    for p in &points {
        match p {
            Some(q) if current.last().is_none_or(|l| !apart(l.0, q.0)) => current.push(*q),
            Some(q) => clusters.push(std::mem::replace(&mut current, vec![*q])),
            None if !current.is_empty() => clusters.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    if !current.is_empty() {
        clusters.push(current);
    }
    // A full circle's last beam neighbours its first.
    let full = scan.angle_increment * n as f64 >= std::f64::consts::TAU - 1e-6;
    if full && clusters.len() > 1 {
        if let (Some(Some(a)), Some(Some(b))) = (points.first(), points.last()) {
            if !apart(a.0, b.0) {
                let first = clusters.remove(0);
                clusters.last_mut().expect("more than one").extend(first);
            }
        }
    }
    clusters
}

/// `c` cut into runs whose points lie within `max_piece` of the run's first.
fn pieces(c: &[Point], max_piece: f64) -> Vec<&[Point]> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..c.len() {
        if (c[k].0[0] - c[start].0[0]).hypot(c[k].0[1] - c[start].0[1]) > max_piece {
            out.push(&c[start..k]);
            start = k;
        }
    }
    out.push(&c[start..]);
    out
}

/// One piece as a disc (when its nearest point bulges toward the scanner
/// by half its width or more) or a thin box along it.
fn blob(c: &[Point], scan: &Scan, cfg: &ClusterConfig) -> Blob {
    let [ox, oy, _] = scan.origin;
    let (first, last) = (c[0].0, c[c.len() - 1].0);
    let (near, nearest) = c
        .iter()
        .fold((f64::INFINITY, first), |b, q| if q.1 < b.0 { (q.1, q.0) } else { b });
    // The outermost beams fall on average half a beam's arc inside the
    // outline's edges.
    let span = (first[0] - last[0]).hypot(first[1] - last[1]);
    let chord = span + near * scan.angle_increment;
    let radius = (chord / 2.0).max(cfg.min_radius);
    // How far the nearest point bulges from the line of the two outermost:
    // about the radius for a disc, nothing for a face.
    let bulge = if span > 1e-9 {
        ((last[0] - first[0]) * (first[1] - nearest[1]) - (first[0] - nearest[0]) * (last[1] - first[1])).abs() / span
    } else {
        radius
    };
    if bulge >= 0.5 * radius {
        let m = c.len() as f64;
        let centroid = c.iter().fold([0.0, 0.0], |s, q| [s[0] + q.0[0] / m, s[1] + q.0[1] / m]);
        let bearing = (centroid[1] - oy).atan2(centroid[0] - ox);
        let d = near + radius;
        let position = [ox + d * bearing.cos(), oy + d * bearing.sin()];
        // The disc grows to cover every point it was made from.
        let cover = c
            .iter()
            .map(|q| (q.0[0] - position[0]).hypot(q.0[1] - position[1]))
            .fold(radius, f64::max);
        return Blob {
            position,
            radius: cover,
            outline: None,
        };
    }
    // A face: a thin box along it, its near side on the points.
    let half = [chord / 2.0, (bulge / 2.0).max(cfg.min_thickness / 2.0)];
    let angle = (last[1] - first[1]).atan2(last[0] - first[0]);
    let mid = [(first[0] + last[0]) / 2.0, (first[1] + last[1]) / 2.0];
    // The side of the face away from the scanner.
    let (nx, ny) = (-angle.sin(), angle.cos());
    let away = if nx * (mid[0] - ox) + ny * (mid[1] - oy) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    Blob {
        position: [mid[0] + away * nx * half[1], mid[1] + away * ny * half[1]],
        radius: half[0].hypot(half[1]),
        outline: Some((Shape::Box { half }, angle)),
    }
}
