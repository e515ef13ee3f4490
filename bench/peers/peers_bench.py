#!/usr/bin/env python3
"""peers_bench.py - isocast against the mesh route, side by side.

The mesh route is what a user does today to see an isosurface on a CPU:
extract a triangle mesh with VTK's flying edges (vtkFlyingEdges3D), build an
Embree 3 BVH and trace it (isocast-peers-embree, built by meson when embree3 is
found).  Both routes render the same samples with the same camera (isocast's
orbit views), image size and thread count, one primary ray per pixel, a
diffuse headlight; their frames are interleaved round by round.

    python3 bench/peers/peers_bench.py                  # the full run -> docs/bench/peers.*
    python3 bench/peers/peers_bench.py --smoke --out-dir build/peers-smoke

Exit status: 0 done; 77 the mesh route was skipped (a dependency is missing
and --require-all was not given; the isocast rows still ran); 1 failure; 2 bad
usage.  See bench/peers/README.md.
"""
import argparse
import datetime
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
import types

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SKIP = 77
ACCURACIES = ("fast", "balanced", "exact")

# dataset -> how it is made, its isovalue, the isovalue of the isovalue-change row
DATASETS = {
    "sines":      {"gen": None, "iso": 0.0, "iso2": 0.5,
                   "what": "sin(w x + 0.3) + sin(w y + 0.7) + sin(w z + 1.1), w = 2 pi 3 / (N - 1), f32"},
    "sphere":     {"gen": "sphere", "iso": 0.0, "iso2": None,   # None: a quarter of the maximum
                   "what": "ISOCAST_GEN_SPHERE, f32 (R - |p - c| in voxels)"},
    "ml":         {"gen": "ml", "iso": 0.5, "iso2": 0.7,
                   "what": "ISOCAST_GEN_MARSCHNER_LOBB, f32"},
    "phantom":    {"gen": "phantom", "iso": 500.0, "iso2": 1500.0,
                   "what": "ISOCAST_GEN_HEAD_PHANTOM, u16 (skin 500, bone 1500)"},
    "turbulence": {"gen": "turbulence", "iso": 127.5, "iso2": 100.0, "scale": 2,
                   "what": "ISOCAST_GEN_TURBULENCE, u8"},
}
VIEWS = {"far": (60.0, 30.0, 1.0), "close": (60.0, 30.0, 4.0)}


class Failure(Exception):
    """Something broke: the run fails (exit 1)."""


def log(msg):
    print("peers: " + msg, file=sys.stderr, flush=True)


# ---------------------------------------------------------------- options ---
def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                   help="meson build directory (libisocast.so.0, bench/peers/*); default build/")
    p.add_argument("--out-dir", default=os.path.join(ROOT, "docs", "bench"),
                   help="where NAME.json, NAME.md and NAME.png go (default docs/bench)")
    p.add_argument("--name", default="peers", help="base name of the outputs (default peers)")
    p.add_argument("--smoke", action="store_true",
                   help="tiny run: 32^3 volumes, 64x64 images, 1 frame, far view (CI)")
    p.add_argument("--size", type=int, help="volume edge (default 256, smoke 32; turbulence twice)")
    p.add_argument("--image", type=int, help="image edge in pixels (default 1024, smoke 64)")
    p.add_argument("--threads", type=int, default=2, help="threads of both routes (default 2)")
    p.add_argument("--frames", type=int, help="timed frames per route and row (default 7, smoke 1)")
    p.add_argument("--change-repeat", type=int,
                   help="repeats of the isovalue-change measurement (default 3, smoke 1)")
    p.add_argument("--datasets", default=",".join(DATASETS),
                   help="comma-separated subset of " + ",".join(DATASETS))
    p.add_argument("--views", help="comma-separated subset of far,close (default both, smoke far)")
    p.add_argument("--quality", default="medium", choices=("low", "medium", "high"),
                   help="Embree BVH build quality (default medium, Embree's default)")
    p.add_argument("--oracle", metavar="PATH",
                   help="external program producing the oracle row (see README.md); "
                        "skipped when not given")
    p.add_argument("--require-all", action="store_true",
                   default=os.environ.get("ISOCAST_REQUIRE_ALL", "") not in ("", "0"),
                   help="a missing dependency (vtk, the Embree program, matplotlib) is an error, "
                        "not a SKIP (also: ISOCAST_REQUIRE_ALL=1, as CI sets)")
    p.add_argument("--quiet-load", type=float,
                   help="wait until the 1-minute load average is below this (default: 0.5 "
                        "for a full run, no wait for smoke)")
    p.add_argument("--quiet-busy", type=float, default=5.0,
                   help="... and other processes below this per cent of the CPUs over 5 s (default 5)")
    p.add_argument("--quiet-tries", type=int, default=6, help="load checks before giving up (default 6)")
    p.add_argument("--quiet-sleep", type=float, default=60.0, help="seconds between load checks")
    p.add_argument("--seed", type=int, default=0, help="phantom and turbulence seed (default 0)")
    p.add_argument("--images", metavar="DIR",
                   help="also write each row's last frame of both routes as PNG files into DIR")
    p.add_argument("--report-only", metavar="JSON",
                   help="measure nothing: rewrite NAME.md and NAME.png in --out-dir from a result JSON")
    p.add_argument("--keep-temp", action="store_true", help="keep the temporary directory")
    a = p.parse_args(argv)
    smoke = a.smoke
    a.size = a.size or (32 if smoke else 256)
    a.image = a.image or (64 if smoke else 1024)
    a.frames = a.frames or (1 if smoke else 7)
    a.change_repeat = a.change_repeat or (1 if smoke else 3)
    a.views = [v for v in (a.views or ("far" if smoke else "far,close")).split(",") if v]
    a.datasets = [d for d in a.datasets.split(",") if d]
    if a.quiet_load is None and not smoke:
        a.quiet_load = 0.5
    for d in a.datasets:
        if d not in DATASETS:
            p.error("unknown dataset %r (use %s)" % (d, ",".join(DATASETS)))
    for v in a.views:
        if v not in VIEWS:
            p.error("unknown view %r (use far,close)" % v)
    if a.size < 4 or a.image < 4 or a.threads < 1 or a.frames < 1 or a.change_repeat < 1:
        p.error("--size, --image >= 4; --threads, --frames, --change-repeat >= 1")
    return a


