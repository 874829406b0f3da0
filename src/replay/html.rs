//! The replay viewer: one self-contained HTML page (no network, no
//! external script or font) that plays timelines side by side on one
//! clock, with play / pause, speed, a time slider, frame steps and
//! keyboard shortcuts. `page.html#t=12.5` opens paused at 12.5 s. Each
//! view keeps the robot's and the movers' poses (metres and canvas pixels)
//! in `data-` attributes, which the browser test reads.

use super::timeline::{Event, Header, Metrics, Plan, Timeline};
use serde::Serialize;

/// The page's markup, style and script; `__TITLE__` and `__DATA__` are
/// filled in.
const VIEWER: &str = include_str!("viewer.html");

/// A timeline as the viewer reads it: per-frame arrays, numbers to the
/// millimetre and milliradian (the page stays a few MB for long episodes).
#[derive(Serialize)]
struct ViewerTimeline<'a> {
    header: &'a Header,
    metrics: &'a Option<Metrics>,
    t: Vec<f64>,
    pose: Vec<[f64; 3]>,
    v: Vec<f64>,
    /// Per moving obstacle, per frame.
    movers: Vec<Vec<Option<[f64; 3]>>>,
    plans: Vec<ViewerPlan>,
    events: &'a [Event],
    /// Per frame: the action and its values, when a learned method decided there.
    #[serde(skip_serializing_if = "Option::is_none")]
    decisions: Option<Vec<Option<ViewerDecision>>>,
}

/// A decision as the viewer reads it: `[action, [q, …]]`.
type ViewerDecision = (u8, Vec<f64>);

#[derive(Serialize)]
struct ViewerPlan {
    t: f64,
    points: Vec<[f64; 2]>,
}

fn milli(v: f32) -> f64 {
    (f64::from(v) * 1000.0).round() / 1000.0
}

fn of(t: &Timeline) -> ViewerTimeline<'_> {
    let movers = (0..t.header.movers.len())
        .map(|i| t.frames.iter().map(|f| f.movers[i].map(|p| p.map(milli))).collect())
        .collect();
    let decisions = t.frames.iter().any(|f| f.decision.is_some()).then(|| {
        t.frames
            .iter()
            .map(|f| {
                f.decision
                    .as_ref()
                    .map(|d| (d.action, d.q.iter().map(|&q| milli(q)).collect()))
            })
            .collect()
    });
    ViewerTimeline {
        header: &t.header,
        metrics: &t.metrics,
        t: t.frames.iter().map(|f| milli(f.t)).collect(),
        pose: t.frames.iter().map(|f| f.pose.map(milli)).collect(),
        v: t.frames.iter().map(|f| milli(f.v)).collect(),
        movers,
        plans: t.plans.iter().map(plan).collect(),
        events: &t.events,
        decisions,
    }
}

fn plan(p: &Plan) -> ViewerPlan {
    ViewerPlan {
        t: milli(p.t),
        points: p.points.iter().map(|q| q.map(milli)).collect(),
    }
}

/// The viewer page playing `timelines` (at least one), titled `title`.
pub fn page(title: &str, timelines: &[&Timeline]) -> String {
    #[derive(Serialize)]
    struct Data<'a> {
        timelines: Vec<ViewerTimeline<'a>>,
    }
    let data = Data {
        timelines: timelines.iter().map(|t| of(t)).collect(),
    };
    let json = serde_json::to_string(&data).expect("timelines serialize");
    // Inside <script>, `</script>` or `<!--` in a name must not end it.
    let json = json.replace('<', "\\u003c");
    VIEWER
        .replace("__TITLE__", &escape_html(title))
        .replace("__DATA__", &json)
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
