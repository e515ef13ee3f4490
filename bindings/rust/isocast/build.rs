// isocast-sys links libisocast; cargo gives its rustc-link-arg (the rpath to
// a library that is not installed) only to isocast-sys's own targets, so this
// package repeats it for its tests and examples from DEP_ISOCAST_RPATH.
fn main() {
    println!("cargo:rerun-if-env-changed=DEP_ISOCAST_RPATH");
    if let Ok(dir) = std::env::var("DEP_ISOCAST_RPATH") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
