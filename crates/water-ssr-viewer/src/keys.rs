//! Keyboard shortcuts and mouse controls. The help overlay (F1) is generated from these
//! tables, so it lists every key the viewer handles.

use winit::keyboard::KeyCode;

/// What a shortcut does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Show or hide the help overlay.
    Help,
    /// Show or hide the settings panel.
    TogglePanel,
    /// Close the viewer.
    Quit,
    /// Save the window to a new PNG.
    Screenshot,
    /// Switch between orbit and fly cameras.
    ToggleFly,
    /// Back to the starting camera.
    ResetCamera,
    /// Print the camera to standard output as the options that place it.
    PrintCamera,
    /// Vertical sync on or off.
    ToggleVsync,
    /// Pause or resume the animation.
    TogglePause,
    /// Split-screen A/B on or off.
    ToggleSplit,
    /// Show the debug view with this index in `DebugView::ALL`.
    DebugView(usize),
}

/// Single-press shortcuts: key, its label, what it does.
pub const SHORTCUTS: &[(KeyCode, &str, Action, &str)] = &[
    (KeyCode::F1, "F1", Action::Help, "show or hide this help"),
    (KeyCode::KeyH, "H", Action::TogglePanel, "hide or show the settings panel"),
    (KeyCode::Escape, "Esc", Action::Quit, "quit (first closes an open menu or this help)"),
    (KeyCode::F12, "F12", Action::Screenshot, "save a screenshot to a new PNG in the current folder"),
    (KeyCode::KeyF, "F", Action::ToggleFly, "switch between orbit and fly camera"),
    (KeyCode::KeyR, "R", Action::ResetCamera, "reset the camera"),
    (KeyCode::KeyC, "C", Action::PrintCamera, "print the camera as --eye --target --fov options for `render`"),
    (KeyCode::KeyV, "V", Action::ToggleVsync, "vertical sync on / off"),
    (KeyCode::Space, "Space", Action::TogglePause, "pause / resume the animation"),
    (KeyCode::KeyB, "B", Action::ToggleSplit, "split-screen A/B comparison on / off"),
    (KeyCode::Digit1, "1", Action::DebugView(0), "debug view: final image"),
    (KeyCode::Digit2, "2", Action::DebugView(1), "debug view: reflection only"),
    (KeyCode::Digit3, "3", Action::DebugView(2), "debug view: hit mask"),
    (KeyCode::Digit4, "4", Action::DebugView(3), "debug view: coverage"),
    (KeyCode::Digit5, "5", Action::DebugView(4), "debug view: fetch heat map"),
    (KeyCode::Digit6, "6", Action::DebugView(5), "debug view: hit distance"),
    (KeyCode::Digit7, "7", Action::DebugView(6), "debug view: depth"),
    (KeyCode::Digit8, "8", Action::DebugView(7), "debug view: normals"),
    (KeyCode::Digit9, "9", Action::DebugView(8), "debug view: depth pyramid"),
    (KeyCode::Digit0, "0", Action::DebugView(9), "debug view: probe of the planar fallback"),
];

/// Keys held to fly (fly mode): key, label, direction (x right, y up, z forward).
pub const FLY_KEYS: &[(KeyCode, &str, [f32; 3])] = &[
    (KeyCode::KeyW, "W", [0.0, 0.0, 1.0]),
    (KeyCode::KeyS, "S", [0.0, 0.0, -1.0]),
    (KeyCode::KeyA, "A", [-1.0, 0.0, 0.0]),
    (KeyCode::KeyD, "D", [1.0, 0.0, 0.0]),
    (KeyCode::KeyE, "E", [0.0, 1.0, 0.0]),
    (KeyCode::KeyQ, "Q", [0.0, -1.0, 0.0]),
];

/// The other lines of the help: input, what it does.
pub const OTHER_CONTROLS: &[(&str, &str)] = &[
    ("W A S D", "fly forward, left, back, right (fly mode)"),
    ("Q / E", "fly down / up (fly mode)"),
    ("Shift", "fly five times faster"),
    ("Left drag", "orbit around the target (fly mode: look around)"),
    ("Right or middle drag", "pan"),
    ("Wheel", "zoom (fly mode: move forward)"),
    ("Drag the divider", "move the A/B split"),
];

/// The shortcut bound to `key`.
pub fn action_for(key: KeyCode) -> Option<Action> {
    SHORTCUTS.iter().find(|s| s.0 == key).map(|s| s.2)
}

/// The fly direction of a held `key`.
pub fn fly_direction(key: KeyCode) -> Option<glam::Vec3> {
    FLY_KEYS.iter().find(|k| k.0 == key).map(|k| glam::Vec3::from(k.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_every_fly_key_is_in_the_help() {
        let mut codes: Vec<KeyCode> = SHORTCUTS.iter().map(|s| s.0).chain(FLY_KEYS.iter().map(|k| k.0)).collect();
        let n = codes.len();
        codes.sort_by_key(|c| format!("{c:?}"));
        codes.dedup();
        assert_eq!(codes.len(), n, "a key is bound twice");
        let help: String = OTHER_CONTROLS.iter().map(|c| c.0).collect::<Vec<_>>().join(" ");
        for (_, label, _) in FLY_KEYS {
            assert!(help.split([' ', '/']).any(|w| w == *label), "{label} is missing from the help");
        }
        assert_eq!(action_for(KeyCode::Escape), Some(Action::Quit));
        assert_eq!(fly_direction(KeyCode::KeyW), Some(glam::Vec3::Z));
        assert_eq!(action_for(KeyCode::KeyW), None);
    }

    #[test]
    fn digit_keys_cover_every_debug_view_in_order() {
        use water_ssr::passes::debug_view::DebugView;
        let views: Vec<usize> = SHORTCUTS.iter().filter_map(|s| if let Action::DebugView(i) = s.2 { Some(i) } else { None }).collect();
        assert_eq!(views, (0..DebugView::ALL.len()).collect::<Vec<_>>());
        for (_, _, action, text) in SHORTCUTS {
            if let Action::DebugView(i) = action {
                let words = DebugView::ALL[*i].name().replace('-', " ");
                let first = words.split(' ').next().unwrap();
                assert!(text.contains(first), "`{text}` does not describe {:?}", DebugView::ALL[*i]);
            }
        }
    }

    #[test]
    fn the_issue_keys_are_bound() {
        for (key, action) in [
            (KeyCode::F12, Action::Screenshot),
            (KeyCode::KeyH, Action::TogglePanel),
            (KeyCode::Escape, Action::Quit),
            (KeyCode::F1, Action::Help),
        ] {
            assert_eq!(action_for(key), Some(action));
        }
    }
}
