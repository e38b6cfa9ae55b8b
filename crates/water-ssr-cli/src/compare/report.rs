//! Results of `compare`: one row per case and method, printed as a table, written as JSON
//! and as the Markdown report (docs/quality.md).

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use water_ssr_reference::heatmap::class_color;
use water_ssr_reference::{FallbackEffect, HitClass, Metrics, MetricsConfig};

/// The command that regenerates docs/quality.md, from the repository root.
pub const DOCS_COMMAND: &str = "WGPU_BACKEND=vulkan cargo run --release -p water-ssr-cli -- compare --suite all --method all \
--width 640 --height 360 --json docs/quality/results.json --out-dir docs/quality --report docs/quality.md --force";

/// One case judged for one method.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Case name.
    pub case: String,
    /// Method name.
    pub method: &'static str,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// The figures.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// What the fallback changed against the same frame without it (methods with a
    /// fallback only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fallback: Option<FallbackEffect>,
    /// Mean depth (or pyramid) fetches per visible water pixel.
    pub fetches_mean: f64,
    /// 99th percentile of the fetches per visible water pixel.
    pub fetches_p99: f64,
    /// Wall time of the reference render, ms.
    pub reference_ms: f64,
    /// GPU time of the frame, ms.
    pub gpu_ms: f64,
    /// How `gpu_ms` was measured: `timestamps` (GPU timestamp queries, all passes) or
    /// `wall` (submit to readback on the CPU clock).
    pub gpu_ms_source: &'static str,
    /// Heat-map file name, when written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heat_map: Option<String>,
}

/// One progress line.
pub fn progress_line(index: usize, total: usize, row: &Row) -> String {
    let m = &row.metrics;
    format!(
        "[{index}/{total}] {:<18} {:<17} IoU {:.3}  false {:.3}  missed {:.3} (avoidable {:.3})  FLIP hits {:.3}  fetches {:.1} (p99 {:.0})  | reference {:.0} ms, GPU {:.1} ms ({})",
        row.case,
        row.method,
        m.iou,
        m.false_hit_rate,
        m.missed_hit_rate,
        m.avoidable_miss_rate,
        m.flip_hits,
        row.fetches_mean,
        row.fetches_p99,
        row.reference_ms,
        row.gpu_ms,
        row.gpu_ms_source
    )
}

/// The results as a Markdown table.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| case | method | hit IoU | false-hit rate | missed-hit rate | avoidable misses | unavoidable misses | FLIP (reflection) | FLIP (hit px) | PSNR (reflection) | FLIP (final) | PSNR (final) | fetches mean | fetches p99 | water px | true hits | fallback filled | fallback made wrong | reference ms | GPU ms |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} dB | {:.3} | {:.1} dB | {:.1} | {:.0} | {} | {} | {} | {} | {:.0} | {:.1} |",
            r.case,
            r.method,
            m.iou,
            m.false_hit_rate,
            m.missed_hit_rate,
            m.avoidable_miss_rate,
            m.unavoidable_miss_rate,
            m.flip_mean,
            m.flip_hits,
            m.psnr,
            m.flip_final,
            m.psnr_final,
            r.fetches_mean,
            r.fetches_p99,
            m.water_pixels,
            m.truth_hits,
            r.fallback.map_or("-".to_owned(), |f| format!("{} of {}", f.filled, f.unavoidable_misses)),
            r.fallback.map_or("-".to_owned(), |f| f.made_wrong.to_string()),
            r.reference_ms,
            r.gpu_ms
        );
    }
    s
}

/// What the report needs besides the rows.
pub struct ReportInfo<'a> {
    /// Adapter description.
    pub adapter: String,
    /// The command line of this run.
    pub invocation: String,
    /// `(case name, description)` in order.
    pub cases: Vec<(&'a str, &'a str)>,
    /// `(method name, description)`.
    pub methods: Vec<(&'static str, &'static str)>,
    /// SSR settings, formatted.
    pub ssr: String,
    /// Tolerances.
    pub config: MetricsConfig,
    /// Heat-map folder as the report should link it.
    pub image_dir: String,
}

/// The Markdown report.
pub fn markdown(rows: &[Row], info: &ReportInfo<'_>) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "# Reflection quality against the ray-traced reference\n\n\
         Regenerate this file (and `docs/quality/`) from the repository root with one command:\n\n\
         ```sh\n{DOCS_COMMAND}\n```\n\n\
         This run: `{}` on {}; SSR settings: {}.\n\n",
        info.invocation, info.adapter, info.ssr
    );
    s += &method_section(info);
    s += "## Results\n\n";
    s += &table(rows);
    let _ = write!(
        s,
        "\n`reference ms` is the CPU ray tracer's wall time on this machine (all cores); `GPU ms` is {} (on a software \
         adapter such as llvmpipe, CPU time of the rasteriser: not a GPU figure).\n\n",
        match rows.first().map(|r| r.gpu_ms_source) {
            Some("timestamps") => "the frame's GPU time from timestamp queries (all passes)",
            _ => "the frame's wall time from submit to readback",
        }
    );
    s += &heat_map_section(rows, info);
    s
}