# ------------------------------------------------------------ environment ---
def import_isocast(build_dir):
    """The Python binding, pointed at the library of build_dir unless ISOCAST_LIBRARY is set."""
    lib = os.path.join(build_dir, "libisocast.so.0")
    if not os.environ.get("ISOCAST_LIBRARY"):
        if not os.path.exists(lib):
            raise Failure("no %s: build the library first (meson setup build --buildtype=release "
                          "&& meson compile -C build) or pass --build-dir" % lib)
        os.environ["ISOCAST_LIBRARY"] = os.path.abspath(lib)
    sys.path.insert(0, os.path.join(ROOT, "bindings", "python", "src"))
    import isocast                                     # noqa: E402 (needs ISOCAST_LIBRARY)
    return isocast


def find_mesh_route(args):
    """(embree program, vtk module, reason it is unavailable or None)."""
    exe = os.path.join(args.build_dir, "bench", "peers", "isocast-peers-embree")
    reasons = []
    if not os.path.exists(exe):
        reasons.append("%s was not built: meson did not find embree3 (install libembree-dev "
                       "and reconfigure)" % exe)
    try:                                               # the modules needed, no rendering
        from vtkmodules.util import numpy_support
        from vtkmodules.vtkCommonCore import vtkSMPTools, vtkVersion
        from vtkmodules.vtkCommonDataModel import vtkImageData
        from vtkmodules.vtkFiltersCore import vtkFlyingEdges3D
        vtk = types.SimpleNamespace(numpy_support=numpy_support, vtkSMPTools=vtkSMPTools,
                                    vtkVersion=vtkVersion, vtkImageData=vtkImageData,
                                    vtkFlyingEdges3D=vtkFlyingEdges3D)
    except ImportError as e:
        vtk = None
        reasons.append("the vtk Python package is missing (pip install vtk): %s" % e)
    return exe, vtk, "; ".join(reasons) or None


def run_json(cmd, what):
    try:
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        err = getattr(e, "stderr", "") or str(e)
        raise Failure("%s failed: %s" % (what, err.strip()))
    try:
        return json.loads(out.strip().splitlines()[-1])
    except (ValueError, IndexError):
        raise Failure("%s printed no JSON: %r" % (what, out[-400:]))


def cpu_model():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def compiler(build_dir):
    """The C compiler and build type meson used (its log and introspection files)."""
    cc, opts = "unknown", {}
    try:
        with open(os.path.join(build_dir, "meson-logs", "meson-log.txt"), errors="replace") as f:
            for line in f:
                if line.startswith("C compiler for the host machine:"):
                    cc = line.split(":", 1)[1].strip()
    except OSError:
        pass
    try:
        with open(os.path.join(build_dir, "meson-info", "intro-buildoptions.json")) as f:
            opts = {o["name"]: o["value"] for o in json.load(f)}
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return "%s; meson buildtype %s, optimization %s, sanitizers %s" % (
        cc, opts.get("buildtype", "?"), opts.get("optimization", "?"), opts.get("b_sanitize", "?"))


def git_commit():
    try:
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return head + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def busy_processes():
    """Other processes using a CPU now (ps), to record how quiet the machine was."""
    try:
        out = subprocess.run(["ps", "-eo", "pid,pcpu,comm", "--sort=-pcpu", "--no-headers"],
                             capture_output=True, text=True).stdout
    except OSError:
        return []
    busy = []
    for line in out.splitlines():
        parts = line.split(None, 2)
        if len(parts) == 3 and int(parts[0]) != os.getpid():
            try:
                if float(parts[1]) >= 10.0:
                    busy.append("%s (%s%%)" % (parts[2], parts[1]))
            except ValueError:
                pass
    return busy


class CpuMeter(object):
    """The CPU time other processes used over an interval: the whole machine's busy time
    (/proc/stat) minus this process's and its children's (/proc/PID/stat).  None where
    /proc is missing."""
    TICK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100

    @staticmethod
    def _machine():
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:9]]
        busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7]           # user nice system irq softirq steal
        return busy, busy + v[3] + v[4]                          # + idle iowait

    @classmethod
    def _process(cls, pid, children):
        with open("/proc/%s/stat" % pid) as f:
            v = f.read().rsplit(")", 1)[1].split()
        ticks = int(v[11]) + int(v[12]) + (int(v[13]) + int(v[14]) if children else 0)
        return ticks

    def __init__(self, pids=()):
        """pids: children alive now whose CPU time is ours too (a child that exits and
        is waited for counts through our children's time)."""
        self.pids = list(pids)
        self.start = self._now()

    def _now(self):
        try:
            busy, total = self._machine()
            ours = self._process("self", True)
            for pid in self.pids:
                try:
                    ours += self._process(pid, False)
                except OSError:                                # exited
                    pass
            return busy, total, ours
        except (OSError, ValueError, IndexError):
            return None

    def others_pct(self):
        """Other processes' share of all CPUs since the start, in per cent."""
        end = self._now()
        if not self.start or not end or end[1] <= self.start[1]:
            return None
        busy = (end[0] - self.start[0]) - (end[2] - self.start[2])
        return max(0.0, 100.0 * busy / (end[1] - self.start[1]))


