"""minimal.py - the Python twin of minimal.c: generate a volume, build its
index, render one frame and save it as a PNG (the same file minimal.c writes).

    python3 examples/minimal.py [out.png]        (default: minimal_py.png)

Needs the isocast package (pip install bindings/python) and libisocast.so.0
on the loader's path or named by $ISOCAST_LIBRARY.  Failures raise
isocast.IsocastError, which carries the status name and the library's message.
"""
import os
import sys

try:
    import isocast
except ModuleNotFoundError:          # run from a source checkout, not installed
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                    "..", "bindings", "python", "src"))
    import isocast


def main(argv):
    path = argv[1] if len(argv) > 1 else "minimal_py.png"
    # The classic 64^3 Marschner-Lobb test signal; its suggested isovalue
    # (0.5) becomes the renderer's default, so no ISOVALUE is set below.
    with isocast.Volume.generate(isocast.Generator.MARSCHNER_LOBB, (64, 64, 64)) as volume, \
            isocast.Index(volume) as index, \
            isocast.Renderer(index) as r:                  # Index(volume): defaults
        r.set(isocast.Param.IMAGE_WIDTH, 512)
        r.set(isocast.Param.IMAGE_HEIGHT, 512)
        r.set_orbit(60.0, 30.0, 1.0)
        r.render()
        r.write_png(path)
    print("wrote %s" % path)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except isocast.IsocastError as e:
        print("isocast-minimal.py: %s: %s" % (e.status, e.message), file=sys.stderr)
        sys.exit(1)
