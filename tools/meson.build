# Command-line programs installed with the library (zstd's programs/,
# libxkbcommon's tools/): isocast-render renders any volume the library reads
# into files; isocast-viewer (with SDL2) shows it in a window.  Both parse
# the same options (tool_options.c) and set up the same scene (tool_scene.c).
tool_common = static_library('isocast_tool_common',
  'tool_options.c', 'tool_scene.c', 'tool_outputs.c', 'tool_png.c',
  dependencies: [isocast_dep, png_dep, m_dep],
  install: false)
tool_common_dep = declare_dependency(link_with: tool_common, dependencies: [isocast_dep, png_dep, m_dep])

isocast_render = executable('isocast-render', 'isocast_render.c',
  dependencies: tool_common_dep,
  install: true)

# Smoke tests: each run renders a small frame into the build directory.
out = meson.current_build_dir()
test('render-sphere', isocast_render, suite: 'tools',
  args: ['--gen', 'sphere', '--gen-size', '32', '--size', '64x48', '--threads', '2',
         '-o', out / 'test-sphere.png', '--depth-png', out / 'test-sphere-depth.png',
         '--depth-raw', out / 'test-sphere-depth.f32'])
test('render-json', isocast_render, suite: 'tools',
  args: ['--gen', 'torus', '--gen-size', '24', '--size', '40x40', '--json', '--repeat', '2',
         '-o', out / 'test-torus.png'])
test('render-help', isocast_render, args: ['--help'], suite: 'tools')

# The scene options and outputs, checked through --json and the written
# files (tests/cli_test.py), and the exact usage-error status and message.
python3 = find_program('python3', required: false)
if python3.found()
  foreach c : ['iso-single', 'surface-ids', 'clip-capped', 'clip-box', 'translucent', 'lights', 'effects',
               'background', 'usage-errors', 'help-lists-options', 'outputs-all-or-nothing',
               'wrapper-selftest']
    test('cli-' + c, python3, suite: 'tools', timeout: 120,
         args: [files('tests/cli_test.py'), isocast_render, c])
  endforeach
  test('render-bad-option', python3, suite: 'tools',
       args: [files('tests/expect_exit.py'), '2', '^isocast-render: unknown option \'--no-such-option\'\n',
              isocast_render, '--no-such-option'])
  # --input (NIfTI-1, MetaImage, NRRD told apart by content) and the data-file
  # confinement, with files the script writes itself.
  test('render-input', python3, suite: 'tools',
    args: [files('../tests/cli_input_test.py'), isocast_render.full_path(), out / 'cli-input'],
    depends: isocast_render)
endif

# isocast-viewer: an interactive window, built where SDL2 is found.
sdl2_dep = dependency('sdl2', required: false)
if sdl2_dep.found()
  isocast_viewer = executable('isocast-viewer', 'isocast_viewer.c', 'viewer_camera.c', 'viewer_frames.c',
    'viewer_script.c',
    dependencies: [tool_common_dep, sdl2_dep],
    install: true)
else
  message('isocast-viewer is not built: SDL2 was not found (install libsdl2-dev)')
endif

# The viewer under Xvfb, driven by tests/viewer.script: screenshots and its
# log show the surface drawn, each key's effect, the previews while dragging
# and a cancelled frame.  SKIP (77) without SDL2 or Xvfb.
if python3.found()
  test('viewer', python3, suite: 'tools', timeout: 120,
       args: [files('tests/viewer_test.py'), sdl2_dep.found() ? isocast_viewer : ''])
endif
