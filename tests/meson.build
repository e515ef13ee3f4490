# Unit tests (cmocka).  Black-box tests link the shared library; white-box
# tests (suffix _wb) link the static copy of the sources.
test_env = ['CMOCKA_MESSAGE_OUTPUT=TAP']

black_box = ['volume', 'io', 'synth', 'render', 'hybrid', 'api', 'abi_layout']
white_box = ['index_wb', 'intersect_wb', 'png_wb', 'hardcases_wb']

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
