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
    /// Only SVG is drawn.
    #[error("--plot {0}: the plot is written as SVG; give a path ending in .svg")]
    NotSvg(String),
    /// The drawing backend failed.
    #[error("--plot {path}: {message}")]
    Draw {
        /// The file.
        path: String,
        /// What the backend said.
        message: String,
    },
}

/// Refuses a `--plot` path that does not end in `.svg`, before anything is rendered.
pub fn check_plot_path(path: &Path) -> Result<(), PlotError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => Ok(()),
        _ => Err(PlotError::NotSvg(path.display().to_string())),
    }
}

/// Draws median frame time against resolution (megapixels), one line per method and trace
/// resolution, to the SVG file `path` ([`check_plot_path`]).
pub fn plot(path: &Path, runs: &[Run], adapter: &str) -> Result<(), PlotError> {
    let shown = path.display().to_string();
    let fail = |e: &dyn std::fmt::Display| PlotError::Draw { path: shown.clone(), message: e.to_string() };
    let mpix = |r: &Run| f64::from(r.width) * f64::from(r.height) / 1e6;
    let x_max = runs.iter().map(mpix).fold(0.0, f64::max) * 1.1;
    let y_max = runs.iter().map(|r| r.frame.median).fold(0.0, f64::max) * 1.1;
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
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
