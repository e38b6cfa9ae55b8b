//! `bench`'s files beside the JSON: a Chrome trace of every timed frame and a plot of frame
//! time against resolution.

use std::path::Path;

use plotters::prelude::*;
use serde_json::{json, Value};

use super::Run;

/// Gap left between frames laid end to end on the trace's timeline, microseconds.
const FRAME_GAP_US: f64 = 100.0;

/// The runs' timed frames as a Chrome trace (`chrome://tracing`, Perfetto): one track per
/// run, each frame and each pass a complete event. GPU clocks are not the CPU's, so the
/// frames of a run are laid end to end, [`FRAME_GAP_US`] apart, each pass at its offset from
/// its frame's first pass.
pub fn chrome_trace(runs: &[Run]) -> Value {
    let mut events = Vec::new();
    for (tid, run) in runs.iter().enumerate() {
        let name = format!("{} {}x{} {} {}", run.method, run.width, run.height, run.trace_res, run.fallback);
        events.push(json!({"name": "thread_name", "ph": "M", "pid": 1, "tid": tid, "args": {"name": name}}));
        let mut t = 0.0;
        for (i, frame) in run.timeline.iter().enumerate() {
            let dur = frame.span_ms * 1e3;
            events
                .push(json!({"name": "frame", "cat": "frame", "ph": "X", "pid": 1, "tid": tid, "ts": t, "dur": dur, "args": {"frame": i}}));
            for ((pass, ms), start) in frame.passes.iter().zip(&frame.starts_ms) {
                events.push(json!({"name": pass, "cat": "pass", "ph": "X", "pid": 1, "tid": tid, "ts": t + start * 1e3, "dur": ms * 1e3}));
            }
            t += dur + FRAME_GAP_US;
        }
    }
    json!({"traceEvents": events, "displayTimeUnit": "ms"})
}

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Neither of the formats drawn.
    #[error("--plot {0}: the plot is drawn as PNG or SVG; give a path ending in .png or .svg")]
    UnknownFormat(String),
    /// The drawing backend or the PNG encoder failed.
    #[error("--plot {path}: {message}")]
    Draw {
        /// The file.
        path: String,
        /// What the backend said.
        message: String,
    },
}

/// The plot's file formats, by the path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotFormat {
    /// A raster image, for pages and viewers that show no SVG.
    Png,
    /// A vector image.
    Svg,
}

/// The plot's size in pixels.
const PLOT_SIZE: (u32, u32) = (900, 560);

/// The format `path` names, or why it names none, before anything is rendered.
pub fn check_plot_path(path: &Path) -> Result<PlotFormat, PlotError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("png") => Ok(PlotFormat::Png),
        Some("svg") => Ok(PlotFormat::Svg),
        _ => Err(PlotError::UnknownFormat(path.display().to_string())),
    }
}

/// Draws median frame time against resolution (megapixels), one line per method and trace
/// resolution, to `path` as PNG or SVG by its extension ([`check_plot_path`]).
pub fn plot(path: &Path, runs: &[Run], adapter: &str) -> Result<(), PlotError> {
    let shown = path.display().to_string();
    let fail = |e: &dyn std::fmt::Display| PlotError::Draw { path: shown.clone(), message: e.to_string() };
    register_font().map_err(|e| fail(&e))?;
    match check_plot_path(path)? {
        PlotFormat::Svg => draw(SVGBackend::new(path, PLOT_SIZE).into_drawing_area(), runs, adapter).map_err(|e| fail(&e)),
        PlotFormat::Png => {
            let mut rgb = vec![0u8; PLOT_SIZE.0 as usize * PLOT_SIZE.1 as usize * 3];
            draw(BitMapBackend::with_buffer(&mut rgb, PLOT_SIZE).into_drawing_area(), runs, adapter).map_err(|e| fail(&e))?;
            let image = image::RgbImage::from_raw(PLOT_SIZE.0, PLOT_SIZE.1, rgb).ok_or_else(|| fail(&"the plot's buffer"))?;
            image.save_with_format(path, image::ImageFormat::Png).map_err(|e| fail(&e))
        }
    }
}

