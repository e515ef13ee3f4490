# Unit tests (cmocka).  Black-box tests link the shared library; white-box
# tests (suffix _wb) link the static copy of the sources.
test_env = ['CMOCKA_MESSAGE_OUTPUT=TAP']

black_box = ['volume', 'io', 'synth', 'render', 'hybrid', 'api']
white_box = ['index_wb', 'intersect_wb', 'png_wb']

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
