# Example programs, linked against the shared library exactly as a user would.
isocast_minimal = executable('isocast-minimal', 'minimal.c',
  dependencies: isocast_dep)

# Smoke tests: each run renders a small frame into the build directory.
out = meson.current_build_dir()
test('minimal', isocast_minimal, args: [out / 'test-minimal.png'], suite: 'examples')

# The scene API on the CT-like head phantom (ISOCAST_GEN_HEAD_PHANTOM) and on the
# turbulence: the images of the README's "Effects" section (docs/images/),
# rendered here at a small size (the optional second argument).
isocast_ct_scene = executable('isocast-ct-scene', 'ct_scene.c',
  dependencies: [isocast_dep, m_dep])
isocast_sim_scene = executable('isocast-sim-scene', 'sim_scene.c',
  dependencies: [isocast_dep, m_dep])
test('ct-scene', isocast_ct_scene, args: [out / 'test-ct-scene.png', '96'], suite: 'examples')
test('sim-scene', isocast_sim_scene, args: [out / 'test-sim-scene.png', '96'], suite: 'examples')
