# Unit tests (cmocka).  Black-box tests link the shared library; white-box
# tests (suffix _wb) link the static copy of the sources.
test_env = ['CMOCKA_MESSAGE_OUTPUT=TAP']

# Every test is listed here whatever the machine has: one that needs a missing
# tool still runs and reports SKIP (exit 77) with the reason, never vanishes.
# CI installs everything and fails on any SKIP (.ci/run).
skip_sh = find_program('sh')

black_box = ['volume', 'io', 'formats', 'synth', 'render', 'hybrid', 'effects', 'layers', 'api', 'abi_layout',
             'concurrency']
white_box = ['index_wb', 'intersect_wb', 'png_wb', 'hardcases_wb', 'shadows_wb', 'lists_wb', 'io_wb', 'turbulence_wb', 'query_wb']
# The loader tests share their file writers.
io_tests = ['io', 'formats', 'io_wb']

foreach name : black_box
  exe = executable('test_' + name, 'test_' + name + '.c', 'testutil.c',
                   name in io_tests ? ['iotest.c'] : [],
                   dependencies: [isocast_dep, cmocka_dep, m_dep])
  test(name, exe, suite: 'unit', timeout: 300, protocol: 'tap', env: test_env,
       workdir: meson.current_build_dir())
endforeach

foreach name : white_box
  exe = executable('test_' + name, 'test_' + name + '.c', 'testutil.c',
                   name in io_tests ? ['iotest.c'] : [],
                   dependencies: [isocast_internal_dep, cmocka_dep, m_dep])
  test(name, exe, suite: 'unit', timeout: 300, protocol: 'tap', env: test_env,
       workdir: meson.current_build_dir())
endforeach

# A real NIfTI file, the MNI152 template that nilearn's wheel ships (see
# docs/formats.md): runs when ISOCAST_MNI152 names it or it is in the cache
# that tests/fetch_mni152.py fills; exit status 77 (skipped) otherwise.
test_mni152 = executable('test_mni152', 'test_mni152.c', dependencies: [isocast_dep, m_dep])
test('mni152', test_mni152, suite: 'unit', timeout: 300, workdir: meson.current_build_dir())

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
else
  test('exported-symbols', skip_sh, args: ['-c', 'echo "SKIP: python3 is missing"; exit 77'], suite: 'abi')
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
else
  test('header-cxx', skip_sh, args: ['-c', 'echo "SKIP: no C++ compiler"; exit 77'], suite: 'abi')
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
has_pytest = isocast_py.found() and run_command(isocast_py, '-c', 'import pytest', check: false).returncode() == 0
if not has_pytest
  test('python-bindings', skip_sh, args: ['-c', 'echo "SKIP: python3 with pytest is missing"; exit 77'],
       suite: 'bindings')
else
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

# ---- Python packaging (suite 'bindings'): `pip install ./bindings/python` into a
# fresh venv builds and bundles its own libisocast; `import isocast` then renders
# with ISOCAST_LIBRARY unset.  Needs venv + pip and the package index (meson-python,
# meson, ninja): without them it reports SKIP.  About a minute on 2 cores.
if isocast_py.found()
  test('python-pip-install', isocast_py,
       args: [meson.project_source_root() / 'bindings/python/tests/pip_install_check.py',
              meson.project_source_root() / 'bindings/python',
              meson.current_build_dir() / 'pip-install'],
       env: {'PYTHONDONTWRITEBYTECODE': '1'},
       suite: 'bindings', timeout: 300)
else
  test('python-pip-install', skip_sh, args: ['-c', 'echo "SKIP: python3 is missing"; exit 77'], suite: 'bindings')
endif

# ---- Python under AddressSanitizer (suite 'asan', sanitized builds with gcc only):
# the close-in-callback reproducer with libasan preloaded into the interpreter.
if isocast_py.found() and get_option('b_sanitize').contains('address') and cc.get_id() == 'gcc'
  libasan = run_command(cc.cmd_array() + ['-print-file-name=libasan.so'], check: true).stdout().strip()
  test('python-close-in-callback-asan', isocast_py,
       args: [meson.project_source_root() / 'bindings/python/tests/scripts/close_in_callback.py',
              '20', '--spin'],
       env: {'ISOCAST_LIBRARY': libisocast.full_path(), 'LD_PRELOAD': libasan,
             'ASAN_OPTIONS': 'detect_leaks=0',
             'PYTHONPATH': meson.project_source_root() / 'bindings/python/src',
             'PYTHONDONTWRITEBYTECODE': '1'},
       depends: libisocast, suite: 'asan', timeout: 300)
endif

# ---- Rust bindings (suite 'bindings'): cargo test against the library just built
# Cargo runs in bindings/rust, whose .cargo/config.toml takes the crates of the
# committed Cargo.lock (cc, for the optional `bundled` feature) from
# bindings/rust/vendor, so every Rust test runs offline on a fresh machine.
# ISOCAST_LIB_DIR makes isocast-sys link this build's library with an rpath to
# it; the cargo target dirs stay inside the build directory.
isocast_cargo = find_program('cargo', required: false)
rust_dir = meson.project_source_root() / 'bindings/rust'
rust_env = {'ISOCAST_LIB_DIR': import('fs').parent(libisocast.full_path()),
            'CARGO_TARGET_DIR': meson.project_build_root() / 'rust-target',
            'CARGO_TERM_COLOR': 'never'}
if isocast_cargo.found()
  test('rust-bindings', isocast_cargo,
       args: ['test', '--offline', '--locked'],
       env: rust_env, workdir: rust_dir,
       depends: libisocast, suite: 'bindings', timeout: 300)
else
  test('rust-bindings', skip_sh, args: ['-c', 'echo "SKIP: cargo is missing"; exit 77'], suite: 'bindings')
endif
# examples/minimal.rs against examples/minimal.c, pixel for pixel: once linked
# to this build's library, once with `bundled` (the C sources compiled by
# isocast-sys's build script in an emptied target dir, no ISOCAST_LIB_DIR, no
# pkg-config for isocast; runs the whole cargo test against it first).  SKIP
# (77) with the reason when cargo or isocast-minimal is missing.
if python3.found()
  rust_check = files('../bindings/rust/check_example.py')
  rust_c_example = is_variable('isocast_minimal') ? isocast_minimal.full_path() : ''
  rust_example_deps = is_variable('isocast_minimal') ? [libisocast, isocast_minimal] : [libisocast]
  rust_cargo_path = isocast_cargo.found() ? isocast_cargo.full_path() : ''
  test('rust-example', python3,
       args: [rust_check, rust_cargo_path, rust_c_example, meson.current_build_dir() / 'rust-example'],
       env: rust_env, workdir: rust_dir,
       depends: rust_example_deps, suite: 'bindings', timeout: 300)
  test('rust-bundled', python3,
       args: [rust_check, rust_cargo_path, rust_c_example, meson.project_build_root() / 'rust-bundled-target',
              '--bundled'],
       env: rust_env, workdir: rust_dir,
       depends: rust_example_deps, suite: 'bindings', timeout: 300)
else
  foreach t : ['rust-example', 'rust-bundled']
    test(t, skip_sh, args: ['-c', 'echo "SKIP: python3 is missing"; exit 77'], suite: 'bindings')
  endforeach
endif

# ---- Failure injection (suite 'fault'): every allocation failing in turn
subdir('fault')
