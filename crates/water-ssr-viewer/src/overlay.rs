//! What egui draws over the 3D viewport: the A/B divider and labels, the debug view's
//! legend, status messages and the help overlay.

use egui::{Align2, Color32, FontId, Id, Order, Pos2, Rect, Sense, Stroke, Vec2};
use water_ssr::passes::debug_view::DebugView;
use water_ssr::{HitValidation, SsrSettings, TraceMethod};

use crate::keys::{OTHER_CONTROLS, SHORTCUTS};
use crate::panel::PanelState;

/// Draws the overlays over `viewport` (egui points) in the root `ui`.
pub fn show(ui: &mut egui::Ui, panel: &mut PanelState, viewport: Rect, status: Option<&str>) {
    let ctx = ui.ctx().clone();
    let ctx = &ctx;
    if viewport.is_positive() {
        if panel.split {
            divider(ui, panel, viewport);
        }
        let painter = ctx.layer_painter(egui::LayerId::new(Order::Foreground, Id::unique("viewport_labels")));
        let mut y = viewport.bottom() - 6.0;
        let wrap = (viewport.width() - 18.0).max(40.0);
        for line in [status.map(str::to_owned), (panel.view != DebugView::Final).then(|| legend(panel.view))].into_iter().flatten() {
            let r = label(&painter, Pos2::new(viewport.left() + 6.0, y), Align2::LEFT_BOTTOM, &line, wrap);
            y = r.top() - 4.0;
        }
    }
    if panel.help {
        help(ctx, &mut panel.help);
    }
}

/// Whether `point` (egui points) is on the A/B divider as the last UI pass placed it.
pub fn on_divider(ctx: &egui::Context, point: Pos2, split: bool) -> bool {
    split && ctx.data(|d| d.get_temp::<Rect>(Id::unique("ab_divider_rect"))).is_some_and(|r| r.contains(point))
}

fn legend(view: DebugView) -> String {
    format!("{}: {}", view.name(), view.description())
}

/// Text on a dark box, so it reads over any image.
fn label(painter: &egui::Painter, at: Pos2, align: Align2, text: &str, wrap: f32) -> Rect {
    let galley = painter.layout(text.to_owned(), FontId::proportional(13.0), Color32::WHITE, wrap);
    let rect = align.anchor_size(at, galley.size()).expand(3.0);
    painter.rect_filled(rect, 3.0, Color32::from_black_alpha(170));
    painter.galley(rect.min + Vec2::splat(3.0), galley, Color32::WHITE);
    rect
}

/// Short description of a side's tracing settings.
pub fn describe(s: &SsrSettings) -> String {
    if !s.enabled {
        return "SSR off".into();
    }
    let trace = match s.method {
        TraceMethod::Linear => {
            let refine = if s.refine { format!("+ {} binary-search steps", s.refine_steps) } else { "no binary search".into() };
            format!("linear, {} steps of {} m {refine}", s.max_steps, s.step_size)
        }
        TraceMethod::Dda => format!("dda, stride {} px, thickness {} m", s.stride, s.thickness),
        TraceMethod::HiZ => format!("hiz, thickness {} m", s.thickness),
    };
    if s.validation == HitValidation::off() {
        trace + ", no validation"
    } else {
        trace
    }
}

/// The A/B divider and the side labels. The viewer drags the divider itself, from window
/// events, as it drags the camera (see [`on_divider`]): egui sees the pointer only once per
/// frame, which at a few frames per second misses where a quick drag started.
fn divider(ui: &mut egui::Ui, panel: &PanelState, viewport: Rect) {
    let ctx = ui.ctx().clone();
    let x = viewport.left() + panel.divider.clamp(0.0, 1.0) * viewport.width();
    let grab = Rect::from_x_y_ranges(x - 5.0..=x + 5.0, viewport.y_range());
    let response = ui.interact(grab, Id::unique("ab_divider"), Sense::hover()).on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
    ctx.data_mut(|d| d.insert_temp(Id::unique("ab_divider_rect"), grab));
    let width = if response.hovered() { 3.0 } else { 1.5 };
    ui.painter().vline(x, viewport.y_range(), Stroke::new(width, Color32::WHITE));
    let painter = ctx.layer_painter(egui::LayerId::new(Order::Foreground, Id::unique("ab_labels")));
    let top = viewport.top() + 6.0;
    let wrap = (viewport.width() - 18.0).max(40.0);
    let a = label(&painter, Pos2::new(viewport.left() + 6.0, top), Align2::LEFT_TOP, &format!("A: {}", describe(&panel.ssr)), wrap);
    label(
        &painter,
        Pos2::new(viewport.right() - 6.0, a.bottom() + 4.0),
        Align2::RIGHT_TOP,
        &format!("B: {}", describe(&panel.ssr_b)),
        wrap,
    );
}

