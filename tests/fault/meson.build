# Failure injection (suite 'fault'): a copy of the library's sources in which
# malloc, calloc, realloc, strdup, free and pthread_create go through the
# counting hooks of fault_alloc.c (force-included fault_alloc.h), and a driver
# that fails every hooked call of each scenario in turn.
isocast_fault_lib = static_library('isocast_fault', isocast_sources, isocast_version_h,
  c_args: ['-DISOCAST_STATIC', '-include', meson.current_source_dir() / 'fault_alloc.h'],
  include_directories: [isocast_inc, isocast_src_inc],
  dependencies: isocast_deps,
  install: false,
  build_by_default: false)

test_fault = executable('test_fault', 'test_fault.c', 'fault_alloc.c',
  c_args: ['-DISOCAST_STATIC'],
  link_with: isocast_fault_lib,
  include_directories: isocast_inc,
  dependencies: [isocast_deps, cmocka_dep])
test('fault-injection', test_fault, suite: 'fault', timeout: 600, protocol: 'tap', env: test_env,
     workdir: meson.current_build_dir())
