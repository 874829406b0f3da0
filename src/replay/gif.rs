//! A timeline as an animated GIF, for documents that cannot run the HTML
//! viewer: each frame is the world picture of [`crate::render::world_svg`]
//! at that instant (the trail so far, the movers, the robot), rasterized
//! by resvg. One palette for the whole animation, and every frame after
//! the first only the rectangle that changed, with unchanged pixels
//! transparent, so that a long episode stays small.

use super::timeline::Timeline;
use crate::render::png::svg_to_rgb;
use crate::render::world_svg::{draw_world_svg, RobotMark, Trail, WorldPicture};
use crate::scenario::{PlacedShape, Scenario, ScenarioBuilder};
use crate::{Error, Result};
use std::collections::HashMap;
use std::io::Write;

/// How the animation is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GifOptions {
    /// Frames per second of the animation.
    pub fps: f64,
    /// Simulated seconds per second of animation.
    pub speed: f64,
    /// The world's longer side, px.
    pub extent: f64,
}

impl Default for GifOptions {
    fn default() -> Self {
        GifOptions {
            fps: 10.0,
            speed: 2.0,
            extent: 480.0,
        }
    }
}

/// The most frames one animation may have.
pub const MAX_FRAMES: usize = 5000;

/// The palette index unchanged pixels take.
const TRANSPARENT: u8 = 255;

/// Writes the animation of `timeline` to `out`; returns the frame count.
/// Frames are rendered one at a time, so memory does not grow with length.
pub fn write_gif(timeline: &Timeline, opts: GifOptions, out: impl Write) -> Result<usize> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if !(ok(opts.fps) && ok(opts.speed) && (16.0..=4096.0).contains(&opts.extent)) {
        return Err(Error::invalid(
            "gif",
            format!(
                "the frame rate (--fps) and speed (--speed) must be positive and the size (--size) 16–4096 px; got \
                 {} fps, {}× speed, {} px",
                opts.fps, opts.speed, opts.extent
            ),
        ));
    }
    let world = stage(timeline)?;
    let step = opts.speed / opts.fps;
    let count = (timeline.duration() / step).ceil() as usize + 1;
    if count > MAX_FRAMES {
        return Err(Error::invalid(
            "gif",
            format!(
                "{count} frames for {:.0} s at {} fps and {}× speed; the most is {MAX_FRAMES}: raise the speed (--speed) \
                 or lower the frame rate (--fps)",
                timeline.duration(),
                opts.fps,
                opts.speed
            ),
        ));
    }
    let render = |k: usize| {
        let now = (k as f64 * step).min(timeline.duration());
        svg_to_rgb(&draw_frame(&world, timeline, now, opts), 1.0)
    };
    let samples = [render(0)?, render(count / 2)?, render(count - 1)?];
    let (w, h) = (samples[0].0, samples[0].1);
    let palette = Palette::of(&samples.iter().map(|s| &s.2[..]).collect::<Vec<_>>());
    let mut encoder =
        gif::Encoder::new(out, w as u16, h as u16, &palette.rgb).map_err(|e| Error::invalid("gif", e.to_string()))?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| Error::invalid("gif", e.to_string()))?;
    let delay = (100.0 / opts.fps).round().max(2.0) as u16;
    let mut shown: Option<Vec<u8>> = None;
    let mut cache = HashMap::new();
    for k in 0..count {
        let (fw, fh, rgb) = render(k)?;
        if (fw, fh) != (w, h) {
            return Err(Error::invalid("gif", "frames of different sizes"));
        }
        let indexed: Vec<u8> = rgb
            .chunks_exact(3)
            .map(|p| palette.nearest([p[0], p[1], p[2]], &mut cache))
            .collect();
        let frame = match &shown {
            None => full_frame(w, h, indexed.clone()),
            Some(before) => changed_frame(w, before, &indexed),
        };
        let mut frame = frame;
        frame.delay = delay;
        encoder
            .write_frame(&frame)
            .map_err(|e| Error::invalid("gif", e.to_string()))?;
        shown = Some(indexed);
    }
    Ok(count)
}

/// The scenario the world picture draws: the timeline's world, robot
/// start and goal.
fn stage(t: &Timeline) -> Result<Scenario> {
    let h = &t.header;
    let first = t.frames.first().map_or([0.0; 3], |f| f.pose.map(f64::from));
    let mut s = ScenarioBuilder::new(&h.scenario, h.size)
        .resolution(h.resolution)
        .start(first)
        .goal(h.goal, h.goal_tolerance)
        .build()?;
    s.statics.clone_from(&h.statics);
    Ok(s)
}

