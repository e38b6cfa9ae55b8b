//! The native winit event loop: creates the [`Viewer`] when the application resumes and
//! forwards events to it; the first error ends the loop and is returned by [`run`]. The web's
//! loop is in `web.rs`.

use anyhow::Context;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::WindowId;

use crate::viewer::{Flow, Viewer};
use crate::{no_display, ViewerOptions, ViewerScene};

struct App {
    args: ViewerOptions,
    scene: Option<ViewerScene>,
    viewer: Option<Viewer>,
    result: anyhow::Result<()>,
}

/// Opens the window and runs until it closes, `frames` are done or an error occurs.
pub fn run(args: ViewerOptions, scene: ViewerScene) -> anyhow::Result<()> {
    let event_loop = EventLoop::new().map_err(|e| no_display(&format!("no window system could be reached ({e})")))?;
    let mut app = App { args, scene: Some(scene), viewer: None, result: Ok(()) };
    event_loop.run_app(&mut app).context("the window event loop failed")?;
    app.result
}

impl App {
    /// Stops the loop, keeping the first error; the viewer writes its report either way.
    fn stop(&mut self, event_loop: &ActiveEventLoop, error: Option<anyhow::Error>) {
        let finished = self.viewer.as_mut().map_or(Ok(()), Viewer::finish);
        if self.result.is_ok() {
            self.result = match error {
                Some(e) => Err(e),
                None => finished,
            };
        }
        self.viewer = None;
        event_loop.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let Some(scene) = self.scene.take() else { return };
        let viewer =
            Viewer::open(event_loop, &self.args).and_then(|opened| pollster::block_on(Viewer::new(opened, self.args.clone(), scene)));
        match viewer {
            Ok(viewer) => self.viewer = Some(viewer),
            Err(e) => self.stop(event_loop, Some(e)),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(viewer) = &mut self.viewer else { return };
        match viewer.on_window_event(&event) {
            Ok(Flow::Continue) => {}
            Ok(Flow::Exit) => self.stop(event_loop, None),
            Err(e) => self.stop(event_loop, Some(e)),
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(viewer) = &self.viewer {
            viewer.about_to_wait(event_loop);
        }
    }

    fn exiting(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_some() {
            self.stop(event_loop, None);
        }
    }
}
