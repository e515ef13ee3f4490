#!/usr/bin/env python3
"""A user's first hour: `pip install ./bindings/python` into a fresh virtual
environment, then `import isocast` renders a frame with nothing else set.

    pip_install_check.py PACKAGE_DIR WORK_DIR

Creates WORK_DIR/venv (python3 -m venv), installs PACKAGE_DIR with pip -- which
fetches meson-python, meson and ninja from the package index, builds
libisocast from the repository's meson.build and bundles it in the wheel --
keeping meson's build directory at WORK_DIR/wheel-build to check how the
library was built (release, no tests/examples/benchmarks).  Then, in the venv
with ISOCAST_LIBRARY, PYTHONPATH and LD_LIBRARY_PATH unset and the working
directory outside the source tree, imports isocast, checks that the bundled
library is the one loaded, and renders a frame.

Exit status 0: passed; 77 (meson's SKIP): no venv/pip here or the package
index cannot be reached, with the reason printed; anything else: failed.
"""
import json
import os
import shutil
import subprocess
import sys
import textwrap
import time

SKIP = 77
BUILD_REQUIREMENTS = ["meson-python>=0.14", "meson>=1.0", "ninja"]


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, **kw)


def tail(text, n=40):
    return "\n".join(text.splitlines()[-n:])


def skip(reason, output=""):
    print("SKIP: " + reason)
    if output:
        print(tail(output))
    sys.exit(SKIP)


def fail(reason, output=""):
    print("FAIL: " + reason)
    if output:
        print(tail(output, 80))
    sys.exit(1)


def clean_env():
    env = dict(os.environ)
    for name in ("ISOCAST_LIBRARY", "PYTHONPATH", "PYTHONHOME", "LD_LIBRARY_PATH",
                 "LD_PRELOAD", "VIRTUAL_ENV"):
        env.pop(name, None)
    env["PYTHONNOUSERSITE"] = "1"
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    return env


CHECK = textwrap.dedent("""
    import json, os, sys, tempfile
    import isocast
    from isocast import Channel, Param
    pkg = os.path.dirname(os.path.abspath(isocast.__file__))
    names = {"linux": "libisocast.so.0", "darwin": "libisocast.0.dylib"}
    bundled = os.path.join(pkg, names.get(sys.platform, "libisocast.so.0"))
    out = {"package": pkg, "library": isocast._ffi.LIBRARY_PATH, "bundled": bundled,
           "in_venv": os.path.commonpath([pkg, sys.prefix]) == sys.prefix and sys.prefix != sys.base_prefix,
           "bundled_exists": os.path.isfile(bundled)}
    out["loaded_bundled"] = out["bundled_exists"] and os.path.samefile(isocast._ffi.LIBRARY_PATH, bundled)
    if os.path.exists("/proc/self/maps"):
        with open("/proc/self/maps") as f:
            maps = {line.split()[-1] for line in f if "libisocast" in line}
        out["mapped"] = sorted(maps)
        out["only_bundled_mapped"] = bool(maps) and all(os.path.samefile(m, bundled) for m in maps)
    with isocast.Volume.generate(isocast.Generator.SPHERE, 32) as v, isocast.Index(v) as x, \\
            isocast.Renderer(x) as r:
        r.set(Param.IMAGE_WIDTH, 64)
        r.set(Param.IMAGE_HEIGHT, 48)
        r.render()
        color = r.read_bytes(Channel.COLOR)
        fd, png = tempfile.mkstemp(suffix=".png")
        os.close(fd)
        r.write_png(png)
        with open(png, "rb") as f:
            out["png_signature"] = f.read(8) == b"\\x89PNG\\r\\n\\x1a\\n"
        os.unlink(png)
    out["pixels"] = len(color) // 4
    out["hit_pixels"] = sum(1 for a in color[3::4] if a == 255)
    out["centre_alpha"] = color[(24 * 64 + 32) * 4 + 3]
    out["corner_alpha"] = color[3]
    from importlib import metadata
    out["in_record"] = any(str(f).replace(os.sep, "/") == "isocast/" + os.path.basename(bundled)
                           for f in metadata.files("isocast") or ())
    out["dist_version"] = metadata.version("isocast")
    out["version"] = isocast.version()
    out["package_version"] = isocast.__version__
    print(json.dumps(out))
""")


