// Finds libisocast, accepting only the ABI these declarations were written for.
//
//  1. ISOCAST_LIB_DIR: a directory holding libisocast.so (e.g. a meson build
//     directory).  Linked from there, with an rpath to it so that the test and
//     example binaries run without LD_LIBRARY_PATH.
//  2. Otherwise pkg-config (the binary: $PKG_CONFIG or `pkg-config`), version
//     >= 0.1 and < 0.2.  PKG_CONFIG_PATH=<meson build>/meson-uninstalled picks
//     isocast-uninstalled.pc; for an uninstalled library an rpath is added too.
//
// No crates: the pkg-config lookup is three runs of the binary.
//
// With the `bundled` feature none of that: build/bundled.rs compiles the C
// sources of this repository into a static library (the cc crate).
//
// Metadata for the build scripts of dependants: DEP_ISOCAST_LIB_DIR,
// DEP_ISOCAST_INCLUDE (a path list) and, when an rpath is wanted,
// DEP_ISOCAST_RPATH -- cargo passes rustc-link-arg only to this package's own
// targets, so a dependant that wants the rpath for its tests and examples
// emits it itself from DEP_ISOCAST_RPATH (the isocast crate does).

// With `bundled`, main() uses only pkg_config_binary() and fail() of this file.
#![cfg_attr(feature = "bundled", allow(dead_code))]

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

const MAJOR: u32 = 0;
const MINOR: u32 = 1;

#[cfg(feature = "bundled")]
#[path = "build/bundled.rs"]
mod bundled;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=build");
    for var in ["ISOCAST_LIB_DIR", "PKG_CONFIG", "PKG_CONFIG_PATH", "PKG_CONFIG_LIBDIR", "PKG_CONFIG_SYSROOT_DIR"] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    #[cfg(feature = "bundled")]
    bundled::build(MAJOR, MINOR);
    #[cfg(not(feature = "bundled"))]
    match env::var_os("ISOCAST_LIB_DIR") {
        Some(dir) if !dir.is_empty() => from_lib_dir(Path::new(&dir)),
        _ => from_pkg_config(),
    }
}

fn from_lib_dir(dir: &Path) {
    if !dir.is_absolute() {
        fail(&format!(
            "ISOCAST_LIB_DIR={} is relative; give an absolute path (build scripts run in {})",
            dir.display(),
            env::current_dir().map(|d| d.display().to_string()).unwrap_or_default()
        ));
    }
    let dylib = format!("{}isocast{}", env::consts::DLL_PREFIX, env::consts::DLL_SUFFIX);
    if !dir.join(&dylib).exists() {
        fail(&format!(
            "ISOCAST_LIB_DIR={} holds no {dylib}: run `meson compile -C {}` first",
            dir.display(),
            dir.display()
        ));
    }
    let dir = &dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    // Re-link when the library is rebuilt.
    println!("cargo:rerun-if-changed={}", dir.join(&dylib).display());
    link(dir, true);
    // The headers next to a meson build: the generated isocast_version.h is
    // under <build>/include, the rest under the source tree's include/.
    let mut includes = vec![dir.join("include")];
    let src_include = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").unwrap()).join("../../../include");
    if src_include.join("isocast/isocast.h").exists() {
        includes.push(src_include.canonicalize().unwrap_or(src_include));
    }
    let joined = env::join_paths(&includes).unwrap();
    println!("cargo:include={}", joined.to_string_lossy());
}

fn from_pkg_config() {
    let version = pkg_config(&["--modversion", "isocast"]);
    let version = version.trim();
    let mut parts = version.split('.').map(|p| p.parse::<u32>().ok());
    let (major, minor) = (parts.next().flatten(), parts.next().flatten());
    if major != Some(MAJOR) || !minor.is_some_and(|m| m >= MINOR) {
        fail(&format!(
            "pkg-config found isocast {version}, but these bindings need >= {MAJOR}.{MINOR} and < {MAJOR}.{}",
            MINOR + 1
        ));
    }
    // Only -L and -l are wanted: Libs.private (static linking) is not used.
    let libs = pkg_config(&["--libs", "isocast"]);
    let uninstalled =
        Command::new(pkg_config_binary()).args(["--uninstalled", "isocast"]).status().is_ok_and(|s| s.success());
    let mut dirs = Vec::new();
    for flag in libs.split_whitespace() {
        if let Some(d) = flag.strip_prefix("-L") {
            dirs.push(PathBuf::from(d));
        } else if let Some(l) = flag.strip_prefix("-l") {
            if l != "isocast" {
                println!("cargo:rustc-link-lib={l}");
            }
        }
    }
    for d in &dirs {
        println!("cargo:rustc-link-search=native={}", d.display());
    }
    link_lib();
    if uninstalled {
        for d in &dirs {
            rpath(d);
        }
    }
    if let Some(d) = dirs.first() {
        lib_dir(d);
    }
    let cflags = pkg_config(&["--cflags-only-I", "isocast"]);
    let includes: Vec<&str> = cflags.split_whitespace().filter_map(|f| f.strip_prefix("-I")).collect();
    if !includes.is_empty() {
        let joined = env::join_paths(includes).unwrap();
        println!("cargo:include={}", joined.to_string_lossy());
    }
}

fn link(dir: &Path, with_rpath: bool) {
    println!("cargo:rustc-link-search=native={}", dir.display());
    link_lib();
    if with_rpath {
        rpath(dir);
    }
    lib_dir(dir);
}

/// DEP_ISOCAST_LIB_DIR for dependants, ISOCAST_SYS_LIB_DIR for this crate's tests.
fn lib_dir(dir: &Path) {
    println!("cargo:lib_dir={}", dir.display());
    println!("cargo:rustc-env=ISOCAST_SYS_LIB_DIR={}", dir.display());
}

fn link_lib() {
    println!("cargo:rustc-link-lib=dylib=isocast");
}

/// An rpath for this package's tests, and DEP_ISOCAST_RPATH so that
/// dependants' build scripts can add it for their own test and example binaries.
fn rpath(dir: &Path) {
    let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os != "windows" {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{}", dir.display());
        println!("cargo:rpath={}", dir.display());
    }
}

fn pkg_config_binary() -> String {
    env::var("PKG_CONFIG").ok().filter(|s| !s.is_empty()).unwrap_or_else(|| "pkg-config".into())
}

fn pkg_config(args: &[&str]) -> String {
    let bin = pkg_config_binary();
    let out = Command::new(&bin)
        .args(args)
        .output()
        .unwrap_or_else(|e| fail(&format!("cannot run `{bin}` ({e}); install pkg-config or set ISOCAST_LIB_DIR")));
    if !out.status.success() {
        fail(&format!(
            "`{bin} {}` failed: {}\nset PKG_CONFIG_PATH (e.g. <meson build>/meson-uninstalled) or ISOCAST_LIB_DIR",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    String::from_utf8(out.stdout).unwrap_or_else(|_| fail(&format!("`{bin}` printed non-UTF-8 output")))
}

fn fail(msg: &str) -> ! {
    eprintln!("isocast-sys: {msg}");
    panic!("libisocast not found: {msg}");
}
