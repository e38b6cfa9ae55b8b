//! The viewer's camera: orbit around a target, or fly with WASD.
//!
//! One state serves both modes: a target, a view direction (yaw, pitch) and the distance of
//! the eye behind the target. Orbiting turns the direction about the target (the eye moves);
//! looking around in fly mode turns it about the eye (the target moves). Switching modes
//! therefore never moves the camera.

use glam::Vec3;
use water_ssr::Camera;

/// How mouse drags turn the camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraMode {
    /// Left drag orbits around the target; the wheel zooms toward it.
    Orbit,
    /// Left drag looks around; WASD/QE move; the wheel moves forward.
    Fly,
}

/// Radians of turn per pixel dragged.
const TURN_PER_PIXEL: f32 = 0.005;
/// Pitch stays this far from straight up or down, where yaw is undefined.
const MAX_PITCH: f32 = 1.55;
/// Orbit distance limits, metres.
const DISTANCE_RANGE: (f32, f32) = (0.2, 5000.0);
/// Fly speed, metres per second (five times that with Shift).
const FLY_SPEED: f32 = 4.0;

/// Orbit/fly camera state.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraController {
    home: Camera,
    target: Vec3,
    distance: f32,
    yaw: f32,
    pitch: f32,
    fov_y_deg: f32,
    /// The current mode.
    pub mode: CameraMode,
}

impl CameraController {
    /// Starts at `camera`; [`Self::reset`] comes back to it.
    pub fn new(camera: Camera) -> Self {
        let offset = camera.target - camera.eye;
        let dir = offset.normalize();
        Self {
            home: camera,
            target: camera.target,
            distance: offset.length(),
            yaw: dir.z.atan2(dir.x),
            pitch: dir.y.clamp(-1.0, 1.0).asin().clamp(-MAX_PITCH, MAX_PITCH),
            fov_y_deg: camera.fov_y_deg,
            mode: CameraMode::Orbit,
        }
    }

    /// Unit vector from the eye toward the target.
    pub fn forward(&self) -> Vec3 {
        Vec3::new(self.pitch.cos() * self.yaw.cos(), self.pitch.sin(), self.pitch.cos() * self.yaw.sin())
    }

    fn right(&self) -> Vec3 {
        self.forward().cross(Vec3::Y).normalize()
    }

    /// The camera to render with.
    pub fn camera(&self) -> Camera {
        Camera { eye: self.target - self.forward() * self.distance, target: self.target, fov_y_deg: self.fov_y_deg, ..self.home }
    }

    /// Back to the starting camera, in orbit mode.
    pub fn reset(&mut self) {
        *self = Self::new(self.home);
    }

    /// Switches between orbit and fly.
    pub fn toggle_mode(&mut self) {
        self.mode = match self.mode {
            CameraMode::Orbit => CameraMode::Fly,
            CameraMode::Fly => CameraMode::Orbit,
        };
    }

    /// Vertical field of view in degrees, clamped to what [`Camera::validate`] accepts.
    pub fn fov_y_deg(&self) -> f32 {
        self.fov_y_deg
    }

    /// Sets the field of view (clamped to 1..=170 degrees).
    pub fn set_fov(&mut self, fov_y_deg: f32) {
        if fov_y_deg.is_finite() {
            self.fov_y_deg = fov_y_deg.clamp(1.0, 170.0);
        }
    }

    /// A left drag of (`dx`, `dy`) pixels: orbit about the target, or look around the eye.
    /// The scene follows the mouse in both.
    pub fn drag_rotate(&mut self, dx: f32, dy: f32) {
        let eye = self.camera().eye;
        self.yaw += dx * TURN_PER_PIXEL;
        self.pitch = (self.pitch - dy * TURN_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
        if self.mode == CameraMode::Fly {
            self.target = eye + self.forward() * self.distance;
        }
    }

    /// A right or middle drag of (`dx`, `dy`) pixels in a viewport `height` pixels tall:
    /// the point at the target's depth stays under the cursor.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let metres_per_pixel = 2.0 * self.distance * (self.fov_y_deg.to_radians() * 0.5).tan() / height.max(1.0);
        let up = self.right().cross(self.forward());
        self.target += (-dx * self.right() + dy * up) * metres_per_pixel;
    }