/// The plot's typeface: egui's own embedded Ubuntu Light, so that the PNG's text needs no
/// system fonts (a CI machine may have none).
fn register_font() -> Result<(), String> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| "egui's embedded font did not load".to_string())
}

/// The plot on any of plotters' drawing areas.
fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, runs: &[Run], adapter: &str) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| e.to_string();
    let mpix = |r: &Run| f64::from(r.width) * f64::from(r.height) / 1e6;
    let x_max = runs.iter().map(mpix).fold(0.0, f64::max) * 1.1;
    let y_max = runs.iter().map(|r| r.frame.median).fold(0.0, f64::max) * 1.1;
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("water-ssr bench: median frame time ({adapter})"), ("sans-serif", 20))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..x_max.max(0.1), 0.0..y_max.max(1.0))
        .map_err(|e| fail(&e))?;
    chart.configure_mesh().x_desc("megapixels").y_desc("frame, median ms").draw().map_err(|e| fail(&e))?;
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in runs {
        let fallback = if r.fallback == water_ssr::Fallback::None.name() { String::new() } else { format!(", {}", r.fallback) };
        let key = format!("{} ({}{fallback})", r.method, r.trace_res);
        let point = (mpix(r), r.frame.median);
        match series.iter_mut().find(|(k, _)| *k == key) {
            Some((_, points)) => points.push(point),
            None => series.push((key, vec![point])),
        }
    }
    for (i, (key, mut points)) in series.into_iter().enumerate() {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
            .map_err(|e| fail(&e))?
            .label(key)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(points.into_iter().map(|p| Circle::new(p, 4, color.filled()))).map_err(|e| fail(&e))?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::Stats;

    fn run(method: &'static str, width: u32, height: u32, median: f64) -> Run {
        Run {
            method,
            width,
            height,
            trace_res: "full",
            fallback: "none",
            default: method == "hiz",
            frame: Stats::of(&[median]),
            passes: Default::default(),
            between_passes: None,
            fetches_mean: 1.0,
            fetches_p99: 2.0,
            trace_vs_linear: None,
            timeline: Vec::new(),
        }
    }

    #[test]
    fn a_png_plot_draws_its_lines_and_text_without_system_fonts() {
        let runs =
            [run("linear", 640, 360, 200.0), run("linear", 1280, 720, 800.0), run("hiz", 640, 360, 80.0), run("hiz", 1280, 720, 260.0)];
        let path = std::env::temp_dir().join(format!("water-ssr-plot-{}.png", std::process::id()));
        plot(&path, &runs, "test adapter").unwrap();
        let image = image::open(&path).unwrap().to_rgb8();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(image.dimensions(), PLOT_SIZE);
        // Two line colours (Palette99's first two) over white: each line and its markers,
        // two pixels wide, measured 1243 pixels.
        let count = |want: RGBColor| image.pixels().filter(|p| p.0 == [want.0, want.1, want.2]).count();
        let (first, second) = (Palette99::pick(0).to_rgba(), Palette99::pick(1).to_rgba());
        let lines = [RGBColor(first.0, first.1, first.2), RGBColor(second.0, second.1, second.2)];
        for color in lines {
            assert!(count(color) > 1000, "a line and its markers in {color:?}: {} pixels", count(color));
        }
        // The caption's band holds only the caption's text: measured 694 dark pixels there.
        let caption = image.enumerate_pixels().filter(|(_, y, p)| *y < 36 && p.0.iter().all(|&c| c < 80)).count();
        assert!(caption > 500, "the caption drawn in the embedded font: {caption} dark pixels");
    }

    #[test]
    fn plot_formats_follow_the_extension() {
        assert_eq!(check_plot_path(Path::new("a/b.PNG")).unwrap(), PlotFormat::Png);
        assert_eq!(check_plot_path(Path::new("b.svg")).unwrap(), PlotFormat::Svg);
        let e = check_plot_path(Path::new("b.jpg")).unwrap_err().to_string();
        assert!(e.contains("b.jpg") && e.contains(".png") && e.contains(".svg"), "{e}");
    }
}
