//! WGSL sources. WGSL has no includes, so each pass's module is its file appended to the
//! shared files it needs.

/// Shared camera, light and UV helpers.
pub const COMMON: &str = include_str!("../shaders/common.wgsl");
/// The Gerstner wave sum.
pub const GERSTNER: &str = include_str!("../shaders/gerstner.wgsl");
/// The boat pass (and the water-clip cap).
pub const BOAT: &str = include_str!("../shaders/boat.wgsl");
/// The skybox pass.
pub const SKY: &str = include_str!("../shaders/sky.wgsl");
/// The water + SSR pass.
pub const WATER: &str = include_str!("../shaders/water.wgsl");

/// The debug-view pass.
pub const DEBUG_VIEW: &str = include_str!("../shaders/debug_view.wgsl");

/// Complete module source of the boat pass.
pub fn boat_module() -> String {
    [COMMON, BOAT].concat()
}

/// Complete module source of the sky pass.
pub fn sky_module() -> String {
    [COMMON, SKY].concat()
}

/// Complete module source of the water pass.
pub fn water_module() -> String {
    [COMMON, GERSTNER, WATER].concat()
}

/// Complete module source of the debug-view pass.
pub fn debug_view_module() -> String {
    [COMMON, DEBUG_VIEW].concat()
}

/// Every complete module, with its name, for validation.
pub fn all_modules() -> Vec<(&'static str, String)> {
    vec![("boat", boat_module()), ("sky", sky_module()), ("water", water_module()), ("debug_view", debug_view_module())]
}
