// The `bundled` feature: compiles the C library from the repository's sources
// with the cc crate into a static archive in OUT_DIR, the way meson builds it
// (C99, _XOPEN_SOURCE=700, -O3, NDEBUG, pthreads), and links libpng,
// zlib, libm and pthreads from the system.
//
// Nothing of the sources is copied here: the version header is made in
// OUT_DIR from include/isocast/isocast_version.h.in and the version of the
// root meson.build, and the source list is the root meson.build's
// `isocast_sources`, so the crate follows the meson build as files come and
// go (build/meson.rs reads them).
#[path = "meson.rs"]
mod meson;

use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

pub fn build(major: u32, minor: u32) {
    if env::var_os("ISOCAST_LIB_DIR").is_some_and(|d| !d.is_empty()) {
        println!("cargo:warning=isocast-sys: the `bundled` feature is on, so ISOCAST_LIB_DIR is not used");
    }
    let root = source_root();
    let meson_build = read(&root.join("meson.build"));
    let version = meson::project_version(&meson_build).unwrap_or_else(|e| super::fail(&format!("bundled: {e}")));
    if version[0] != major || version[1] != minor {
        super::fail(&format!(
            "bundled: the sources are isocast {}.{}.{}, but these bindings need >= {major}.{minor} and < {major}.{}",
            version[0],
            version[1],
            version[2],
            minor + 1
        ));
    }

    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let gen_include = out.join("include");
    write_version_header(&root, &gen_include.join("isocast").join("isocast_version.h"), version);

    let sources = sources(&root, &meson_build);
    let mut build = cc::Build::new();
    build
        .files(&sources)
        .include(&gen_include)
        .include(root.join("include"))
        .include(root.join("src"))
        .std("c99")
        .opt_level(3) // meson's release build; independent of the Rust profile
        .define("_XOPEN_SOURCE", "700")
        .define("ISOCAST_STATIC", None) // ISOCAST_API empty: linked statically
        .define("NDEBUG", None)
        .flag_if_supported("-fvisibility=hidden")
        .flag_if_supported("-pthread");
    // The warnings meson adds (warning_level=3 plus the project's list).
    for w in ["-Wpedantic", "-Wshadow", "-Wstrict-prototypes", "-Wmissing-prototypes", "-Wno-unused-function"] {
        build.flag_if_supported(w);
    }
    let system = system_libs();
    for dir in &system.include_dirs {
        build.include(dir);
    }
    build.compile("isocast"); // libisocast.a in OUT_DIR, linked statically

    for dir in &system.link_dirs {
        println!("cargo:rustc-link-search=native={}", dir.display());
    }
    for lib in system.libs.iter().map(String::as_str).chain(["m", "pthread"]) {
        println!("cargo:rustc-link-lib={lib}");
    }

    // Re-run when the sources, the headers, the source list or the version change.
    for p in ["src", "include/isocast", "meson.build"] {
        println!("cargo:rerun-if-changed={}", root.join(p).display());
    }
    // For dependants (DEP_ISOCAST_INCLUDE, DEP_ISOCAST_STATIC) and for this
    // crate's tests (the archive whose symbols drift.rs checks).
    let joined = env::join_paths([gen_include, root.join("include")]).unwrap();
    println!("cargo:include={}", joined.to_string_lossy());
    println!("cargo:static=1");
    let archive = out.join("libisocast.a");
    println!("cargo:rustc-env=ISOCAST_SYS_STATIC_LIB={}", archive.display());
}

/// The repository root: isocast-sys sits in bindings/rust/isocast-sys.
fn source_root() -> PathBuf {
    let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").unwrap());
    let root = manifest.join("../../..");
    if !root.join("include/isocast/isocast.h").is_file() || !root.join("meson.build").is_file() {
        super::fail(&format!(
            "bundled: no isocast sources at {} (expected include/isocast/isocast.h and meson.build): the \
             `bundled` feature builds the C library from the repository that holds this crate",
            root.display()
        ));
    }
    root.canonicalize().unwrap_or(root)
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| super::fail(&format!("bundled: cannot read {}: {e}", path.display())))
}

/// include/isocast/isocast_version.h.in configured as meson does, into OUT_DIR.
fn write_version_header(root: &Path, dest: &Path, v: [u32; 3]) {
    let text = meson::version_header(&read(&root.join("include/isocast/isocast_version.h.in")), v)
        .unwrap_or_else(|e| super::fail(&format!("bundled: {e}")));
    fs::create_dir_all(dest.parent().unwrap()).unwrap();
    fs::write(dest, text).unwrap_or_else(|e| super::fail(&format!("bundled: cannot write {}: {e}", dest.display())));
}

/// The C files of the library: meson.build's `isocast_sources = files(...)`.
fn sources(root: &Path, meson_build: &str) -> Vec<PathBuf> {
    let files: Vec<PathBuf> = meson::library_sources(meson_build)
        .unwrap_or_else(|e| super::fail(&format!("bundled: {e}")))
        .into_iter()
        .map(|f| root.join(f))
        .collect();
    for f in &files {
        if !f.is_file() {
            super::fail(&format!("bundled: meson.build lists {}, which does not exist", f.display()));
        }
    }
    files
}

/// libpng and zlib: from the pkg-config binary when it knows them, else
/// plain -lpng -lz with the compiler's default paths.
struct SystemLibs {
    include_dirs: Vec<PathBuf>,
    link_dirs: Vec<PathBuf>,
    libs: Vec<String>,
}

fn system_libs() -> SystemLibs {
    let bin = super::pkg_config_binary();
    let query = |args: &[&str]| -> Option<String> {
        let out = Command::new(&bin).args(args).output().ok()?;
        out.status.success().then(|| String::from_utf8_lossy(&out.stdout).into_owned())
    };
    let (Some(cflags), Some(libs)) = (query(&["--cflags", "libpng", "zlib"]), query(&["--libs", "libpng", "zlib"]))
    else {
        println!("cargo:warning=isocast-sys: pkg-config does not know libpng and zlib; linking -lpng -lz");
        return SystemLibs { include_dirs: Vec::new(), link_dirs: Vec::new(), libs: vec!["png".into(), "z".into()] };
    };
    let mut s = SystemLibs { include_dirs: Vec::new(), link_dirs: Vec::new(), libs: Vec::new() };
    for f in cflags.split_whitespace() {
        if let Some(d) = f.strip_prefix("-I") {
            s.include_dirs.push(d.into());
        }
    }
    for f in libs.split_whitespace() {
        if let Some(d) = f.strip_prefix("-L") {
            s.link_dirs.push(d.into());
        } else if let Some(l) = f.strip_prefix("-l") {
            s.libs.push(l.into());
        }
    }
    s
}