/// The picture of `t` at `now`, as the animation's frame there shows it.
pub fn frame_svg(t: &Timeline, now: f64, opts: GifOptions) -> Result<String> {
    Ok(draw_frame(&stage(t)?, t, now, opts))
}

fn draw_frame(world: &Scenario, t: &Timeline, now: f64, opts: GifOptions) -> String {
    let upto = t.frames.partition_point(|f| f64::from(f.t) <= now);
    let pose = t.pose_at(now).unwrap_or([0.0; 3]);
    let mut trail: Vec<[f64; 2]> = t.frames[..upto]
        .iter()
        .map(|f| [f64::from(f.pose[0]), f64::from(f.pose[1])])
        .collect();
    trail.push([pose[0], pose[1]]);
    let moving: Vec<PlacedShape> = (0..t.header.movers.len())
        .filter_map(|i| {
            t.mover_at(i, now).map(|p| PlacedShape {
                shape: t.header.movers[i].clone(),
                position: [p[0], p[1]],
                angle: p[2],
            })
        })
        .collect();
    let title = format!(
        "{} · {} · {} · t = {now:.1} s",
        t.header.scenario, t.header.method, t.header.mode
    );
    let trails = [Trail {
        points: &trail,
        colour: "#d62728",
        dashed: false,
        label: t.header.method.clone(),
        contacts: &[],
    }];
    draw_world_svg(&WorldPicture {
        scenario: world,
        trails: &trails,
        moving: &moving,
        appeared: &[],
        tracks: &[],
        robot: Some(RobotMark {
            pose,
            radius: t.header.robot.radius,
        }),
        scan_hits: &[],
        title: &title,
        extent: opts.extent,
    })
}

/// Up to 255 colours: the most frequent in the sample frames (index 255
/// is kept for transparency).
struct Palette {
    colours: Vec<[u8; 3]>,
    /// The colours as the encoder takes them, 256 entries.
    rgb: Vec<u8>,
}

impl Palette {
    fn of(samples: &[&[u8]]) -> Self {
        let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
        for rgb in samples {
            for p in rgb.chunks_exact(3) {
                *counts.entry([p[0], p[1], p[2]]).or_default() += 1;
            }
        }
        let mut ranked: Vec<([u8; 3], usize)> = counts.into_iter().collect();
        // Most frequent first; ties by colour, so the palette is the same every run.
        ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let colours: Vec<[u8; 3]> = ranked.into_iter().take(255).map(|(c, _)| c).collect();
        let mut rgb: Vec<u8> = colours.iter().flatten().copied().collect();
        rgb.resize(256 * 3, 0);
        Palette { colours, rgb }
    }

    /// The index of the palette colour nearest `c`.
    fn nearest(&self, c: [u8; 3], cache: &mut HashMap<[u8; 3], u8>) -> u8 {
        *cache.entry(c).or_insert_with(|| {
            let d = |p: &[u8; 3]| (0..3).map(|i| (i32::from(p[i]) - i32::from(c[i])).pow(2)).sum::<i32>();
            let best = self.colours.iter().enumerate().min_by_key(|(_, p)| d(p));
            best.map_or(0, |(i, _)| i as u8)
        })
    }
}

fn full_frame(w: u32, h: u32, indexed: Vec<u8>) -> gif::Frame<'static> {
    gif::Frame {
        width: w as u16,
        height: h as u16,
        buffer: indexed.into(),
        ..Default::default()
    }
}

/// The smallest rectangle holding every pixel that differs from `before`,
/// the unchanged ones transparent, drawn over the previous frame.
fn changed_frame(w: u32, before: &[u8], now: &[u8]) -> gif::Frame<'static> {
    let w = w as usize;
    let changed: Vec<usize> = (0..now.len()).filter(|&i| now[i] != before[i]).collect();
    let Some(&first) = changed.first() else {
        // Nothing changed: one transparent pixel keeps the frame's time.
        return gif::Frame {
            width: 1,
            height: 1,
            buffer: vec![TRANSPARENT].into(),
            transparent: Some(TRANSPARENT),
            dispose: gif::DisposalMethod::Keep,
            ..Default::default()
        };
    };
    let (y0, y1) = (first / w, changed[changed.len() - 1] / w);
    let x0 = changed.iter().map(|i| i % w).min().unwrap_or(0);
    let x1 = changed.iter().map(|i| i % w).max().unwrap_or(0);
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            buffer.push(if now[i] == before[i] { TRANSPARENT } else { now[i] });
        }
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0 + 1) as u16,
        height: (y1 - y0 + 1) as u16,
        buffer: buffer.into(),
        transparent: Some(TRANSPARENT),
        dispose: gif::DisposalMethod::Keep,
        ..Default::default()
    }
}
