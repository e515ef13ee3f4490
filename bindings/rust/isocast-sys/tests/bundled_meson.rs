//! The meson files as the `bundled` build reads them (build/meson.rs): the
//! project version, the library's source list and the version header, on the
//! repository's own files and on small inputs with a known answer.  (That the
//! header equals the one meson generates is checked by meson's rust-bundled
//! test, which has both.)
#[path = "../build/meson.rs"]
mod meson;

use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn the_repository_meson_build() {
    let text = read("meson.build");
    let v = meson::project_version(&text).unwrap();
    assert_eq!((v[0], v[1]), (isocast_sys::ISOCAST_VERSION_MAJOR, isocast_sys::ISOCAST_VERSION_MINOR));
    let sources = meson::library_sources(&text).unwrap();
    assert!(sources.iter().any(|s| s == "src/renderer.c"), "{sources:?}");
    for s in &sources {
        assert!(s.starts_with("src/") && s.ends_with(".c"), "{s}");
        assert!(root().join(s).is_file(), "meson.build lists {s}, which does not exist");
    }
    let mut unique = sources.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), sources.len(), "a file listed twice: {sources:?}");
}

#[test]
fn project_version_forms() {
    let m = "project('isocast', 'c',\n  version: '0.12.3',\n  license: 'MIT')\nx = files('a')\n";
    assert_eq!(meson::project_version(m), Ok([0, 12, 3]));
    assert_eq!(meson::project_version("project('p', version : '10.0.7')"), Ok([10, 0, 7]));
    assert!(meson::project_version("project('p', version: '1.2')").unwrap_err().contains("not X.Y.Z"));
    assert!(meson::project_version("project('p', 'c')\nv = version: '1.2.3'").is_err());
    assert!(meson::project_version("no project here").is_err());
}

#[test]
fn source_list_forms() {
    let m = "\
# isocast_sources = files('commented.c')
isocast_sources_extra = files('decoy.c')
isocast_sources = files(
  'src/a.c', 'src/b.c',   # a comment with 'quotes' and ) in it
  'src/c.c')
lib = library('isocast', isocast_sources)
";
    assert_eq!(meson::library_sources(m).unwrap(), ["src/a.c", "src/b.c", "src/c.c"]);
    assert!(meson::library_sources("lib = library('x', isocast_sources)").is_err());
    assert!(meson::library_sources("isocast_sources = files()").is_err());
}

#[test]
fn version_header_from_the_template() {
    let h = meson::version_header(&read("include/isocast/isocast_version.h.in"), [1, 23, 4]).unwrap();
    assert!(!h.contains('@'), "{h}");
    for line in [
        "#define ISOCAST_VERSION_MAJOR  1",
        "#define ISOCAST_VERSION_MINOR  23",
        "#define ISOCAST_VERSION_PATCH  4",
        "#define ISOCAST_VERSION_STRING \"1.23.4\"",
    ] {
        assert!(h.lines().any(|l| l == line), "no {line:?} in\n{h}");
    }
    let e =
        meson::version_header("#define A @ISOCAST_VERSION@\n#define B @ISOCAST_NEW_THING@\n", [0, 1, 0]).unwrap_err();
    assert!(e.contains("@ISOCAST_NEW_THING@"), "{e}");
    assert_eq!(meson::version_header("a@b.c and @lower@", [0, 1, 0]).unwrap(), "a@b.c and @lower@");
}