fn method_section(info: &ReportInfo<'_>) -> String {
    let mut s = String::from("## Methods\n\n");
    for (name, description) in &info.methods {
        let _ = writeln!(s, "- `{name}`: {description}.");
    }
    let c = info.config;
    let _ = write!(
        s,
        "\n## What is measured\n\n\
         The reference (`crates/water-ssr-reference`) ray traces the same scene, camera, waves and shading: one ray through \
         each pixel centre (where the GPU rasterises); the water is the GPU's own displaced grid triangles (each rest vertex \
         moved by the same Gerstner sum, the normal evaluated at the barycentrically interpolated rest position, as the \
         fragment shader does; only triangles in the view frustum are kept; flat water is the exact plane); water behind the \
         hull's clip cap is skipped; at each water point the reflected ray is cast against the boat's triangles (parry3d BVH) \
         and shaded as the boat pass shades it, seen from the water point, or takes the sky along the ray. The reflected ray \
         sees only the boat and the sky, as SSR does. The reference agrees with the GPU's planar mirror on flat water \
         (hit-mask IoU >= 0.98, tested) and, with SSR off, with the GPU's water, boat and sky colours (tested).\n\n\
         All figures are over the pixels that both images show as water:\n\n\
         - **hit IoU**: intersection over union of the reflection-hit masks (truth: the reflected ray hits the boat; GPU: \
         reflection coverage > 0.5).\n\
         - **false-hit rate**: the fraction of the GPU's hits that are wrong: the truth sees the sky there, or the GPU's hit \
         distance is off by more than {} m + {}% of the true distance.\n\
         - **missed-hit rate**: the fraction of the true hits where the GPU shows the sky.\n\
         - **avoidable / unavoidable misses**: the true hits the GPU misses or places at the wrong distance, as fractions \
         of the true hits, split by whether the depth buffer holds the true hit point. Unavoidable: it is off screen, \
         behind nearer geometry, seen from its other side, or between the pixel centres of a silhouette (the centre of \
         its pixel sees past the boat); the JSON's `unsampled_miss_rate` is that last share alone.\n\
         - **FLIP / PSNR (reflection)**: the reflected colour before the reflectivity weight (boat where hit, else the sky \
         along the reflected ray; both images use the same sky, so only the SSR differs), sRGB, mean FLIP (nv-flip, {:.1} \
         pixels per degree) and PSNR (capped at 100 dB) over all judged pixels; **FLIP (hit px)** is the mean FLIP over \
         the pixels where either image shows a hit, where the SSR's errors are.\n\
         - **FLIP / PSNR (final)**: the same over the final images.\n\
         - **fallback filled / made wrong** (methods with a fallback): the same frame is also rendered without the \
         fallback; *filled* counts its unavoidable misses (or wrong distances) that the fallback made right hits, of all \
         of them; *made wrong* counts the pixels right without the fallback (a right hit, or sky on both) that are wrong \
         with it.\n\n",
        c.distance_tolerance,
        c.distance_tolerance_rel * 100.0,
        c.pixels_per_degree
    );
    s
}

fn heat_map_section(rows: &[Row], info: &ReportInfo<'_>) -> String {
    let legend = [
        (HitClass::Hit, "green", "both hit the boat"),
        (HitClass::BothSky, "dark blue", "both reflect the sky"),
        (HitClass::FalseHit, "red", "false hit (the truth reflects the sky)"),
        (HitClass::WrongDistance, "orange", "hit at the wrong distance"),
        (HitClass::Missed, "cyan", "missed hit"),
    ];
    let legend: Vec<String> = legend
        .iter()
        .map(|(c, name, what)| {
            let [r, g, b] = class_color(*c);
            format!("{name} (`#{r:02x}{g:02x}{b:02x}`) {what}")
        })
        .collect();
    let mut s = format!(
        "## Heat maps\n\n\
         Each picture: top left the reference, top right the GPU frame; bottom left the reflection layer's FLIP error \
         (magma: black 0, yellow 1); bottom right the hit classes: {}. Missed and wrong-distance pixels are drawn at \
         half brightness where they are unavoidable (the true hit point is off screen, hidden, or between the pixel \
         centres of a silhouette: the depth buffer holds no sample of it). Pixels not judged (not water in both) are \
         the reference, darkened.\n\n",
        legend.join(", ")
    );
    for (name, description) in &info.cases {
        let _ = write!(s, "### {name}\n\n{description}\n\n");
        for row in rows.iter().filter(|r| r.case == *name) {
            if let Some(file) = &row.heat_map {
                let _ = write!(s, "![{name}, {}]({}/{file})\n\n", row.method, info.image_dir);
            }
        }
    }
    s
}

/// How the report at `report` should link files in `dir`: relative when `dir` is inside the
/// report's folder, else the absolute path.
pub fn link_dir(report: &Path, dir: &Path) -> String {
    let parent = report.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let (Ok(parent), Ok(dir)) = (parent.canonicalize(), dir.canonicalize()) else {
        return dir.display().to_string();
    };
    match dir.strip_prefix(&parent) {
        Ok(rel) if rel.as_os_str().is_empty() => ".".into(),
        Ok(rel) => rel.display().to_string(),
        Err(_) => dir.display().to_string(),
    }
}
