# The Python package: pure-Python ctypes bindings plus a private copy of
# libisocast built from this repository (meson-python runs this file for
# `pip install ./bindings/python` and for wheels).
#
# subprojects/isocast is a link to the repository root, so the library is built
# by the C project's own meson.build (its source list, flags and version
# script), as a release build without its tests, examples and benchmarks.
project('isocast-python',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.0.0',
  default_options: ['buildtype=release', 'b_ndebug=if-release'])

py = import('python').find_installation(pure: false)

if not import('fs').exists('subprojects/isocast/meson.build')
  error('the C library is built from the isocast repository (subprojects/isocast links to ' +
        'its root): build from a checkout, e.g. pip install ./bindings/python; an sdist ' +
        'does not carry the C sources')
endif

isocast_proj = subproject('isocast',
  default_options: ['tests=disabled', 'tools=false', 'examples=false', 'bench=false'])
libisocast = isocast_proj.get_variable('libisocast')
soversion = isocast_proj.get_variable('isocast_soversion')

pkg_dir = py.get_install_dir(pure: false) / 'isocast'

py.install_sources('src/isocast/__init__.py', 'src/isocast/_ffi.py',
                   subdir: 'isocast', pure: false)

# The library goes in the package under its soname, where isocast/_ffi.py
# looks for it after $ISOCAST_LIBRARY.
if host_machine.system() == 'darwin'
  bundled_name = 'libisocast.' + soversion + '.dylib'
else
  bundled_name = 'libisocast.so.' + soversion
endif
custom_target('bundled-libisocast',
  input: libisocast,
  output: bundled_name,
  command: [py, '-c', 'import shutil, sys; shutil.copyfile(sys.argv[1], sys.argv[2])',
            '@INPUT@', '@OUTPUT@'],
  install: true,
  install_dir: pkg_dir,
  install_tag: 'runtime')
