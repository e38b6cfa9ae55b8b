//! Frame-time history: CPU frame intervals and per-pass GPU times, with FPS, and the graph
//! the panel draws from them.

use std::collections::VecDeque;

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};
use water_ssr::PassTimings;

/// Frames kept for the graph.
const HISTORY: usize = 240;

/// One frame's measurements.
#[derive(Debug, Clone, Default)]
pub struct FrameSample {
    /// Time since the previous frame started, ms.
    pub interval_ms: f64,
    /// GPU time per pass of side A (empty without timestamp queries).
    pub gpu_a: Vec<(&'static str, f64)>,
    /// GPU total of side B in split mode.
    pub gpu_b_total: Option<f64>,
}

/// The last [`HISTORY`] frames.
#[derive(Debug, Default)]
pub struct FrameStats {
    samples: VecDeque<FrameSample>,
}

impl FrameStats {
    /// Records a frame.
    pub fn push(&mut self, interval_ms: f64, a: Option<&PassTimings>, b: Option<&PassTimings>) {
        if self.samples.len() == HISTORY {
            self.samples.pop_front();
        }
        self.samples.push_back(FrameSample {
            interval_ms,
            gpu_a: a.map(|t| t.passes.clone()).unwrap_or_default(),
            gpu_b_total: b.map(PassTimings::total_ms),
        });
    }

    /// Frames per second over about the last second.
    pub fn fps(&self) -> Option<f64> {
        let mut total = 0.0;
        let mut n = 0;
        for s in self.samples.iter().rev() {
            total += s.interval_ms;
            n += 1;
            if total >= 1000.0 {
                break;
            }
        }
        (n > 0 && total > 0.0).then(|| 1000.0 * f64::from(n) / total)
    }

    /// Mean over the last `n` frames of each pass's GPU ms (side A), and of B's total.
    pub fn mean_gpu(&self, n: usize) -> (Vec<(&'static str, f64)>, Option<f64>) {
        let recent: Vec<&FrameSample> = self.samples.iter().rev().take(n).filter(|s| !s.gpu_a.is_empty()).collect();
        let Some(first) = recent.first() else { return (Vec::new(), None) };
        let k = recent.len() as f64;
        let passes =
            (0..first.gpu_a.len()).map(|i| (first.gpu_a[i].0, recent.iter().map(|s| s.gpu_a.get(i).map_or(0.0, |p| p.1)).sum::<f64>() / k));
        let b: Vec<f64> = recent.iter().filter_map(|s| s.gpu_b_total).collect();
        (passes.collect(), (!b.is_empty()).then(|| b.iter().sum::<f64>() / b.len() as f64))
    }

    /// Mean CPU frame interval over the last `n` frames, ms.
    pub fn mean_interval(&self, n: usize) -> Option<f64> {
        let v: Vec<f64> = self.samples.iter().rev().take(n).map(|s| s.interval_ms).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }

    /// Draws the history: stacked GPU pass bars per frame, the frame interval as a line.
    pub fn graph(&self, ui: &mut egui::Ui, height: f32) {
        let (rect, _) = ui.allocate_exact_size(Vec2::new(ui.available_width(), height), Sense::hover());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 2.0, Color32::from_gray(16));
        let top = self.samples.iter().map(|s| s.interval_ms.max(gpu_sum(s))).fold(1.0, f64::max) * 1.1;
        let y = |ms: f64| rect.bottom() - (ms / top) as f32 * rect.height();
        let dx = rect.width() / HISTORY as f32;
        let x0 = rect.right() - self.samples.len() as f32 * dx;
        for (i, s) in self.samples.iter().enumerate() {
            let x = x0 + i as f32 * dx;
            let mut base = 0.0;
            for (k, (_, ms)) in s.gpu_a.iter().enumerate() {
                let r = Rect::from_min_max(Pos2::new(x, y(base + ms)), Pos2::new(x + dx.max(1.0), y(base)));
                painter.rect_filled(r, 0.0, pass_color(k));
                base += ms;
            }
        }
        let line: Vec<Pos2> =
            self.samples.iter().enumerate().map(|(i, s)| Pos2::new(x0 + (i as f32 + 0.5) * dx, y(s.interval_ms))).collect();
        painter.add(egui::Shape::line(line, Stroke::new(1.0, Color32::WHITE)));
        painter.text(
            rect.left_top() + Vec2::new(4.0, 2.0),
            egui::Align2::LEFT_TOP,
            format!("{top:.1} ms"),
            egui::FontId::monospace(10.0),
            Color32::GRAY,
        );
    }
}

fn gpu_sum(s: &FrameSample) -> f64 {
    s.gpu_a.iter().map(|p| p.1).sum()
}

/// The graph colour of pass number `k`.
pub fn pass_color(k: usize) -> Color32 {
    const COLORS: [Color32; 6] = [
        Color32::from_rgb(230, 159, 0),
        Color32::from_rgb(86, 180, 233),
        Color32::from_rgb(0, 158, 115),
        Color32::from_rgb(0, 114, 178),
        Color32::from_rgb(213, 94, 0),
        Color32::from_rgb(204, 121, 167),
    ];
    COLORS[k % COLORS.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fps_and_means_follow_the_samples() {
        let mut s = FrameStats::default();
        assert_eq!(s.fps(), None);
        let t = PassTimings { passes: vec![("boat", 1.0), ("water", 3.0)], starts_ms: vec![0.0, 1.5], span_ms: 4.5 };
        for _ in 0..100 {
            s.push(20.0, Some(&t), None);
        }
        assert!((s.fps().unwrap() - 50.0).abs() < 1e-9);
        let (passes, b) = s.mean_gpu(10);
        assert_eq!(passes, vec![("boat", 1.0), ("water", 3.0)]);
        assert_eq!(b, None);
        s.push(40.0, Some(&t), Some(&t));
        assert_eq!(s.mean_gpu(1).1, Some(4.0));
        assert_eq!(s.mean_interval(2), Some(30.0));
        for _ in 0..1000 {
            s.push(1.0, None, None);
        }
        assert_eq!(s.samples.len(), HISTORY);
        assert_eq!(s.mean_gpu(10), (Vec::new(), None), "no timestamps: no GPU times");
    }
}
