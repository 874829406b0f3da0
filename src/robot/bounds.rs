//! What a robot description may be: bounded XML (nesting, size) before
//! any parser reads it, and base limits, wheels and footprint within the
//! ranges gundamq simulates.

use super::{Limits, Sources};
use crate::{Error, Result};
use std::path::Path;

/// How parsing names a field and a reason in its error.
pub(super) type ErrFn<'e> = &'e dyn Fn(&str, String) -> Error;

/// The deepest element nesting and the largest file gundamq reads: the
/// URDF reader recurses per level, so a hostile 30 000-deep file would
/// overflow the stack (robot descriptions nest a few levels).
pub const MAX_XML_DEPTH: usize = 200;
pub const MAX_URDF_BYTES: usize = 32 << 20;

/// Refuses XML nested deeper than [`MAX_XML_DEPTH`] or larger than
/// [`MAX_URDF_BYTES`], before any parser sees it (comments, CDATA,
/// processing instructions and quoted attribute values are skipped).
pub fn check_xml_bounds(text: &str, path: &Path) -> Result<()> {
    if text.len() > MAX_URDF_BYTES {
        return Err(Error::format(
            path,
            0,
            "urdf",
            format!(
                "{} bytes is larger than the {MAX_URDF_BYTES} a robot description may be",
                text.len()
            ),
        ));
    }
    let b = text.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    while i < b.len() {
        match b[i] {
            b'<' if b[i..].starts_with(b"<!--") => i += text[i..].find("-->").unwrap_or(b.len() - i),
            b'<' if b[i..].starts_with(b"<![CDATA[") => i += text[i..].find("]]>").unwrap_or(b.len() - i),
            b'<' if matches!(b.get(i + 1), Some(b'?') | Some(b'!')) => i += text[i..].find('>').unwrap_or(b.len() - i),
            b'<' if b.get(i + 1) == Some(&b'/') => depth = depth.saturating_sub(1),
            b'<' => {
                // An opening tag: skip to its end, quotes respected.
                let mut quote = None;
                let mut j = i + 1;
                while j < b.len() {
                    match (quote, b[j]) {
                        (None, b'"' | b'\'') => quote = Some(b[j]),
                        (Some(q), c) if c == q => quote = None,
                        (None, b'>') => break,
                        _ => {}
                    }
                    j += 1;
                }
                if b[j.saturating_sub(1)] != b'/' {
                    depth += 1;
                    if depth > MAX_XML_DEPTH {
                        // The line is counted only for the error.
                        return Err(Error::format(
                            path,
                            text[..i].matches('\n').count() + 1,
                            "urdf",
                            format!("elements nested more than {MAX_XML_DEPTH} deep; this is not a robot description"),
                        ));
                    }
                }
                i = j;
            }
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

/// The largest base speed (m/s), turn rate (rad/s), acceleration (m/s²,
/// rad/s²) and size (m) gundamq simulates: beyond them grid ticks vanish
/// and the physics loses f32 precision.
pub const MAX_SPEED: f64 = 50.0;
pub const MAX_TURN_RATE: f64 = 100.0;
pub const MAX_ACCELERATION: f64 = 1_000.0;
pub const MAX_SIZE: f64 = 100.0;

/// Refuses limits and kinematics past the sane bounds, naming the source.
pub(super) fn check_magnitudes(l: &Limits, s: &Sources, radius: f64, separation: f64, err: ErrFn) -> Result<()> {
    let checks = [
        (
            "linear.x.max_velocity",
            l.max_linear_speed,
            MAX_SPEED,
            s.max_linear_speed,
        ),
        (
            "angular.z.max_velocity",
            l.max_angular_speed,
            MAX_TURN_RATE,
            s.max_angular_speed,
        ),
        (
            "linear.x.max_acceleration",
            l.max_linear_acceleration,
            MAX_ACCELERATION,
            s.max_linear_acceleration,
        ),
        (
            "angular.z.max_acceleration",
            l.max_angular_acceleration,
            MAX_ACCELERATION,
            s.max_angular_acceleration,
        ),
        ("wheel radius", radius, MAX_SIZE, s.wheel_radius),
        ("wheel separation", separation, MAX_SIZE, s.wheel_separation),
    ];
    for (name, v, max, source) in checks {
        if !(v.is_finite() && v > 0.0 && v <= max) {
            return Err(err(
                name,
                format!("{v} (from the {source:?} source) is outside (0, {max}], the range gundamq simulates"),
            ));
        }
    }
    Ok(())
}
