# Unit tests (cmocka).  Black-box tests link the shared library; white-box
# tests (suffix _wb) link the static copy of the sources.
test_env = ['CMOCKA_MESSAGE_OUTPUT=TAP']

black_box = ['volume', 'io', 'synth', 'render', 'hybrid', 'effects', 'api', 'abi_layout', 'concurrency']
white_box = ['index_wb', 'intersect_wb', 'png_wb', 'hardcases_wb', 'shadows_wb']

foreach name : black_box
  if import('fs').exists('test_' + name + '.c')
    exe = executable('test_' + name, 'test_' + name + '.c', 'testutil.c',
                     dependencies: [isocast_dep, cmocka_dep, m_dep])
    test(name, exe, suite: 'unit', timeout: 300, protocol: 'tap', env: test_env,
         workdir: meson.current_build_dir())
  endif
endforeach

foreach name : white_box
  if import('fs').exists('test_' + name + '.c')
    exe = executable('test_' + name, 'test_' + name + '.c', 'testutil.c',
                     dependencies: [isocast_internal_dep, cmocka_dep, m_dep])
    test(name, exe, suite: 'unit', timeout: 300, protocol: 'tap', env: test_env,
         workdir: meson.current_build_dir())
  endif
endforeach

# ---- ABI checks (suite 'abi') -----------------------------------------------
# (a) src/isocast.map == the ISOCAST_API declarations, (b) the built library
# exports only (and all of) them.
python3 = find_program('python3', required: false)
nm_prog = find_program('nm', required: false)
if python3.found()
  test('exported-symbols', python3,
       args: [files('check_symbols.py'), meson.project_source_root(), libisocast.full_path(),
              nm_prog.found() ? nm_prog.full_path() : ''],
       depends: libisocast, suite: 'abi')
endif

# The public header as strict C99 and C++11.  The *-strict tests run the
# compiler at test time with explicit flags and -Werror, so a warning in the
# header fails a test instead of breaking everyone's build; the executables
# (the same flags without -Werror) check that the header links and that the
# runtime version matches the header's.
header_warn = ['-Wall', '-Wextra', '-pedantic']
header_incs = ['-I' + (meson.project_source_root() / 'include'),
               '-I' + (meson.project_build_root() / 'include')]

header_langs = [['c', 'header_c99.c', '-std=c99']]
if add_languages('cpp', required: false, native: false)
  header_langs += [['cpp', 'header_cxx.cpp', '-std=c++11']]
endif
foreach hl : header_langs
  lang = hl[0]
  name = lang == 'c' ? 'header-c99' : 'header-cxx'
  comp_cmd = meson.get_compiler(lang).cmd_array()
  comp_args = []
  foreach a : comp_cmd
    if a != comp_cmd[0]
      comp_args += a
    endif
  endforeach
  test(name + '-strict', find_program(comp_cmd[0]),
       args: comp_args + [hl[2]] + header_warn + ['-Werror', '-fsyntax-only'] + header_incs +
             [files(hl[1])],
       suite: 'abi')
  exe = executable(name.underscorify(), hl[1],
                   dependencies: isocast_dep,
                   override_options: lang == 'c' ? ['c_std=c99'] : ['cpp_std=c++11'],
                   c_args: header_warn, cpp_args: header_warn)
  test(name, exe, suite: 'abi')
endforeach

# ---- Python bindings (suite 'bindings'): pytest against the library just built
isocast_py = find_program('python3', required: false)
if isocast_py.found() and run_command(isocast_py, '-c', 'import pytest',
                                      check: false).returncode() == 0
  test('python-bindings', isocast_py,
       args: ['-m', 'pytest', '-q', '-p', 'no:cacheprovider',
              meson.project_source_root() / 'bindings/python/tests'],
       env: {'ISOCAST_LIBRARY': libisocast.full_path(),
             'PYTHONPATH': meson.project_source_root() / 'bindings/python/src',
             'PYTHONDONTWRITEBYTECODE': '1'},
       # isocast-minimal: a test compares its PNG with examples/minimal.py's
       depends: is_variable('isocast_minimal') ? [libisocast, isocast_minimal] : [libisocast],
       suite: 'bindings', timeout: 120)
endif

# ---- Rust bindings (suite 'bindings'): cargo test against the library just built
# bindings/rust has no crate dependencies (Cargo.lock is committed), so this
# runs offline.  ISOCAST_LIB_DIR makes isocast-sys link this build's library
# with an rpath to it; the cargo target dir stays inside the build directory.
isocast_cargo = find_program('cargo', required: false)
if isocast_cargo.found()
  test('rust-bindings', isocast_cargo,
       args: ['test', '--offline', '--locked',
              '--manifest-path', meson.project_source_root() / 'bindings/rust/Cargo.toml'],
       env: {'ISOCAST_LIB_DIR': import('fs').parent(libisocast.full_path()),
             'CARGO_TARGET_DIR': meson.project_build_root() / 'rust-target',
             'CARGO_TERM_COLOR': 'never'},
       # isocast-minimal: a test compares its PNG with the same calls made from Rust
       depends: is_variable('isocast_minimal') ? [libisocast, isocast_minimal] : [libisocast],
       suite: 'bindings', timeout: 600)
endif

# ---- Failure injection (suite 'fault'): every allocation failing in turn
subdir('fault')
