#!/usr/bin/env python3
"""Runs examples/minimal.rs and compares its PNG with examples/minimal.c's.

    check_example.py CARGO C_EXAMPLE WORKDIR [--bundled]

meson runs it (tests/meson.build, suite 'bindings') from bindings/rust, where
.cargo/config.toml makes cargo take the vendored crates, so it runs offline.

  default    `cargo run --example minimal` linked to the meson build's library
             (ISOCAST_LIB_DIR and CARGO_TARGET_DIR come from meson's env).
  --bundled  the `bundled` feature in an emptied target directory WORKDIR, with
             ISOCAST_LIB_DIR and PKG_CONFIG_PATH removed: the C library is
             compiled from source by isocast-sys's build script.  Runs the
             whole `cargo test` against that library, compares its generated
             isocast_version.h with meson's (in ISOCAST_LIB_DIR, the meson
             build dir), then builds the example with no pkg-config at all
             (libpng and zlib as plain -lpng -lz) and runs it.

Both renders are deterministic (the same calls, the same library sources), so
the decoded RGBA pixels must be equal, tolerance 0 (and the files too: the same
libpng and zlib write them).  The PNG is decoded here with zlib alone, not with
the library under test.  Exit status 77 (meson: SKIP) with the reason when
cargo or the C example is missing; never a silent pass.
"""
import glob
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "tests"))
import pngread  # noqa: E402  (the one PNG reader of the tests)

SKIP = 77


def skip(reason):
    print("SKIP: " + reason)
    sys.exit(SKIP)


def fail(reason):
    print("FAIL: " + reason)
    sys.exit(1)


def decode_png(path):
    """(width, height, rows of RGBA bytes) of an 8-bit RGB/RGBA PNG (tools/tests/pngread.py)."""
    try:
        im = pngread.read(path)
    except ValueError as e:
        fail(str(e))
    if im.depth != 8 or im.channels not in (3, 4):
        fail("%s: depth %d, %d channels: not compared here" % (path, im.depth, im.channels))
    rows = []
    for r in im.rows:
        if im.channels == 3:                       # as RGBA, opaque
            r = [v for i in range(0, len(r), 3) for v in (r[i], r[i + 1], r[i + 2], 255)]
        rows.append(bytes(r))
    return im.width, im.height, rows


def compare(rs_png, c_png):
    w1, h1, a = decode_png(rs_png)
    w2, h2, b = decode_png(c_png)
    if (w1, h1) != (w2, h2):
        fail("minimal.rs wrote %dx%d, minimal.c %dx%d" % (w1, h1, w2, h2))
    if (w1, h1) != (512, 512):
        fail("the examples render 512x512, the PNGs are %dx%d" % (w1, h1))
    colours = {row[i:i + 4] for row in a for i in range(0, len(row), 4)}
    if len(colours) < 16:
        fail("minimal.rs's image has %d colours: no shaded surface" % len(colours))
    diff = [(x, y) for y in range(h1) for x in range(w1) if a[y][4 * x:4 * x + 4] != b[y][4 * x:4 * x + 4]]
    if diff:
        x, y = diff[0]
        fail("%d of %d pixels differ (tolerance 0); first at (%d, %d): rs %s, c %s"
             % (len(diff), w1 * h1, x, y, a[y][4 * x:4 * x + 4].hex(), b[y][4 * x:4 * x + 4].hex()))
    same_file = open(rs_png, "rb").read() == open(c_png, "rb").read()
    print("%dx%d, %d colours: every pixel equal; the files are %s" %
          (w1, h1, len(colours), "identical" if same_file else "different bytes (other libpng/zlib)"))