def wait_until_quiet(args):
    """Waits (up to --quiet-tries checks) until the 1-minute load average is below
    --quiet-load and other processes used under --quiet-busy per cent of the CPUs over 5 s;
    returns what it saw."""
    seen = []
    if args.quiet_load is None:                        # smoke: no wait, only a record
        return [{"time": now_iso(), "loadavg": [round(x, 2) for x in os.getloadavg()],
                 "busy": busy_processes(), "others_cpu_pct": None}], True
    for attempt in range(max(1, args.quiet_tries)):
        meter = CpuMeter()
        time.sleep(5.0)
        others = meter.others_pct()
        load = os.getloadavg()
        busy = busy_processes()
        seen.append({"time": now_iso(), "loadavg": [round(x, 2) for x in load], "busy": busy,
                     "others_cpu_pct": None if others is None else round(others, 1)})
        if load[0] < args.quiet_load and (others is None or others < args.quiet_busy):
            return seen, True
        log("load average %.2f %.2f %.2f, other processes %s%% of the CPUs (busy: %s); "
            "waiting %.0f s (%d/%d)" % (load[0], load[1], load[2],
                                        "?" if others is None else "%.0f" % others,
                                        ", ".join(busy) or "none", args.quiet_sleep,
                                        attempt + 1, args.quiet_tries))
        if attempt + 1 < args.quiet_tries:
            time.sleep(args.quiet_sleep)
    log("the machine did not get quiet; running anyway (the loads are recorded)")
    return seen, False


def now_iso():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


# ----------------------------------------------------------------- volumes ---
def orbit(dims, spacing, origin, phi_deg, theta_deg, zoom):
    """isocast_renderer_set_orbit's camera (src/renderer.c, orbit()), in double."""
    deg = math.pi / 180.0
    c, r2 = [], 0.0
    for a in range(3):
        ext = (dims[a] - 1 if dims[a] > 1 else 1) * spacing[a]
        c.append(origin[a] + 0.5 * (dims[a] - 1) * spacing[a])
        r2 += 0.25 * ext * ext
    dist = math.sqrt(r2) / math.sin(0.5 * 30.0 * deg)
    ph, th = phi_deg * deg, theta_deg * deg
    eye = [c[0] + dist * math.sin(ph) * math.cos(th), c[1] + dist * math.sin(ph) * math.sin(th),
           c[2] + dist * math.cos(ph)]
    up = [0.0, 1.0, 0.0] if abs(math.sin(ph)) < 1e-6 else [0.0, 0.0, 1.0]
    fovy = 30.0 if zoom == 1.0 else 2.0 * math.atan(math.tan(0.5 * 30.0 * deg) / zoom) / deg
    return {"eye": eye, "target": c, "up": up, "fovy": fovy}


class Volume(object):
    """One dataset: its samples as numpy (nz, ny, nx) and isocast's volume of the same samples."""

    def __init__(self, name, samples, ic_volume, spacing, origin, iso, iso2, source):
        self.name, self.samples, self.ic = name, samples, ic_volume
        self.spacing, self.origin, self.iso, self.iso2, self.source = spacing, origin, iso, iso2, source
        self.dims = tuple(int(n) for n in samples.shape[::-1])


def make_volume(ic, np, args, name, tmp, samples_exe):
    spec = DATASETS[name]
    n = args.size * (1 if args.smoke else spec.get("scale", 1))
    t0 = time.perf_counter()
    if spec["gen"] is None:                            # sines: numpy, handed to the library
        w = 2.0 * math.pi * 3.0 / (n - 1)
        i = np.arange(n, dtype=np.float64)
        s = (np.sin(w * i + 0.3)[None, None, :] + np.sin(w * i + 0.7)[None, :, None] +
             np.sin(w * i + 1.1)[:, None, None]).astype(np.float32)
        vol = ic.Volume.from_array(s, copy=True)       # the library's own bricked copy
        iso2 = spec["iso2"]
        source = "numpy -> isocast.Volume.from_array (copied)"
    else:
        if not os.path.exists(samples_exe):
            raise Failure("no %s: build the benchmarks (meson compile -C %s)" % (samples_exe, args.build_dir))
        raw = os.path.join(tmp, name + ".raw")
        meta = run_json([samples_exe, "--gen", spec["gen"], "--size", str(n), "--seed", str(args.seed),
                         "--threads", str(args.threads), "--out", raw], "isocast-peers-samples")
        dtype = {"u8": np.uint8, "u16": np.uint16, "f32": np.float32}[meta["type"]]
        s = np.fromfile(raw, dtype=dtype).reshape(meta["dims"][::-1])
        os.unlink(raw)
        gen = {"sphere": ic.Generator.SPHERE, "ml": ic.Generator.MARSCHNER_LOBB,
               "phantom": ic.Generator.HEAD_PHANTOM, "turbulence": ic.Generator.TURBULENCE}[spec["gen"]]
        vol = ic.Volume.generate(gen, n, seed=args.seed, num_threads=args.threads)
        iso2 = spec["iso2"] if spec["iso2"] is not None else 0.25 * meta["value_max"]
        source = "isocast.Volume.generate; samples exported by isocast-peers-samples"
    info = vol.info()
    check_same_samples(np, vol, s, info)
    log("%s: %dx%dx%d %s in %.1f s" % (name, n, n, n, info.type.name, time.perf_counter() - t0))
    return Volume(name, s, vol, tuple(info.spacing), tuple(info.origin), spec["iso"], iso2, source)


