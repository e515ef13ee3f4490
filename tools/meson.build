# Command-line programs installed with the library (zstd's programs/,
# libxkbcommon's tools/): isocast-render renders any volume the library reads.
isocast_render = executable('isocast-render', 'isocast_render.c',
  dependencies: [isocast_dep, m_dep],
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
test('render-bad-option', isocast_render, args: ['--no-such-option'], suite: 'tools',
  should_fail: true)
# --input (NIfTI-1, MetaImage, NRRD told apart by content) and the data-file
# confinement, with files the script writes itself.
cli_py = find_program('python3', required: false)
if cli_py.found()
  test('render-input', cli_py, suite: 'tools',
    args: [files('../tests/cli_input_test.py'), isocast_render.full_path(), out / 'cli-input'],
    depends: isocast_render)
endif
