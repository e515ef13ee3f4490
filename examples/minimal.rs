//! minimal.rs - the smallest complete isocast program in Rust: generate a
//! volume, build its index, render one frame and save it as a PNG.  The same
//! calls as minimal.c, so the two write identical PNGs (meson's rust-example
//! and rust-bundled tests compare them pixel for pixel).
//!
//! From bindings/rust, linked to a meson build or compiling the C sources:
//!
//!     ISOCAST_LIB_DIR=$PWD/../../build cargo run --example minimal [out.png]
//!     cargo run --features bundled --example minimal [out.png]
//!
//! (default out.png: minimal_rs.png)
//!
//! Every call returns a Result; an Error carries the status name and the
//! library's message for the failure.
use isocast::{Generator, Index, Param, Renderer, Volume};
use std::process::ExitCode;

/// Adds what failed to an error, like minimal.c's failed().
fn step<T>(what: &str, r: isocast::Result<T>) -> Result<T, String> {
    r.map_err(|e| format!("{what}: {}: {}", e.name, e.message))
}

fn run(path: &str) -> Result<(), String> {
    // The classic 64^3 Marschner-Lobb test signal; its suggested isovalue
    // (0.5) becomes the renderer's default, so no Isovalue is set below.
    let volume = step(
        "generate",
        Volume::generate(Generator::MarschnerLobb, [64, 64, 64], 0),
    )?;
    let index = step("index", Index::build(&volume, 0, 0))?; // 0, 0: defaults
    let mut r = step("renderer", Renderer::new(&index))?;
    step("width", r.set_int(Param::ImageWidth, 512))?;
    step("height", r.set_int(Param::ImageHeight, 512))?;
    step("camera", r.set_orbit(60.0, 30.0, 1.0))?;
    step("render", r.render_simple())?;
    step(path, r.write_png(path))?;
    // Children retain their parents, so the handles may drop in any order.
    Ok(())
}

fn main() -> ExitCode {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "minimal_rs.png".to_string());
    match run(&path) {
        Ok(()) => {
            println!("wrote {path}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("isocast-minimal: {e}");
            ExitCode::FAILURE
        }
    }
}