def check_same_samples(np, vol, s, info):
    """The mesh route must see isocast's samples: compare a few thousand of them."""
    if tuple(info.dims) != tuple(s.shape[::-1]):
        raise Failure("dims differ: isocast %s, exported %s" % (info.dims, s.shape[::-1]))
    rng = np.random.default_rng(1)
    nz, ny, nx = s.shape
    pts = list(zip(rng.integers(0, nx, 2000), rng.integers(0, ny, 2000), rng.integers(0, nz, 2000)))
    pts += [(0, 0, 0), (nx - 1, ny - 1, nz - 1)]
    for x, y, z in pts:
        a, b = vol.value(int(x), int(y), int(z)), float(s[z, y, x])
        if a != b:
            raise Failure("sample (%d,%d,%d) differs: isocast %r, exported %r" % (x, y, z, a, b))


# ------------------------------------------------------------- mesh route ---
def extract(vtk, np, vol, iso, threads):
    """vtkFlyingEdges3D at iso with threads (STDThread); returns (positions, normals, triangles,
    wall ms, CPU ms).  Only the filter's Update() is timed."""
    numpy_support = vtk.numpy_support
    vtk.vtkSMPTools.SetBackend("STDThread")
    vtk.vtkSMPTools.Initialize(threads)
    img = vtk.vtkImageData()
    img.SetDimensions(*vol.dims)
    img.SetSpacing(*vol.spacing)
    img.SetOrigin(*vol.origin)
    arr = numpy_support.numpy_to_vtk(vol.samples.reshape(-1), deep=False)
    arr.SetName("f")
    img.GetPointData().SetScalars(arr)
    fe = vtk.vtkFlyingEdges3D()
    fe.SetInputData(img)
    fe.SetValue(0, float(iso))
    fe.ComputeNormalsOn()
    fe.ComputeGradientsOff()
    fe.ComputeScalarsOff()
    w0, c0 = time.perf_counter(), time.process_time()
    fe.Update()
    c1, w1 = time.process_time(), time.perf_counter()
    out = fe.GetOutput()
    npts = out.GetNumberOfPoints()
    if npts:
        pos = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(np.float32, copy=False)
        nrm = numpy_support.vtk_to_numpy(out.GetPointData().GetNormals()).astype(np.float32, copy=False)
        polys = out.GetPolys()
        conn = numpy_support.vtk_to_numpy(polys.GetConnectivityArray())
        offs = numpy_support.vtk_to_numpy(polys.GetOffsetsArray())
        if conn.size != 3 * polys.GetNumberOfCells() or np.any(np.diff(offs) != 3):
            raise Failure("flying edges produced polygons that are not triangles")
        tri = conn.astype(np.uint32)
    else:
        pos = nrm = np.zeros((0, 3), np.float32)
        tri = np.zeros(0, np.uint32)
    img.GetPointData().SetScalars(None)                # drop VTK's view of the samples
    return pos, nrm, tri, (w1 - w0) * 1e3, (c1 - c0) * 1e3


