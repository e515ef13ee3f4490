# Example programs, linked against the shared library exactly as a user would.
isocast_minimal = executable('isocast-minimal', 'minimal.c',
  dependencies: isocast_dep)

isocast_render = executable('isocast-render', 'isocast_render.c',
  dependencies: [isocast_dep, m_dep],
  install: true)

# Smoke tests: each run renders a small frame into the build directory; the
# last one must fail (an unknown option is a usage error, exit status 2).
out = meson.current_build_dir()
test('minimal', isocast_minimal, args: [out / 'test-minimal.png'], suite: 'examples')
test('render-sphere', isocast_render, suite: 'examples',
  args: ['--gen', 'sphere', '--gen-size', '32', '--size', '64x48', '--threads', '2',
         '-o', out / 'test-sphere.png', '--depth-png', out / 'test-sphere-depth.png',
         '--depth-raw', out / 'test-sphere-depth.f32'])
test('render-json', isocast_render, suite: 'examples',
  args: ['--gen', 'torus', '--gen-size', '24', '--size', '40x40', '--json', '--repeat', '2',
         '-o', out / 'test-torus.png'])
test('render-help', isocast_render, args: ['--help'], suite: 'examples')
test('render-bad-option', isocast_render, args: ['--no-such-option'], suite: 'examples',
  should_fail: true)

# The scene API on a CT-like head phantom (bench/phantom.c) and on the
# turbulence: the images of the README's "Effects" section (docs/images/),
# rendered here at a small size (the optional second argument).
isocast_ct_scene = executable('isocast-ct-scene', 'ct_scene.c', files('../bench/phantom.c'),
  include_directories: include_directories('../bench'),
  dependencies: [isocast_dep, threads_dep, m_dep])
isocast_sim_scene = executable('isocast-sim-scene', 'sim_scene.c',
  dependencies: [isocast_dep, m_dep])
test('ct-scene', isocast_ct_scene, args: [out / 'test-ct-scene.png', '96'], suite: 'examples')
test('sim-scene', isocast_sim_scene, args: [out / 'test-sim-scene.png', '96'], suite: 'examples')
