//! The water-ssr viewer in a web page: the same `water-ssr-viewer` as `water-ssr view`,
//! compiled for `wasm32-unknown-unknown` and run on the browser's WebGPU, or on WebGL2 where
//! the browser has no WebGPU (without Hi-Z and the exact hit test, which need compute and
//! storage buffers; the panel says so). `scripts/web.sh` builds it, runs
//! `wasm-bindgen --target web` and serves the page; `docs/web.md` says how.
//!
//! The page's URL query sets what `water-ssr view`'s options set, under the same names with
//! `_` for `-` ([`parse_query`]): `?frames=30&time=2&width=640&height=360&hide_panel=1` draws
//! 30 frames from t = 2 s at 640x360 CSS pixels without the panel, then stops, as
//! `water-ssr view --frames 30 --time 2 --width 640 --height 360 --hide-panel` does.

use water_ssr::passes::debug_view::DebugView;
use water_ssr_viewer::{SplitPreset, ViewerOptions};

/// The query keys, in the order the error message lists them.
pub const KEYS: [&str; 11] =
    ["frames", "time", "width", "height", "hide_panel", "debug_view", "split", "render_scale", "paused", "no_vsync", "log"];

/// What the page's query asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct PageOptions {
    /// The viewer's options.
    pub viewer: ViewerOptions,
    /// The most detailed `log` records sent to the console (`log=info`; warnings by default).
    pub log: log::LevelFilter,
}

/// Reads the URL query's `(key, value)` pairs into options; a key given twice takes the last
/// value. Unknown keys and bad values are refused with a message naming the key and what is
/// allowed, which the page shows.
pub fn parse_query(pairs: &[(String, String)]) -> Result<PageOptions, String> {
    let mut o = ViewerOptions::default();
    let mut log = log::LevelFilter::Warn;
    for (key, value) in pairs {
        let v = value.as_str();
        match key.as_str() {
            "frames" => o.frames = Some(number(key, v)?),
            "time" => o.time = number(key, v)?,
            "width" => {
                o.width = number(key, v)?;
                o.fixed_size = true;
            }
            "height" => {
                o.height = number(key, v)?;
                o.fixed_size = true;
            }
            "hide_panel" => o.hide_panel = flag(key, v)?,
            "paused" => o.paused = flag(key, v)?,
            "no_vsync" => o.no_vsync = flag(key, v)?,
            "render_scale" => o.render_scale = number(key, v)?,
            "debug_view" => {
                o.debug_view = DebugView::from_name(v).ok_or_else(|| {
                    let names: Vec<&str> = DebugView::ALL.iter().map(|v| v.name()).collect();
                    format!("debug_view={v} is not a debug view; one of: {}", names.join(", "))
                })?;
            }
            "split" => {
                let name = if v.is_empty() { "seed" } else { v };
                o.split = Some(SplitPreset::from_name(name).ok_or_else(|| {
                    let names: Vec<&str> = SplitPreset::ALL.iter().map(|p| p.name()).collect();
                    format!("split={v} is not a split preset; one of: {}", names.join(", "))
                })?);
            }
            "log" => log = v.parse().map_err(|_| format!("log={v} is not a log level; one of: off, error, warn, info, debug, trace"))?,
            _ => return Err(format!("unknown query key `{key}`; the keys are: {}", KEYS.join(", "))),
        }
    }
    o.check().map_err(|e| e.to_string())?;
    Ok(PageOptions { viewer: o, log })
}

fn number<T: std::str::FromStr>(key: &str, value: &str) -> Result<T, String> {
    value.trim().parse().map_err(|_| format!("{key}={value} is not a number"))
}

/// A boolean key: present alone, `1` or `true` is on; `0` or `false` is off.
fn flag(key: &str, value: &str) -> Result<bool, String> {
    match value {
        "" | "1" | "true" => Ok(true),
        "0" | "false" => Ok(false),
        _ => Err(format!("{key}={value} is not allowed: use {key}=1 or {key}=0")),
    }
}

#[cfg(target_arch = "wasm32")]
mod page {
    use wasm_bindgen::prelude::wasm_bindgen;
    use water_ssr_viewer::web;

    /// The page's entry point, run when the module loads.
    #[wasm_bindgen(start)]
    pub fn start() {
        let options = match super::parse_query(&web::query_pairs()) {
            Ok(o) => o,
            Err(e) => {
                web::init(log::LevelFilter::Warn);
                let message = format!("water-ssr: bad page address: {e}");
                log::error!("{message}");
                web::show_message(&message);
                return;
            }
        };
        web::init(options.log);
        let spec = water_ssr_viewer::ViewerScene {
            scene: water_ssr::Scene::default(),
            camera: water_ssr::Camera::default(),
            ssr: water_ssr::SsrSettings::default(),
        };
        // WebGPU where the browser gives an adapter, WebGL2 otherwise (docs/web.md, "WebGL2").
        web::start(options.viewer, spec);
    }

    /// A model file dropped on the page: its name and bytes. The page's script calls this.
    #[wasm_bindgen]
    pub fn drop_model(name: String, bytes: Vec<u8>) {
        web::drop_model(name, bytes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(query: &[(&str, &str)]) -> Result<PageOptions, String> {
        let pairs: Vec<(String, String)> = query.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        parse_query(&pairs)
    }

    #[test]
    fn an_empty_query_is_a_bare_water_ssr_view_following_the_page() {
        let o = parse(&[]).unwrap();
        assert_eq!(o.viewer, ViewerOptions::default());
        assert!(!o.viewer.fixed_size);
        assert_eq!(o.log, log::LevelFilter::Warn);
    }

    #[test]
    fn the_test_query_sets_what_the_cli_flags_set() {
        let o = parse(&[("frames", "30"), ("time", "-1.5"), ("width", "640"), ("height", "360"), ("hide_panel", "1"), ("split", "")])
            .unwrap()
            .viewer;
        let expected = ViewerOptions {
            frames: Some(30),
            time: -1.5,
            width: 640,
            height: 360,
            fixed_size: true,
            hide_panel: true,
            split: Some(SplitPreset::Seed),
            ..Default::default()
        };
        assert_eq!(o, expected);
        let o = parse(&[("debug_view", "hit-mask"), ("paused", "true"), ("no_vsync", "0"), ("log", "info")]).unwrap();
        assert_eq!(
            (o.viewer.debug_view, o.viewer.paused, o.viewer.no_vsync, o.log),
            (DebugView::HitMask, true, false, log::LevelFilter::Info)
        );
    }

    #[test]
    fn bad_queries_are_refused_naming_the_key() {
        for (query, expected) in [
            (&[("frames", "0")][..], "--frames"),
            (&[("frames", "x")], "frames=x"),
            (&[("width", "0")], "--width"),
            (&[("time", "inf")], "--time"),
            (&[("render_scale", "2")], "--render-scale"),
            (&[("hide_panel", "yes")], "hide_panel=yes"),
            (&[("debug_view", "nope")], "hit-mask"),
            (&[("split", "nope")], "no-refine"),
            (&[("log", "loud")], "log=loud"),
            (&[("fov", "40")], "unknown query key `fov`"),
        ] {
            let e = parse(query).unwrap_err();
            assert!(e.contains(expected), "{query:?}: {e}");
        }
    }
}