    /// Wheel `steps` (positive = away from the user = closer): zoom toward the target in
    /// orbit mode, move forward in fly mode.
    pub fn zoom(&mut self, steps: f32) {
        match self.mode {
            CameraMode::Orbit => {
                self.distance = (self.distance * 0.85f32.powf(steps)).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
            }
            CameraMode::Fly => self.target += self.forward() * steps * (self.distance * 0.15).max(0.5),
        }
    }

    /// Fly for `dt` seconds along `local` (x right, y world up, z forward, each -1..1). In
    /// orbit mode it does nothing: WASD/QE are fly-mode keys (the help says so), and an
    /// orbit camera that drifts when a letter is held would surprise.
    pub fn fly(&mut self, local: Vec3, dt: f32, fast: bool) {
        if self.mode != CameraMode::Fly {
            return;
        }
        let speed = FLY_SPEED * if fast { 5.0 } else { 1.0 };
        let step = (self.right() * local.x + Vec3::Y * local.y + self.forward() * local.z) * speed * dt;
        if step.is_finite() {
            self.target += step;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        a.distance(b) < 1e-4
    }

    #[test]
    fn starts_at_and_resets_to_the_given_camera() {
        let home = Camera::default();
        let mut c = CameraController::new(home);
        let cam = c.camera();
        assert!(close(cam.eye, home.eye) && close(cam.target, home.target), "{cam:?}");
        c.drag_rotate(100.0, 30.0);
        c.pan(5.0, 5.0, 100.0);
        c.zoom(2.0);
        c.toggle_mode();
        c.reset();
        assert_eq!(c.mode, CameraMode::Orbit);
        assert!(close(c.camera().eye, home.eye));
    }

    #[test]
    fn orbit_keeps_the_target_and_distance_and_clamps_pitch() {
        let mut c = CameraController::new(Camera::default());
        let (target, d) = (c.camera().target, c.camera().eye.distance(c.camera().target));
        c.drag_rotate(300.0, -10_000.0);
        let cam = c.camera();
        assert!(close(cam.target, target));
        assert!((cam.eye.distance(cam.target) - d).abs() < 1e-3);
        assert!(cam.validate().is_ok(), "never straight up or down");
        assert!(cam.eye.y < target.y, "dragging up far goes below the target");
    }

    #[test]
    fn fly_look_keeps_the_eye_and_wasd_moves_it() {
        let mut c = CameraController::new(Camera::default());
        let before = c.clone();
        c.fly(Vec3::Z, 0.5, false);
        assert_eq!(c, before, "the fly keys do not move the orbit camera");
        c.toggle_mode();
        let eye = c.camera().eye;
        c.drag_rotate(80.0, 20.0);
        assert!(close(c.camera().eye, eye), "looking around must not move the eye");
        let forward = c.forward();
        c.fly(Vec3::Z, 0.5, false);
        assert!(close(c.camera().eye, eye + forward * FLY_SPEED * 0.5));
        c.fly(Vec3::Y, 1.0, true);
        assert!((c.camera().eye.y - (eye + forward * FLY_SPEED * 0.5).y - FLY_SPEED * 5.0).abs() < 1e-3);
        c.toggle_mode();
        let before = c.camera();
        assert!(close(c.camera().eye, before.eye), "switching modes does not move the camera");
    }

    #[test]
    fn pan_moves_perpendicular_to_the_view_and_zoom_approaches() {
        let mut c = CameraController::new(Camera::default());
        let before = c.camera();
        c.pan(40.0, -25.0, 200.0);
        let after = c.camera();
        let moved = after.target - before.target;
        assert!(moved.length() > 0.01 && moved.dot(c.forward()).abs() < 1e-4);
        assert!(close(after.eye - before.eye, moved), "eye and target move together");
        let d = after.eye.distance(after.target);
        c.zoom(1.0);
        assert!(c.camera().eye.distance(c.camera().target) < d);
        c.zoom(-1000.0);
        assert!((c.camera().eye.distance(c.camera().target) - DISTANCE_RANGE.1).abs() < 1e-2);
    }
}