def write_mesh(np, path, pos, nrm, tri):
    with open(path, "wb") as f:
        f.write(b"ISOMESH1")
        f.write(np.array([len(pos), tri.size // 3, 1], dtype=np.uint64).tobytes())
        f.write(np.ascontiguousarray(pos, np.float32).tobytes())
        f.write(np.ascontiguousarray(nrm, np.float32).tobytes())
        f.write(np.ascontiguousarray(tri, np.uint32).tobytes())


class Embree(object):
    """isocast-peers-embree as a command server: one frame per 'frame' line."""

    def __init__(self, exe, mesh, cam, args):
        v3 = lambda v: ",".join("%.17g" % x for x in v)  # noqa: E731
        cmd = [exe, "--mesh", mesh, "--width", str(args.image), "--height", str(args.image),
               "--threads", str(args.threads), "--eye", v3(cam["eye"]), "--target", v3(cam["target"]),
               "--up", v3(cam["up"]), "--fovy", "%.17g" % cam["fovy"], "--ambient", "%.9g" % cam["ambient"],
               "--color", v3(cam["color"]), "--quality", args.quality]
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
        self.ready = self._reply("ready")

    def _reply(self, event):
        line = self.proc.stdout.readline()
        if not line:
            code = self.proc.wait()
            raise Failure("isocast-peers-embree exited with status %d before '%s'" % (code, event))
        msg = json.loads(line)
        if msg.get("event") not in (event, "written"):
            raise Failure("isocast-peers-embree: expected %s, got %r" % (event, line))
        return msg

    def command(self, line, event):
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        return self._reply(event)

    def frame(self):
        return self.command("frame", "frame")

    def depth(self, np, path, n):
        self.command("depth " + path, "written")
        return np.fromfile(path, dtype=np.float32).reshape(n, n)

    def color(self, np, path, n):
        self.command("color " + path, "written")
        return np.fromfile(path, dtype=np.uint8).reshape(n, n, 4)

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.write("quit\n")
            self.proc.stdin.close()
            if self.proc.wait(timeout=60) != 0:
                raise Failure("isocast-peers-embree exited with status %d" % self.proc.returncode)


# ---------------------------------------------------------------- isocast ---
class Isocast(object):
    """One renderer of the volume, driven frame by frame; CPU time from the process clock."""

    def __init__(self, ic, vol, args):
        self.ic = ic
        t0 = time.perf_counter()
        self.index = ic.Index(vol.ic, num_threads=args.threads)
        self.index_ms = (time.perf_counter() - t0) * 1e3
        self.r = ic.Renderer(self.index)
        self.set(ic.Param.IMAGE_WIDTH, args.image)
        self.set(ic.Param.IMAGE_HEIGHT, args.image)
        self.set(ic.Param.NUM_THREADS, args.threads)
        self.set(ic.Param.ISOVALUE, vol.iso)

    def set(self, param, value):
        self.r.set(param, value)
        got = self.r.get(param)
        if isinstance(value, float) and param != self.ic.Param.ISOVALUE:
            ok = abs(got - value) <= 1e-6 * max(1.0, abs(value))
        else:
            ok = got == value
        if not ok:
            raise Failure("isocast parameter %s: set %r, read back %r" % (param.name, value, got))

    def view(self, name, vol):
        phi, theta, zoom = VIEWS[name]
        self.r.set_orbit(phi, theta, zoom)
        cam = orbit(vol.dims, vol.spacing, vol.origin, phi, theta, zoom)
        P = self.ic.Param
        for key, param in (("eye", P.CAMERA_EYE), ("target", P.CAMERA_TARGET), ("up", P.CAMERA_UP)):
            got = self.r.get(param)
            if any(abs(g - c) > 1e-4 * max(1.0, abs(c)) for g, c in zip(got, cam[key])):
                raise Failure("the orbit camera differs from isocast's: %s %r vs %r" % (key, got, cam[key]))
        if abs(self.r.get(P.CAMERA_FOVY) - cam["fovy"]) > 1e-4:
            raise Failure("the orbit field of view differs from isocast's")
        if self.r.get(P.CAMERA_PROJECTION) != self.ic.Projection.PERSPECTIVE:
            raise Failure("the orbit view is not perspective")
        cam["ambient"] = self.r.get(P.AMBIENT)
        cam["color"] = list(self.r.get(P.SURFACE_COLOR))
        cam["normal_method"] = self.r.get(P.NORMAL_METHOD).name
        return cam

    def frame(self, accuracy):
        self.set(self.ic.Param.ACCURACY, self.ic.Accuracy[accuracy.upper()])
        w0, c0 = time.perf_counter(), time.process_time()
        self.r.render()
        c1, w1 = time.process_time(), time.perf_counter()
        st = self.r.stats()
        return {"wall_ms": (w1 - w0) * 1e3, "cpu_ms": (c1 - c0) * 1e3, "hits": st["hits"],
                "time_total_ms": st["time_total_ms"]}

    def read(self, channel):
        return self.r.read(channel)

    def close(self):
        self.r.close()
        self.index.close()


# -------------------------------------------------------------- comparing ---
def compare(np, d_iso, d_emb, voxel):
    """Pixels where one route hits and the other misses, and hits whose depths differ by more
    than half a voxel."""
    h_iso, h_emb = np.isfinite(d_iso), np.isfinite(d_emb)
    both = h_iso & h_emb
    diff = np.abs(d_iso[both].astype(np.float64) - d_emb[both])
    return {"hit_miss": int(np.count_nonzero(h_iso != h_emb)),
            "isocast_only": int(np.count_nonzero(h_iso & ~h_emb)),
            "embree_only": int(np.count_nonzero(h_emb & ~h_iso)),
            "depth_over_half_voxel": int(np.count_nonzero(diff > 0.5 * voxel)),
            "depth_diff_median": float(np.median(diff)) if diff.size else None,
            "depth_diff_max": float(diff.max()) if diff.size else None}


def save_images(directory, stem, color_iso, color_emb):
    """isocast's and the mesh route's frames, side by side (needs matplotlib)."""
    import numpy as np
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise Failure("--images needs matplotlib: %s" % e)
    os.makedirs(directory, exist_ok=True)
    both = np.concatenate([np.asarray(color_iso).reshape(color_emb.shape), color_emb], axis=1)
    plt.imsave(os.path.join(directory, stem + ".png"), both)


def summary(samples):
    v = sorted(samples)
    n = len(v)
    med = v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
    return {"min": v[0], "median": med, "max": v[-1], "n": n, "all": [round(x, 4) for x in samples]}


# ------------------------------------------------------------------- rows ---
def measure_row(ctx, vol, view, iso_r, mesh_ok):
    """One volume and view: warm-up, then args.frames interleaved rounds of
    isocast balanced, the mesh route, isocast fast, isocast exact."""
    args, np = ctx["args"], ctx["np"]
    cam = iso_r.view(view, vol)
    row = {"dataset": vol.name, "view": view, "dims": vol.dims, "iso": vol.iso,
           "camera": {k: cam[k] for k in ("eye", "target", "up", "fovy")},
           "image": [args.image, args.image], "threads": args.threads,
           "rays_per_frame": args.image * args.image, "loadavg_at_start": list(os.getloadavg())}
    emb = None
    if mesh_ok:
        pos, nrm, tri, fe_wall, fe_cpu = extract(ctx["vtk"], np, vol, vol.iso, args.threads)
        mesh = os.path.join(ctx["tmp"], "mesh.bin")
        t0 = time.perf_counter()
        write_mesh(np, mesh, pos, nrm, tri)
        write_ms = (time.perf_counter() - t0) * 1e3
        emb = Embree(ctx["embree"], mesh, cam, args)
        row["mesh"] = {"vertices": int(len(pos)), "triangles": int(tri.size // 3),
                       "extract_wall_ms": fe_wall, "extract_cpu_ms": fe_cpu,
                       "transfer_write_ms": write_ms, "transfer_load_ms": emb.ready["load_ms"],
                       "build_wall_ms": emb.ready["build_wall_ms"], "build_cpu_ms": emb.ready["build_cpu_ms"]}
        del pos, nrm, tri
    order = ["balanced"] + (["embree"] if emb else []) + ["fast", "exact"]
    samples = {k: [] for k in order}
    for k in order:                                    # warm-up, untimed
        emb.frame() if k == "embree" else iso_r.frame(k)
    depth_iso = None
    meter = CpuMeter([emb.proc.pid] if emb else [])    # over the timed rounds
    for rnd in range(args.frames):
        for k in order:
            samples[k].append(emb.frame() if k == "embree" else iso_r.frame(k))
            if k == "balanced" and rnd == args.frames - 1:
                depth_iso = iso_r.read(ctx["ic"].Channel.DEPTH)
                color_iso = iso_r.read(ctx["ic"].Channel.COLOR)
    for k in order:
        s = samples[k]
        hits = sorted(set(x["hits"] for x in s))
        if len(hits) != 1:
            raise Failure("%s/%s %s: the hit count changed between frames: %s" % (vol.name, view, k, hits))
        row[k] = {"wall_ms": summary([x["wall_ms"] for x in s]), "cpu_ms": summary([x["cpu_ms"] for x in s]),
                  "hits": hits[0]}
        if k != "embree":
            row[k]["time_total_ms"] = summary([x["time_total_ms"] for x in s])
        row[k]["mrays_s"] = row["rays_per_frame"] / (row[k]["wall_ms"]["median"] * 1e3)
    if row["balanced"]["hits"] == 0:
        raise Failure("%s/%s: isocast hit nothing" % (vol.name, view))
    row["others_cpu_pct"] = meter.others_pct()
    if emb:
        depth_emb = emb.depth(np, os.path.join(ctx["tmp"], "depth.f32"), args.image)
        if args.images:
            color_emb = emb.color(np, os.path.join(ctx["tmp"], "color.rgba"), args.image)
            save_images(args.images, "%s-%s" % (vol.name, view), color_iso, color_emb)
        emb.close()
        row["agreement"] = agree = compare(np, depth_iso, depth_emb, min(vol.spacing))
        if row["embree"]["hits"] == 0:
            raise Failure("%s/%s: the mesh route hit nothing" % (vol.name, view))
        # Two renderings of one surface differ at silhouettes and in thin
        # features only; more means another camera or other samples.
        if (agree["hit_miss"] > max(16, 0.05 * row["balanced"]["hits"]) or
                agree["depth_over_half_voxel"] > max(16, 0.2 * row["balanced"]["hits"])):
            raise Failure("%s/%s: the routes disagree (%r): the comparison would be void" %
                          (vol.name, view, agree))
        for m in ("wall_ms", "cpu_ms"):
            row["ratio_" + m] = row["balanced"][m]["median"] / row["embree"][m]["median"]
    if ctx["args"].oracle:
        row["oracle"] = run_oracle(ctx, vol, iso_r, cam, depth_iso)
    log("%s/%s: isocast %.1f ms (%d hits)%s" % (
        vol.name, view, row["balanced"]["wall_ms"]["median"], row["balanced"]["hits"],
        ", mesh route %.1f ms (%d hits)" % (row["embree"]["wall_ms"]["median"], row["embree"]["hits"])
        if emb else ""))
    return row


def measure_change(ctx, vol, iso_r, mesh_ok):
    """The isovalue changes to vol.iso2: isocast renders one frame (its index serves every
    isovalue); the mesh route extracts a new mesh, builds a new BVH and traces one frame."""
    args, np = ctx["args"], ctx["np"]
    cam = iso_r.view("far", vol)
    P = ctx["ic"].Param
    out = {"dataset": vol.name, "view": "far", "iso_from": vol.iso, "iso_to": vol.iso2, "isocast": [],
           "mesh": []}
    meter = CpuMeter()                                 # the Embree children are waited for
    for _ in range(args.change_repeat):
        iso_r.set(P.ISOVALUE, vol.iso)
        iso_r.frame("balanced")                        # a frame at the old isovalue, untimed
        iso_r.set(P.ISOVALUE, vol.iso2)
        out["isocast"].append(iso_r.frame("balanced"))
        if mesh_ok:
            pos, nrm, tri, fe_wall, fe_cpu = extract(ctx["vtk"], np, vol, vol.iso2, args.threads)
            mesh = os.path.join(ctx["tmp"], "mesh2.bin")
            t0 = time.perf_counter()
            write_mesh(np, mesh, pos, nrm, tri)
            write_ms = (time.perf_counter() - t0) * 1e3
            emb = Embree(ctx["embree"], mesh, cam, args)
            f = emb.frame()
            emb.close()
            r = emb.ready
            out["mesh"].append({
                "extract_wall_ms": fe_wall, "extract_cpu_ms": fe_cpu, "build_wall_ms": r["build_wall_ms"],
                "build_cpu_ms": r["build_cpu_ms"], "trace_wall_ms": f["wall_ms"], "trace_cpu_ms": f["cpu_ms"],
                "total_wall_ms": fe_wall + r["build_wall_ms"] + f["wall_ms"],
                "total_cpu_ms": fe_cpu + r["build_cpu_ms"] + f["cpu_ms"],
                "transfer_ms": write_ms + r["load_ms"], "triangles": int(tri.size // 3), "hits": f["hits"]})
            del pos, nrm, tri
    out["others_cpu_pct"] = meter.others_pct()
    iso_r.set(P.ISOVALUE, vol.iso)
    out["isocast_wall_ms"] = summary([x["wall_ms"] for x in out["isocast"]])
    out["isocast_cpu_ms"] = summary([x["cpu_ms"] for x in out["isocast"]])
    out["isocast_hits"] = out["isocast"][-1]["hits"]
    if out["isocast_hits"] == 0:
        raise Failure("%s: isocast hit nothing at the changed isovalue %g" % (vol.name, vol.iso2))
    if mesh_ok:
        for key in ("extract_wall_ms", "build_wall_ms", "trace_wall_ms", "total_wall_ms", "total_cpu_ms",
                    "transfer_ms"):
            out["mesh_" + key] = summary([m[key] for m in out["mesh"]])
        out["mesh_hits"] = out["mesh"][-1]["hits"]
        out["mesh_triangles"] = out["mesh"][-1]["triangles"]
        out["ratio_wall"] = out["isocast_wall_ms"]["median"] / out["mesh_total_wall_ms"]["median"]
    return out


# ----------------------------------------------------------------- oracle ---
# The oracle row.  An external white-box program (--oracle PATH) is handed,
# for each pixel, the cell isocast hit (its CELL channel at BALANCED), and only
# solves and shades those cells: the cost of the per-pixel work alone.  Its
# contract (bench/peers/README.md) is:
#   PATH --volume RAW --dims X,Y,Z --type u8|u16|f32 --spacing X,Y,Z --origin X,Y,Z
#        --iso V --width W --height H --threads T --eye X,Y,Z --target X,Y,Z --up X,Y,Z
#        --fovy DEG --cells FILE (uint32 per pixel, row 0 at the top, 0xFFFFFFFF: none)
#        --frames N --depth-out FILE
# and it prints one JSON object on stdout: {"label": str, "wall_ms": [N numbers],
# "cpu_ms": [N numbers], "hits": int}, having written the last frame's depth
# (float32 per pixel, +inf: none) to --depth-out.
ORACLE_SKIPPED = "no --oracle PATH given: the oracle row is skipped"


def repo_relative(path):
    """path relative to the source root when it lies inside it (reports carry no machine paths)."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    full = os.path.abspath(path)
    return os.path.relpath(full, root) if os.path.commonpath([full, root]) == root else os.path.basename(full)


def run_oracle(ctx, vol, iso_r, cam, depth_iso):
    args, np, ic = ctx["args"], ctx["np"], ctx["ic"]
    P, C = ic.Param, ic.Channel
    raw = os.path.join(ctx["tmp"], "oracle-%s.raw" % vol.name)
    if not os.path.exists(raw):                        # once per dataset
        vol.samples.tofile(raw)
    cells_path = os.path.join(ctx["tmp"], "cells.u32")
    old = iso_r.r.get(P.CHANNELS)
    iso_r.set(P.CHANNELS, ic.channel_mask(C.COLOR, C.DEPTH, C.CELL))
    iso_r.frame("balanced")
    cells = iso_r.read(C.CELL)
    iso_r.set(P.CHANNELS, old)
    np.ascontiguousarray(cells, np.uint32).tofile(cells_path)
    handed = int(np.count_nonzero(cells != 0xFFFFFFFF))
    v3 = lambda v: ",".join("%.17g" % x for x in v)  # noqa: E731
    depth_out = os.path.join(ctx["tmp"], "oracle-depth.f32")
    tname = {np.dtype(np.uint8): "u8", np.dtype(np.uint16): "u16", np.dtype(np.float32): "f32"}[vol.samples.dtype]
    cmd = [args.oracle, "--volume", raw, "--dims", ",".join(str(n) for n in vol.dims), "--type", tname,
           "--spacing", v3(vol.spacing), "--origin", v3(vol.origin), "--iso", "%.17g" % vol.iso,
           "--width", str(args.image), "--height", str(args.image), "--threads", str(args.threads),
           "--eye", v3(cam["eye"]), "--target", v3(cam["target"]), "--up", v3(cam["up"]),
           "--fovy", "%.17g" % cam["fovy"], "--cells", cells_path, "--frames", str(args.frames),
           "--depth-out", depth_out]
    cmd = ([sys.executable] if args.oracle.endswith(".py") else []) + cmd
    res = run_json(cmd, "the oracle %s" % args.oracle)
    for key, kind in (("label", str), ("wall_ms", list), ("cpu_ms", list), ("hits", int)):
        if not isinstance(res.get(key), kind):
            raise Failure("the oracle's JSON lacks %s (%s): %r" % (key, kind.__name__, res))
    if len(res["wall_ms"]) != args.frames or len(res["cpu_ms"]) != args.frames:
        raise Failure("the oracle reported %d frames, asked for %d" % (len(res["wall_ms"]), args.frames))
    if res["hits"] != handed:
        raise Failure("the oracle shaded %d pixels but was handed %d hit cells" % (res["hits"], handed))
    out = {"label": res["label"], "wall_ms": summary(res["wall_ms"]), "cpu_ms": summary(res["cpu_ms"]),
           "hits": res["hits"], "handed": handed}
    for key in ("ns_per_hit_cpu", "solve_ns"):     # isocast-bench-oracle's extras
        if key in res:
            out[key] = res[key]
    if os.path.exists(depth_out):
        d = np.fromfile(depth_out, dtype=np.float32)
        if d.size == args.image * args.image:
            out["agreement_with_isocast"] = compare(np, depth_iso, d.reshape(args.image, args.image),
                                                    min(vol.spacing))
        os.unlink(depth_out)
    return out


# ------------------------------------------------------------------- main ---
def machine(ctx, args):
    info = {"cpu_model": cpu_model(), "cpus": os.cpu_count(), "kernel": platform.release(),
            "python": platform.python_version(), "compiler": compiler(args.build_dir),
            "isocast_version": ctx["ic"].version(), "git_commit": git_commit(),
            "numpy": ctx["np"].__version__}
    info["vtk"] = ctx["vtk"].vtkVersion.GetVTKVersion() if ctx["vtk"] else None
    info["embree"] = run_json([ctx["embree"], "--version"], "isocast-peers-embree --version") \
        if os.path.exists(ctx["embree"]) else None
    return info


def run(args):
    import numpy as np
    ic = import_isocast(args.build_dir)
    embree, vtk, missing = find_mesh_route(args)
    if missing and args.require_all:
        raise Failure("the mesh route is required (--require-all / ISOCAST_REQUIRE_ALL) but " + missing)
    if missing:
        log("SKIP the mesh route: " + missing)
    if not args.oracle:
        log(ORACLE_SKIPPED)
    elif not os.path.exists(args.oracle):
        raise Failure("--oracle %s: no such program" % args.oracle)
    quiet_log, quiet = wait_until_quiet(args)
    tmp = tempfile.mkdtemp(prefix="isocast-peers-")
    ctx = {"args": args, "np": np, "ic": ic, "vtk": vtk, "embree": embree, "tmp": tmp}
    res = {"command": "python3 " + " ".join([os.path.relpath(__file__, ROOT)] + sys.argv[1:]),
           "started": now_iso(), "smoke": args.smoke, "machine": machine(ctx, args),
           "settings": {"size": args.size, "image": args.image, "threads": args.threads,
                        "frames": args.frames, "change_repeat": args.change_repeat, "views": args.views,
                        "datasets": args.datasets, "embree_quality": args.quality, "seed": args.seed,
                        "quiet_load": args.quiet_load, "quiet_busy": args.quiet_busy},
           "quiet_checks": quiet_log, "quiet": quiet, "loadavg_before": list(os.getloadavg()),
           "mesh_route": "skipped: " + missing if missing else "ran",
           "oracle": repo_relative(args.oracle) if args.oracle else ORACLE_SKIPPED, "datasets": {}, "rows": [], "changes": []}
    try:
        for name in args.datasets:
            vol = make_volume(ic, np, args, name, tmp, os.path.join(args.build_dir, "bench", "peers",
                                                                     "isocast-peers-samples"))
            iso_r = Isocast(ic, vol, args)
            res["datasets"][name] = {"dims": vol.dims, "type": str(vol.samples.dtype), "iso": vol.iso,
                                     "iso2": vol.iso2, "spacing": vol.spacing, "origin": vol.origin,
                                     "what": DATASETS[name]["what"], "source": vol.source,
                                     "index_build_ms": iso_r.index_ms}
            try:
                for view in args.views:
                    res["rows"].append(measure_row(ctx, vol, view, iso_r, not missing))
                res["changes"].append(measure_change(ctx, vol, iso_r, not missing))
            finally:
                iso_r.close()
                vol.ic.close()
    finally:
        if args.keep_temp:
            log("temporary files kept in " + tmp)
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    res["loadavg_after"] = list(os.getloadavg())
    res["finished"] = now_iso()
    return res, missing


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        import numpy                                   # noqa: F401 (both routes need it)
    except ImportError as e:
        if args.require_all:
            log("FAIL: numpy is required: %s" % e)
            return 1
        print("SKIP: numpy is missing (pip install numpy): %s" % e)
        return SKIP
    sys.path.insert(0, HERE)
    import peers_report
    if args.report_only:
        with open(args.report_only) as f:
            res = json.load(f)
        os.makedirs(args.out_dir, exist_ok=True)
        base = os.path.join(args.out_dir, args.name)
        res["plot"] = peers_report.write_plot(res, base + ".png")
        res["name"] = args.name
        with open(base + ".md", "w") as f:
            f.write(peers_report.markdown(res))
        log("wrote %s.md (plot: %s) from %s" % (base, res["plot"], args.report_only))
        return 0
    try:
        res, missing = run(args)
        os.makedirs(args.out_dir, exist_ok=True)
        base = os.path.join(args.out_dir, args.name)
        plot_note = peers_report.write_plot(res, base + ".png")
        if plot_note != "written":
            if args.require_all:
                raise Failure("no plot: " + plot_note)
            log("SKIP the plot: " + plot_note)
        res["plot"] = plot_note
        res["name"] = args.name
        with open(base + ".json", "w") as f:
            json.dump(res, f, indent=1)
            f.write("\n")
        with open(base + ".md", "w") as f:
            f.write(peers_report.markdown(res))
        log("wrote %s.json, %s.md%s" % (base, base, ", %s.png" % base if plot_note == "written" else ""))
    except Failure as e:
        log("FAIL: %s" % e)
        return 1
    if missing:
        print("SKIP: the mesh route did not run: " + missing)
        return SKIP
    return 0


if __name__ == "__main__":
    sys.exit(main())