def check_version_header(work, meson_build):
    """The bundled build's isocast_version.h is the one meson generated."""
    ours = glob.glob(os.path.join(work, "debug", "build", "isocast-sys-*", "out", "include", "isocast",
                                  "isocast_version.h"))
    theirs = os.path.join(meson_build, "include", "isocast", "isocast_version.h")
    if len(ours) != 1:
        fail("expected one isocast_version.h under %s, found %r" % (work, ours))
    if not meson_build or not os.path.isfile(theirs):
        skip("the bundled build passed its tests, but meson's isocast_version.h (%s) is not there to "
             "compare with: ISOCAST_LIB_DIR should name the meson build directory" % theirs)
    if open(ours[0], "rb").read() != open(theirs, "rb").read():
        fail("%s differs from meson's %s" % (ours[0], theirs))
    print("isocast_version.h: the same as meson's")


def run(cmd, env, what, timeout):
    print("+ " + " ".join(cmd), flush=True)
    start = time.monotonic()
    try:
        r = subprocess.run(cmd, env=env, timeout=timeout, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    except subprocess.TimeoutExpired:
        fail("%s took more than %d s" % (what, timeout))
    out = r.stdout.decode("utf-8", "replace")
    if r.returncode != 0:
        print(out[-20000:])
        fail("%s exited with %d" % (what, r.returncode))
    print("  (%.1f s)" % (time.monotonic() - start))
    return out


def main(argv):
    bundled = "--bundled" in argv
    args = [a for a in argv[1:] if a != "--bundled"]
    if len(args) != 3:
        fail("usage: check_example.py CARGO C_EXAMPLE WORKDIR [--bundled]")
    cargo, c_example, work = args
    cargo = cargo or shutil.which("cargo") or ""
    if not cargo or not os.access(cargo, os.X_OK):
        skip("cargo is not installed (Rust bindings not built)")
    env = dict(os.environ, CARGO_TERM_COLOR="never")
    features = []
    meson_build = os.environ.get("ISOCAST_LIB_DIR", "")
    if bundled:
        # A clean target directory and nothing that could find a built libisocast.
        env.pop("ISOCAST_LIB_DIR", None)
        env["PKG_CONFIG_PATH"] = ""
        env.pop("LD_LIBRARY_PATH", None)
        env["CARGO_TARGET_DIR"] = work
        shutil.rmtree(work, ignore_errors=True)
        features = ["--features", "bundled"]
        out = run([cargo, "test", "--offline", "--locked"] + features, env, "cargo test --features bundled", 280)
        if "test result: ok." not in out or "FAILED" in out:
            fail("cargo test --features bundled ran no passing test suite:\n" + out[-4000:])
        print("\n".join(line for line in out.splitlines() if line.startswith("test result")))
        check_version_header(work, meson_build)
        # The example: libpng and zlib without pkg-config (plain -lpng -lz).
        env["PKG_CONFIG"] = os.path.join(work, "no-such-pkg-config")
    os.makedirs(work, exist_ok=True)
    rs_png, c_png = os.path.join(work, "minimal-rs.png"), os.path.join(work, "minimal-c.png")
    for p in (rs_png, c_png):
        if os.path.exists(p):
            os.remove(p)
    out = run([cargo, "run", "--offline", "--locked"] + features +
              ["--example", "minimal", "--", rs_png], env, "cargo run --example minimal", 280)
    if bundled and "linking -lpng -lz" not in out:
        fail("the bundled build did not fall back to -lpng -lz without pkg-config:\n" + out[-4000:])
    if bundled:
        print("without pkg-config: " + next(l for l in out.splitlines() if "linking -lpng -lz" in l).strip())
    if out.strip().splitlines()[-1:] != ["wrote " + rs_png]:
        fail("examples/minimal.rs printed %r, not 'wrote %s'" % (out.strip(), rs_png))
    if bundled:
        exe = os.path.join(work, "debug", "examples", "minimal")
        if b"libisocast.so" in open(exe, "rb").read():
            fail("%s names libisocast.so: the bundled build linked a shared library" % exe)
    if not c_example or not os.access(c_example, os.X_OK):
        skip("minimal.rs ran, but the C example isocast-minimal is not built (meson -Dexamples=false): "
             "nothing to compare its PNG with")
    run([c_example, c_png], dict(os.environ), "isocast-minimal", 120)
    compare(rs_png, c_png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
