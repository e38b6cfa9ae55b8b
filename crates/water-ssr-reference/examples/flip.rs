//! Mean FLIP of two PNG images of one size (the metric `water-ssr compare` reports for the
//! final image, over every pixel): `cargo run --release -p water-ssr-reference --example flip
//! -- REFERENCE.png TEST.png` prints it. The web test compares the browser's canvas with
//! `water-ssr render` through it.

use std::process::ExitCode;

use water_ssr::readback::Image;

fn load(path: &str) -> Result<Image<u8>, String> {
    let image = image::open(path).map_err(|e| format!("cannot read {path}: {e}"))?.to_rgba8();
    Ok(Image { width: image.width(), height: image.height(), data: image.into_raw() })
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [reference, test] = args.as_slice() else {
        eprintln!("usage: flip REFERENCE.png TEST.png");
        return ExitCode::from(2);
    };
    let result = load(reference)
        .and_then(|r| Ok((r, load(test)?)))
        .and_then(|(r, t)| water_ssr_reference::mean_flip_rgba8(&r, &t).map_err(|e| format!("{test}: {e}")));
    match result {
        Ok(flip) => {
            println!("{flip:.6}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
