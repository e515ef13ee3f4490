"""examples/minimal.py runs and writes the same PNG as examples/minimal.c."""
import os
import subprocess
import sys

import pytest

from isocast import _ffi
from conftest import REPO, run_python

EXAMPLE = REPO / "examples" / "minimal.py"


def test_minimal_example(tmp_path):
    if not EXAMPLE.exists():
        pytest.skip("examples/minimal.py not found (tests run outside the source tree)")
    out = tmp_path / "py.png"
    r = run_python("import runpy, sys\nsys.argv = [%r, %r]\nrunpy.run_path(%r, run_name='__main__')"
                   % (str(EXAMPLE), str(out), str(EXAMPLE)))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "wrote %s" % out
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[16:24] == bytes.fromhex("0000020000000200")
    # The C twin, when it was built next to the library (meson's build dir).
    c_example = os.path.join(os.path.dirname(os.path.abspath(_ffi.LIBRARY_PATH)), "examples",
                             "isocast-minimal")
    if not os.access(c_example, os.X_OK):
        pytest.skip("examples/isocast-minimal is not built next to the library")
    c_out = tmp_path / "c.png"
    subprocess.run([c_example, str(c_out)], check=True, stdout=subprocess.DEVNULL, timeout=60)
    assert c_out.read_bytes() == data


if sys.platform == "win32":                   # pragma: no cover
    pytestmark = pytest.mark.skip("POSIX paths")
