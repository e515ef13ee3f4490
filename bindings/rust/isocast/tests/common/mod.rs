#![allow(dead_code)]
use isocast::{Generator, Index, Renderer, Volume};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh path in the temp directory; tests run in parallel threads.
pub fn temp_path(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let n = N.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("isocast-rs-{}-{n}-{name}", std::process::id()))
}

/// Removes the file when dropped.
pub struct TempFile(pub PathBuf);
impl TempFile {
    pub fn new(name: &str) -> TempFile {
        TempFile(temp_path(name))
    }
}
impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A small Marschner-Lobb scene: volume, index and a renderer of w x h on 2 threads.
pub fn scene(n: u32, w: u32, h: u32) -> (Volume, Index, Renderer) {
    let v = Volume::generate(Generator::MarschnerLobb, [n, n, n], 0).unwrap();
    let i = Index::build(&v, 4, 2).unwrap();
    let mut r = Renderer::new(&i).unwrap();
    r.set_size(w, h).unwrap();
    r.set_threads(2).unwrap();
    r.set_orbit(60.0, 30.0, 1.0).unwrap();
    (v, i, r)
}

pub fn is_png(bytes: &[u8]) -> bool {
    bytes.starts_with(b"\x89PNG\r\n\x1a\n")
}