/// Every key and mouse control, from the tables the input handling uses.
fn help(ctx: &egui::Context, open: &mut bool) {
    // The whole list where it fits (about a row height per line); small windows scroll it.
    let rows = (SHORTCUTS.len() + OTHER_CONTROLS.len()) as f32;
    let height = (rows * 24.0).min(ctx.content_rect().height() - 60.0).max(80.0);
    let window = egui::Window::new("Keys and mouse")
        .open(open)
        .collapsible(false)
        .resizable(false)
        .vscroll(true)
        .default_height(height)
        .max_height(height);
    window.anchor(Align2::CENTER_CENTER, Vec2::ZERO).show(ctx, help_grid);
}

fn help_grid(ui: &mut egui::Ui) {
    egui::Grid::new("help_keys").striped(true).show(ui, |ui| {
        for (_, key, _, text) in SHORTCUTS {
            ui.strong(*key);
            ui.label(*text);
            ui.end_row();
        }
        for (input, text) in OTHER_CONTROLS {
            ui.strong(*input);
            ui.label(*text);
            ui.end_row();
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_are_described_by_what_differs() {
        let a = SsrSettings { method: TraceMethod::Linear, ..SsrSettings::default() };
        assert_eq!(describe(&SsrSettings { enabled: false, ..a.clone() }), "SSR off");
        assert!(describe(&SsrSettings { refine: false, ..a.clone() }).contains("no binary search"));
        assert!(describe(&a).starts_with("linear") && describe(&a).contains("+ 8 binary-search steps"));
        assert_eq!(describe(&SsrSettings::default()), "hiz, thickness 0.8 m");
        assert!(describe(&SsrSettings::seed()).ends_with(", no validation"));
        assert!(describe(&SsrSettings { method: TraceMethod::Dda, ..a }).starts_with("dda, stride 1 px"));
    }

    #[test]
    fn the_divider_is_found_where_it_was_drawn() {
        let ctx = egui::Context::default();
        let mut panel = PanelState::new(&water_ssr::Scene::default(), SsrSettings::default(), 50.0);
        panel.split = true;
        panel.divider = 0.25;
        let viewport = Rect::from_min_size(Pos2::ZERO, Vec2::new(400.0, 300.0));
        let input = egui::RawInput { screen_rect: Some(viewport), ..Default::default() };
        ctx.run_ui(input, |ui| show(ui, &mut panel, viewport, None)).textures_delta.clear();
        assert!(on_divider(&ctx, Pos2::new(101.0, 20.0), true), "the camera leaves the divider alone");
        assert!(!on_divider(&ctx, Pos2::new(120.0, 20.0), true), "elsewhere the camera drags");
        assert!(!on_divider(&ctx, Pos2::new(101.0, 20.0), false), "no divider without the split");
    }

    #[test]
    fn the_help_lists_every_shortcut() {
        let ctx = egui::Context::default();
        let mut panel = PanelState::new(&water_ssr::Scene::default(), SsrSettings::default(), 50.0);
        panel.help = true;
        panel.visible = false;
        let input = egui::RawInput { screen_rect: Some(Rect::from_min_size(Pos2::ZERO, Vec2::new(1200.0, 1200.0))), ..Default::default() };
        // The window and its scroll area are sized over the first passes.
        let viewport = Rect::from_min_size(Pos2::ZERO, Vec2::new(1200.0, 1200.0));
        for _ in 0..3 {
            ctx.run_ui(input.clone(), |ui| show(ui, &mut panel, viewport, None)).textures_delta.clear();
        }
        let mut out = ctx.run_ui(input, |ui| show(ui, &mut panel, viewport, None));
        out.textures_delta.clear();
        let mut texts = Vec::new();
        fn walk(s: &egui::Shape, out: &mut Vec<String>) {
            match s {
                egui::Shape::Text(t) => out.push(t.galley.text().to_owned()),
                egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
                _ => {}
            }
        }
        out.shapes.iter().for_each(|c| walk(&c.shape, &mut texts));
        for (_, key, _, text) in SHORTCUTS {
            assert!(texts.iter().any(|t| t == key) && texts.iter().any(|t| t == text), "help lacks {key}: {text}");
        }
        for (input, _) in OTHER_CONTROLS {
            assert!(texts.iter().any(|t| t == input), "help lacks {input}");
        }
    }
}
