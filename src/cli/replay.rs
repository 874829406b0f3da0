//! `gundamq replay`: recorded timelines as one self-contained HTML page.

use anyhow::{bail, Context};
use clap::Args;
use gundamq::io::write_file_atomic;
use gundamq::replay::gif::{write_gif, GifOptions};
use gundamq::replay::{file, html};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// Timeline files (`compare --record` writes them under OUT/episodes/); several play side by
    /// side on one clock.
    #[arg(required = true, value_name = "FILE.timeline")]
    pub files: Vec<PathBuf>,
    /// Write the viewer page here: one HTML file that works offline (open `OUT.html#t=12.5` to
    /// start at 12.5 s).
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<PathBuf>,
    /// The page's title [default: the first timeline's scenario].
    #[arg(long)]
    pub title: Option<String>,
    /// Write an animated GIF of the (one) timeline here, for documents.
    #[arg(long, value_name = "OUT.gif")]
    pub gif: Option<PathBuf>,
    /// Write the (one) timeline as MCAP here, with Foxglove's schemas (opens in Foxglove, beside ROS 2
    /// bags).
    #[arg(long, value_name = "OUT.mcap")]
    pub mcap: Option<PathBuf>,
    /// The GIF's frames per second.
    #[arg(long, default_value_t = GifOptions::default().fps)]
    pub fps: f64,
    /// Simulated seconds per second of GIF.
    #[arg(long, default_value_t = GifOptions::default().speed)]
    pub speed: f64,
    /// The GIF world's longer side, px.
    #[arg(long, default_value_t = GifOptions::default().extent)]
    pub size: f64,
}

pub fn run(args: ReplayArgs) -> anyhow::Result<()> {
    if args.html.is_none() && args.gif.is_none() && args.mcap.is_none() {
        bail!("nothing to write: give --html OUT.html, --gif OUT.gif or --mcap OUT.mcap");
    }
    if (args.gif.is_some() || args.mcap.is_some()) && args.files.len() > 1 {
        bail!("--gif and --mcap take one timeline; give one file (the HTML page plays several side by side)");
    }
    let timelines = args
        .files
        .iter()
        .map(|f| file::read(f))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(out) = &args.gif {
        let opts = GifOptions {
            fps: args.fps,
            speed: args.speed,
            extent: args.size,
        };
        let mut bytes = Vec::new();
        let frames = write_gif(&timelines[0], opts, &mut bytes)?;
        write_file_atomic(out, &bytes).with_context(|| format!("writing {}", out.display()))?;
        outln!("{}: {frames} frames, {} KB", out.display(), bytes.len() / 1024)?;
    }
    if let Some(out) = &args.mcap {
        let bytes = gundamq::replay::mcap::to_mcap(&timelines[0])?;
        write_file_atomic(out, &bytes).with_context(|| format!("writing {}", out.display()))?;
        outln!("{}: {} KB", out.display(), bytes.len() / 1024)?;
    }
    let Some(out) = &args.html else {
        return Ok(());
    };
    let title = args.title.clone().unwrap_or_else(|| {
        let first = &timelines[0].header;
        format!("gundamq replay · {}", first.scenario)
    });
    let refs: Vec<_> = timelines.iter().collect();
    let page = html::page(&title, &refs);
    write_file_atomic(out, page.as_bytes()).with_context(|| format!("writing {}", out.display()))?;
    outln!(
        "{}: {} timeline{} ({:.1} s), {} KB",
        out.display(),
        timelines.len(),
        if timelines.len() == 1 { "" } else { "s" },
        timelines.iter().map(|t| t.duration()).fold(0.0, f64::max),
        page.len() / 1024
    )?;
    Ok(())
}
