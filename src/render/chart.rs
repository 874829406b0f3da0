//! Plain SVG charts for reports: grouped bars and lines, with axes, ticks
//! and a legend. No plotting dependency: the charts are a few rectangles,
//! polylines and labels.

use super::escape;
use std::fmt::Write;

/// One named series of a chart.
pub struct Series<'a> {
    pub name: &'a str,
    pub colour: &'a str,
    pub dashed: bool,
    /// Bars: one value per category (`None` = no bar). Lines: `(x, y)` points.
    pub values: Vec<Option<f64>>,
    pub points: Vec<[f64; 2]>,
}

const W: f64 = 760.0;
const H: f64 = 420.0;
const LEFT: f64 = 60.0;
const RIGHT: f64 = 170.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

fn header(out: &mut String, title: &str, y_label: &str, y_max: f64) {
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif">"#
    );
    let _ = writeln!(out, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{}" y="24" font-size="15" text-anchor="middle">{}</text>"#,
        (LEFT + W - RIGHT) / 2.0,
        escape(title)
    );
    let (x0, y0, y1) = (LEFT, H - BOTTOM, TOP);
    for k in 0..=5 {
        let v = y_max * k as f64 / 5.0;
        let y = y0 - (y0 - y1) * k as f64 / 5.0;
        let _ = writeln!(
            out,
            r##"<line x1="{x0}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"##,
            W - RIGHT,
            x0 - 6.0,
            y + 4.0,
            trim(v)
        );
    }
    let _ = writeln!(
        out,
        r#"<line x1="{x0}" y1="{y0}" x2="{:.1}" y2="{y0}" stroke="black"/><line x1="{x0}" y1="{y0}" x2="{x0}" y2="{y1}" stroke="black"/>"#,
        W - RIGHT
    );
    let _ = writeln!(
        out,
        r#"<text x="16" y="{:.1}" font-size="12" transform="rotate(-90 16 {:.1})" text-anchor="middle">{}</text>"#,
        (y0 + y1) / 2.0,
        (y0 + y1) / 2.0,
        escape(y_label)
    );
}

fn trim(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 || v.abs() >= 10.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

fn legend(out: &mut String, series: &[Series]) {
    for (i, s) in series.iter().enumerate() {
        let y = TOP + 10.0 + 18.0 * i as f64;
        let x = W - RIGHT + 14.0;
        let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
        // A long name would run past the picture's edge in wide fonts
        // (DejaVu Sans, the PNGs'): squeeze it into the room there is.
        let room = RIGHT - 44.0 - 6.0;
        let fit = if s.name.chars().count() as f64 * 7.0 > room {
            format!(r#" textLength="{room}" lengthAdjust="spacingAndGlyphs""#)
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            r#"<line x1="{x}" y1="{y}" x2="{}" y2="{y}" stroke="{}" stroke-width="6"{dash}/><text x="{}" y="{}" font-size="12"{fit}>{}</text>"#,
            x + 24.0,
            s.colour,
            x + 30.0,
            y + 4.0,
            escape(s.name)
        );
    }
}

/// Grouped bars: one group per category, one bar per series.
pub fn bar_chart(title: &str, y_label: &str, y_max: f64, categories: &[&str], series: &[Series]) -> String {
    let mut out = String::new();
    header(&mut out, title, y_label, y_max);
    let (x0, y0, y1) = (LEFT, H - BOTTOM, TOP);
    let group = (W - RIGHT - x0) / categories.len().max(1) as f64;
    let bar = group * 0.8 / series.len().max(1) as f64;
    for (c, name) in categories.iter().enumerate() {
        let gx = x0 + group * c as f64 + group * 0.1;
        for (k, s) in series.iter().enumerate() {
            if let Some(Some(v)) = s.values.get(c) {
                let hgt = (y0 - y1) * (v / y_max).clamp(0.0, 1.0);
                let opacity = if s.dashed { r#" fill-opacity="0.55""# } else { "" };
                let _ = writeln!(
                    out,
                    r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{hgt:.1}" fill="{}"{opacity}><title>{} {}: {v:.3}</title></rect>"#,
                    gx + bar * k as f64,
                    y0 - hgt,
                    bar * 0.92,
                    s.colour,
                    escape(name),
                    escape(s.name)
                );
            }
        }
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            x0 + group * (c as f64 + 0.5),
            y0 + 18.0,
            escape(name)
        );
    }
    legend(&mut out, series);
    out.push_str("</svg>\n");
    out
}

/// Lines over a numeric x axis from `x_min` to `x_max`.
pub fn line_chart(title: &str, x_label: &str, y_label: &str, x: [f64; 2], y_max: f64, series: &[Series]) -> String {
    let mut out = String::new();
    header(&mut out, title, y_label, y_max);
    let (x0, y0, y1, x1) = (LEFT, H - BOTTOM, TOP, W - RIGHT);
    let span = (x[1] - x[0]).max(1e-12);
    let px = |v: f64| x0 + (x1 - x0) * (v - x[0]) / span;
    let py = |v: f64| y0 - (y0 - y1) * (v / y_max).clamp(0.0, 1.0);
    for k in 0..=5 {
        let v = x[0] + span * k as f64 / 5.0;
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"#,
            px(v),
            y0 + 16.0,
            trim(v)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
        (x0 + x1) / 2.0,
        y0 + 40.0,
        escape(x_label)
    );
    for s in series {
        let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
        let pts: Vec<String> = s
            .points
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p[0]), py(p[1])))
            .collect();
        if !pts.is_empty() {
            let _ = writeln!(
                out,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"{dash}/>"#,
                pts.join(" "),
                s.colour
            );
        }
        if s.points.len() <= 12 {
            for p in &s.points {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{}"/>"#,
                    px(p[0]),
                    py(p[1]),
                    s.colour
                );
            }
        }
    }
    legend(&mut out, series);
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_scale_to_the_axis_and_lines_have_every_point() {
        let s = Series {
            name: "a",
            colour: "red",
            dashed: false,
            values: vec![Some(0.5), None, Some(1.0)],
            points: vec![[0.0, 0.0], [1.0, 1.0]],
        };
        let svg = bar_chart("t", "y", 1.0, &["x", "y", "z"], std::slice::from_ref(&s));
        // Two bars: half and full height of the 320-pixel plot.
        assert_eq!(svg.matches("<rect x=").count(), 2);
        assert!(
            svg.contains(r#"height="160.0""#) && svg.contains(r#"height="320.0""#),
            "{svg}"
        );
        let line = line_chart("t", "x", "y", [0.0, 1.0], 1.0, &[s]);
        assert!(line.contains("<polyline points=\"60.0,360.0 590.0,40.0\""), "{line}");
    }

    #[test]
    fn long_legend_names_are_fitted_inside_the_picture() {
        let series = |name| Series {
            name,
            colour: "red",
            dashed: false,
            values: vec![Some(0.5)],
            points: vec![],
        };
        let svg = bar_chart(
            "t",
            "y",
            1.0,
            &["x"],
            &[series("gundamq grid"), series("gundamq continuous")],
        );
        let texts: Vec<&str> = svg.lines().filter(|l| l.contains("stroke-width=\"6\"")).collect();
        assert!(!texts[0].contains("textLength"), "{}", texts[0]);
        // The text starts at W − RIGHT + 44 and is squeezed to end 6 px inside the edge.
        let start = W - RIGHT + 44.0;
        assert!(texts[1].contains(&format!(r#"x="{start}""#)), "{}", texts[1]);
        assert!(
            texts[1].contains(&format!(r#"textLength="{}""#, W - 6.0 - start)),
            "{}",
            texts[1]
        );
    }
}