def build_options(build_dir):
    """{option name: value} of meson's build directory (subproject options
    as 'isocast:tests'), and the names of the targets it built."""
    info = os.path.join(build_dir, "meson-info")
    with open(os.path.join(info, "intro-buildoptions.json")) as f:
        opts = {}
        for o in json.load(f):
            name = o["name"]
            if o.get("subproject") and ":" not in name:
                name = o["subproject"] + ":" + name
            opts[name] = o["value"]
    with open(os.path.join(info, "intro-targets.json")) as f:
        targets = [t["name"] for t in json.load(f)]
    return opts, targets


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    package, work = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    t0 = time.monotonic()
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    venv, build_dir = os.path.join(work, "venv"), os.path.join(work, "wheel-build")
    env = clean_env()

    res = run([sys.executable, "-m", "venv", venv], env=env)
    if res.returncode != 0:
        skip("python3 -m venv is not available (Debian: apt-get install python3-venv)",
             res.stdout)
    py = os.path.join(venv, "bin", "python")
    res = run([py, "-m", "pip", "--version"], env=env)
    if res.returncode != 0:
        skip("the new venv has no pip (ensurepip missing)", res.stdout)
    # Reach the package index first, so that an offline machine skips instead
    # of failing in the middle of the build.
    res = run([py, "-m", "pip", "install", "--quiet", "--retries", "1", "--timeout", "30"]
              + BUILD_REQUIREMENTS, env=env)
    if res.returncode != 0:
        skip("cannot install the build requirements %s from the package index"
             % " ".join(BUILD_REQUIREMENTS), res.stdout)
    t_venv = time.monotonic()

    # What the README says, plus where meson's build directory goes.
    res = run([py, "-m", "pip", "install", "--config-settings=build-dir=" + build_dir, package],
              env=env, cwd=work)
    if res.returncode != 0:
        fail("pip install %s failed" % package, res.stdout)
    t_install = time.monotonic()
    print(tail(res.stdout, 3))

    opts, targets = build_options(build_dir)
    expected = {"buildtype": "release", "isocast:tests": "disabled", "isocast:examples": False,
                "isocast:bench": False}
    got = {k: opts.get(k) for k in expected}
    if got != expected:
        fail("libisocast was not built as expected: %r != %r" % (got, expected))
    extra = [t for t in targets if t.startswith("test_") or t.startswith("bench")
             or t.startswith("isocast-")]
    if extra:
        fail("the wheel's build also built %s" % extra)
    if "isocast" not in targets:
        fail("no isocast library target in the wheel's build: %s" % targets)

    res = run([py, "-c", CHECK], env=env, cwd=work)
    if res.returncode != 0:
        fail("import isocast / rendering in the venv failed", res.stdout)
    out = json.loads(res.stdout.strip().splitlines()[-1])
    problems = []
    if not out["in_venv"]:
        problems.append("isocast was imported from %s, not the venv" % out["package"])
    if not out["loaded_bundled"]:
        problems.append("loaded %s, not the bundled %s" % (out["library"], out["bundled"]))
    if out.get("only_bundled_mapped") is False:
        problems.append("libisocast mapped from %s" % out["mapped"])
    if out["pixels"] != 64 * 48 or out["hit_pixels"] == 0:
        problems.append("the frame is empty: %d hits of %d pixels" % (out["hit_pixels"],
                                                                     out["pixels"]))
    if out["centre_alpha"] != 255 or out["corner_alpha"] != 0:
        problems.append("centre alpha %d (want 255), corner alpha %d (want 0)"
                        % (out["centre_alpha"], out["corner_alpha"]))
    if not out["png_signature"]:
        problems.append("write_png did not write a PNG")
    if not out["in_record"]:
        problems.append("the wheel's RECORD does not list the bundled library")
    if not out["version"] == out["package_version"] == out["dist_version"]:
        problems.append("library %s, package %s, distribution %s"
                        % (out["version"], out["package_version"], out["dist_version"]))
    if problems:
        fail("; ".join(problems), res.stdout)
    print("ok: %s loaded from the package, %d of %d pixels hit; venv %.1f s, "
          "pip install %.1f s, total %.1f s"
          % (os.path.basename(out["library"]), out["hit_pixels"], out["pixels"],
             t_venv - t0, t_install - t_venv, time.monotonic() - t0))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
