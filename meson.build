project('isocast', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.0.0',
  default_options: ['c_std=c99', 'warning_level=3', 'buildtype=release', 'b_ndebug=if-release'])

# ABI version: bumped only on an incompatible change, never derived from 'version'.
isocast_soversion = '0'

cc = meson.get_compiler('c')
add_project_arguments(cc.get_supported_arguments(
  '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes',
  '-D_XOPEN_SOURCE=700'), language: 'c')   # POSIX.1-2008 with XSI (realpath)

threads_dep = dependency('threads')
png_dep     = dependency('libpng')
zlib_dep    = dependency('zlib')
m_dep       = cc.find_library('m', required: false)

subdir('include/isocast')                       # defines isocast_version_h
isocast_inc = include_directories('include')
isocast_src_inc = include_directories('src')

isocast_sources = files(
  'src/status.c', 'src/volume.c', 'src/io_read.c', 'src/io_common.c', 'src/io_raw.c',
  'src/io_nrrd.c', 'src/io_nifti.c', 'src/io_metaimage.c', 'src/io_load.c', 'src/synth.c', 'src/turbulence.c',
  'src/phantom.c',
  'src/blocks.c', 'src/bono.c', 'src/index.c',
  'src/camera.c', 'src/intersect.c', 'src/traverse.c', 'src/query.c', 'src/shade.c',
  'src/walk.c', 'src/lists.c', 'src/schedule.c', 'src/cast.c', 'src/effects.c',
  'src/pool.c', 'src/framebuffer.c', 'src/png.c',
  'src/settings.c', 'src/plan.c', 'src/frame.c', 'src/renderer.c')
isocast_map = meson.current_source_dir() / 'src' / 'isocast.map'
isocast_deps = [threads_dep, png_dep, zlib_dep, m_dep]

libisocast = library('isocast', isocast_sources, isocast_version_h,
  version: meson.project_version(),
  soversion: isocast_soversion,
  gnu_symbol_visibility: 'hidden',
  c_args: ['-DISOCAST_BUILDING_LIBRARY'],
  include_directories: isocast_inc,
  link_args: cc.get_supported_link_arguments('-Wl,--version-script=' + isocast_map),
  link_depends: 'src/isocast.map',
  dependencies: isocast_deps,
  install: true)

isocast_dep = declare_dependency(link_with: libisocast, include_directories: isocast_inc,
                                 sources: isocast_version_h)
meson.override_dependency('isocast', isocast_dep)

# White-box tests link a static copy of the sources, never a widened export list.
isocast_internal = static_library('isocast_internal', isocast_sources, isocast_version_h,
  c_args: ['-DISOCAST_STATIC'],
  include_directories: [isocast_inc, isocast_src_inc],
  dependencies: isocast_deps,
  install: false,
  build_by_default: false)
isocast_internal_dep = declare_dependency(link_with: isocast_internal,
  include_directories: [isocast_inc, isocast_src_inc], sources: isocast_version_h,
  compile_args: ['-DISOCAST_STATIC'], dependencies: isocast_deps)

install_headers('include/isocast/isocast.h', subdir: 'isocast')

import('pkgconfig').generate(libisocast,
  name: 'isocast',
  description: 'Isosurface ray tracer for 3D scalar volumes')

if get_option('tools')
  subdir('tools')
endif
if get_option('examples')
  subdir('examples')
endif
if get_option('bench')
  subdir('bench')
endif
if get_option('fuzz')
  subdir('tests/fuzz')
endif
cmocka_dep = dependency('cmocka', required: get_option('tests'))
if cmocka_dep.found()
  subdir('tests')
endif

# ABI baseline: `meson compile -C build-abi abi-dump` (a debugoptimized build)
# at release time only; CI compares every build with it (see .ci/run).
abidw = find_program('abidw', required: false)
if abidw.found()
  run_target('abi-dump', command: [abidw,
    '--no-corpus-path', '--no-comp-dir-path', '--short-locs',
    '--headers-dir', meson.project_source_root() / 'include/isocast',
    '--out-file', meson.project_source_root() / 'tests/abi/libisocast.so.' + isocast_soversion + '.abi',
    libisocast])
endif
