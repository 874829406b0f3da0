//! Recording a timeline while an episode runs: the episode loop hands the
//! recorder each frame's world, and the plans, stops and decisions as they
//! happen; contacts become collision events as the world reports them.

use super::timeline::{Decision, Event, EventKind, Frame, Header, Metrics, Plan, RobotBody, ScanRecord, Timeline};
use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::robot::lidar::LidarConfig;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::scenario::Scenario;
use crate::sim::lidar::Scan;
use crate::sim::{Contact, GridWorld, PhysicsWorld, RobotState};

/// A timeline being recorded.
#[derive(Clone, Debug)]
pub struct Recorder {
    timeline: Timeline,
    /// The world's contacts already turned into events.
    contacts_seen: usize,
    /// The emergency stop held on the last frame.
    stopping: bool,
}

impl Recorder {
    /// A recorder of one episode of `method` (a method's or a controller's
    /// name) in `scenario`.
    pub fn new(scenario: &Scenario, robot: &DiffDrive, (method, mode, seed): (&str, Mode, u64)) -> Self {
        let header = Header {
            scenario: scenario.name.clone(),
            method: method.to_string(),
            mode,
            seed,
            size: scenario.size,
            resolution: scenario.resolution,
            statics: scenario.statics.clone(),
            movers: scenario.moving.iter().map(|m| m.shape.clone()).collect(),
            robot: RobotBody {
                name: robot.name.clone(),
                radius: robot.footprint_radius,
            },
            goal: scenario.goal.position,
            goal_tolerance: scenario.goal.tolerance,
        };
        Recorder {
            timeline: Timeline::new(header),
            contacts_seen: 0,
            stopping: false,
        }
    }

    /// The physics world after a control step (or at the start), measured
    /// at `s`; `wheels`: the command just sent. New contacts become events.
    pub fn physics(&mut self, world: &PhysicsWorld, s: &RobotState, wheels: Option<WheelSpeeds>) {
        let movers = world
            .obstacles()
            .map(|o| o.active.then(|| pose32([o.position[0], o.position[1], o.angle])))
            .collect();
        self.push_frame(Frame {
            t: s.t as f32,
            pose: pose32([s.x, s.y, s.theta]),
            v: s.v as f32,
            omega: s.omega as f32,
            wheels: wheels.map(|w| [w.left as f32, w.right as f32]),
            movers,
            decision: None,
        });
        let contacts = world.contacts();
        for c in contacts.get(self.contacts_seen..).unwrap_or_default() {
            self.collision(s.t, c);
        }
        self.contacts_seen = contacts.len();
    }

    /// The grid world after a tick (or at the start): the robot at `at`,
    /// moving at `speed`, facing the way it last moved (at first, the
    /// scenario's start heading).
    pub fn grid(&mut self, gw: &GridWorld, at: [f64; 2], speed: f64) {
        let heading = match self.timeline.frames.last() {
            None => gw.scenario.robot.start[2],
            Some(f) => {
                let (dx, dy) = (at[0] - f64::from(f.pose[0]), at[1] - f64::from(f.pose[1]));
                match dx.hypot(dy) > 1e-6 {
                    true => dy.atan2(dx),
                    false => f64::from(f.pose[2]),
                }
            }
        };
        let movers = gw.obstacle_poses().into_iter().map(|p| p.map(pose32)).collect();
        self.push_frame(Frame {
            t: gw.time() as f32,
            pose: pose32([at[0], at[1], heading]),
            v: speed as f32,
            omega: 0.0,
            wheels: None,
            movers,
            decision: None,
        });
    }

    fn push_frame(&mut self, frame: Frame) {
        self.timeline.frames.push(frame);
    }

    /// A laser scan taken by a scanner of `config` (once: the same scan
    /// handed again is ignored).
    pub fn scan(&mut self, scan: &Scan, config: &LidarConfig) {
        if self.timeline.scans.last().is_some_and(|s| s.t >= scan.time as f32) {
            return;
        }
        self.timeline.scans.push(ScanRecord {
            t: scan.time as f32,
            origin: pose32(scan.origin),
            angle_min: scan.angle_min as f32,
            angle_increment: scan.angle_increment as f32,
            range_min: config.range_min as f32,
            range_max: config.range_max as f32,
            ranges: scan.ranges.clone(),
        });
    }

    /// A contact that started at `t`.
    pub fn collision(&mut self, t: f64, c: &Contact) {
        self.event(
            t,
            EventKind::Collision {
                at: [c.at[0] as f32, c.at[1] as f32],
                with: c.with.name().to_string(),
            },
        );
    }

    /// A plan made at `t` (`None`: none was found).
    pub fn plan(&mut self, t: f64, path: Option<&[[f64; 2]]>) {
        self.event(t, EventKind::Replan { found: path.is_some() });
        if let Some(path) = path {
            let points = path.iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
            self.timeline.plans.push(Plan { t: t as f32, points });
        }
    }

    /// Whether the emergency stop held the command sent at `t` (an event
    /// where it begins).
    pub fn stop(&mut self, t: f64, stopped: bool) {
        if stopped && !self.stopping {
            self.event(t, EventKind::EmergencyStop);
        }
        self.stopping = stopped;
    }

    /// The decision made at the latest frame.
    pub fn decision(&mut self, action: usize, q: Vec<f32>) {
        if let Some(f) = self.timeline.frames.last_mut() {
            f.decision = Some(Decision {
                action: action as u8,
                q,
            });
        }
    }

    fn event(&mut self, t: f64, kind: EventKind) {
        self.timeline.events.push(Event { t: t as f32, kind });
    }

    /// The timeline, closed with the episode's numbers (and its arrival).
    pub fn finish(mut self, record: &EpisodeRecord) -> Timeline {
        self.timeline.header.scenario.clone_from(&record.scenario);
        self.close(Metrics::of(record))
    }

    /// The timeline, closed with `metrics` (and the arrival, if any).
    pub fn close(mut self, metrics: Metrics) -> Timeline {
        if metrics.reached {
            self.event(metrics.sim_time, EventKind::Goal);
        }
        self.timeline.metrics = Some(metrics);
        self.timeline
    }
}

fn pose32(p: [f64; 3]) -> [f32; 3] {
    p.map(|v| v as f32)
}
