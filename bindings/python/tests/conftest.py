"""Shared fixtures.  The library comes from $ISOCAST_LIBRARY (meson sets it to
the fresh build); from a source checkout without it, build/libisocast.so.0 is
used, and the package from ../src when it is not installed."""
import importlib.util
import os
import pathlib
import subprocess
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[2]
# the header the drift tests compare with; ISOCAST_HEADER overrides (an installed one)
HEADER = pathlib.Path(os.environ.get("ISOCAST_HEADER")
                      or REPO / "include" / "isocast" / "isocast.h")

if not os.environ.get("ISOCAST_LIBRARY"):
    _built = REPO / "build" / "libisocast.so.0"
    if _built.exists():
        os.environ["ISOCAST_LIBRARY"] = str(_built)
if importlib.util.find_spec("isocast") is None:
    sys.path.insert(0, str(HERE.parent / "src"))

import isocast  # noqa: E402
from isocast import _ffi  # noqa: E402

W, H = 48, 40          # small frames keep the whole suite at a few seconds


@pytest.fixture
def volume():
    v = isocast.Volume.generate(isocast.Generator.MARSCHNER_LOBB, 24)
    yield v
    v.close()


@pytest.fixture
def index(volume):
    x = isocast.Index(volume)
    yield x
    x.close()


def configure(r, w=W, h=H, threads=2):
    r.set(isocast.Param.IMAGE_WIDTH, w)
    r.set(isocast.Param.IMAGE_HEIGHT, h)
    r.set(isocast.Param.NUM_THREADS, threads)
    return r


@pytest.fixture
def renderer(index):
    r = configure(isocast.Renderer(index))
    yield r
    r.close()


def header_text():
    if not HEADER.exists():
        pytest.skip("isocast.h not found (tests run outside the source tree)")
    return HEADER.read_text()


def run_python(code, block_numpy=False, timeout=60):
    """Runs `code` in a fresh interpreter that imports the same isocast package
    and library as this one; returns the CompletedProcess."""
    env = dict(os.environ)
    pkg_parent = str(pathlib.Path(isocast.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([pkg_parent] + [p for p in [env.get("PYTHONPATH")] if p])
    lib = _ffi.LIBRARY_PATH
    if os.path.exists(lib):
        lib = os.path.abspath(lib)
    env["ISOCAST_LIBRARY"] = lib
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    prelude = "import sys\nsys.modules['numpy'] = None\n" if block_numpy else ""
    return subprocess.run([sys.executable, "-c", prelude + code], env=env, timeout=timeout,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True)
