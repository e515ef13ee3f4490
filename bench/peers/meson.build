# The peers benchmark: isocast against the mesh route (VTK's flying edges, an
# Embree 3 BVH, a packet tracer), driven by peers_bench.py (see README.md).

# Exports a generated volume's samples, so the mesh route sees isocast's own.
isocast_peers_samples = executable('isocast-peers-samples', 'peers_samples.c',
  dependencies: [isocast_dep])

# Embree 3: Debian's libembree-dev ships no pkg-config file, so look for the
# library and its header when the dependency lookup finds nothing.
embree_dep = dependency('', required: false)
if not get_option('embree').disabled()
  embree_dep = dependency('embree3', required: false)
  if not embree_dep.found()
    embree_dep = cc.find_library('embree3', has_headers: ['embree3/rtcore.h'],
                                 required: get_option('embree'))
  endif
endif
if embree_dep.found()
  isocast_peers_embree = executable('isocast-peers-embree', 'peers_embree.c',
    dependencies: [embree_dep, threads_dep, m_dep])
endif

# The smoke run (32^3 volumes, 64x64 images, one frame): SKIP (77) without
# python3, vtk or the Embree program, unless ISOCAST_REQUIRE_ALL=1
# (set by .ci/run) makes a missing piece an error.
peers_python = find_program('python3', required: false)
peers_env = {'ISOCAST_LIBRARY': libisocast.full_path(), 'PYTHONDONTWRITEBYTECODE': '1',
             'MPLBACKEND': 'Agg'}
peers_depends = [libisocast, isocast_peers_samples]
if embree_dep.found()
  peers_depends += isocast_peers_embree
endif
if peers_python.found()
  test('bench-peers-smoke', peers_python, suite: 'bench', timeout: 120,
    args: [files('peers_bench.py'), '--smoke', '--build-dir', meson.project_build_root(),
           '--out-dir', meson.current_build_dir() / 'smoke',
           '--oracle', isocast_bench_oracle.full_path()],
    env: peers_env, depends: peers_depends + [isocast_bench_oracle])
else
  test('bench-peers-smoke', find_program('sh'), suite: 'bench',
    args: ['-c', 'echo "SKIP: python3 not found"; exit 77'])
endif
