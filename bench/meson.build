# Benchmarks, linked against the shared library exactly as a user would.

# benchutil.c: the infrastructure the benchmark programs share (option parsing,
# timing, medians, markdown tables, JSON helpers, the machine description).
bench_util = static_library('isocast_bench_util', 'benchutil.c',
  dependencies: [isocast_dep, m_dep],
  install: false)

isocast_bench_hybrid = executable('isocast-bench-hybrid', 'hybrid_bench.c',
  link_with: bench_util,
  dependencies: [isocast_dep, m_dep])

# Benchmarks are run by hand (see docs/bench/); the one smoke test below only
# proves that the program runs end to end and writes its outputs (the figure:
# bench-hybrid-plot below).
bench_out = meson.current_build_dir()
test('bench-hybrid-smoke', isocast_bench_hybrid, suite: 'bench', timeout: 120,
  args: ['--dataset', 'ml', '--size', '32', '--image', '64', '--repeat', '1', '--views', 'far',
         '--sweep', '--kmax', '4',
         '--json', bench_out / 'bench-hybrid-smoke.json',
         '--markdown', bench_out / 'bench-hybrid-smoke.md'])

# Thread scaling per scheduler (the paper's section 6.6, Tables 10 and 11).
isocast_bench_scaling = executable('isocast-bench-scaling', 'scaling_bench.c',
  link_with: bench_util,
  dependencies: [isocast_dep, m_dep])

test('bench-scaling-smoke', isocast_bench_scaling, suite: 'bench', timeout: 120,
  args: ['--dataset', 'ml', '--size', '32', '--images', '64', '--repeat', '1', '--views', 'far',
         '--threads-max', '2',
         '--json', bench_out / 'bench-scaling-smoke.json',
         '--markdown', bench_out / 'bench-scaling-smoke.md'])

# isocast-bench-accuracy: accuracy against time of every intersection method,
# level and precision (docs/accuracy.md).  White box: it links the static copy
# of the sources to re-trace each pixel in double through the internal tracer.
isocast_bench_accuracy = executable('isocast-bench-accuracy', 'accuracy_bench.c',
  dependencies: [isocast_internal_dep, m_dep, threads_dep])
test('bench-accuracy-smoke', isocast_bench_accuracy, suite: 'bench', timeout: 120,
  args: ['--quick', '--only', 'ml41,sphere41', '--image', '48', '--repeat', '1', '--grazing', '50',
         '--threads', '1',
         '--json', bench_out / 'bench-accuracy-smoke.json',
         '--markdown', bench_out / 'bench-accuracy-smoke.md'])

# bench/plot.py draws the figures of the two benchmarks above from their JSON
# with matplotlib, and --check reads them back against the JSON.  Meson has no
# test-on-test dependency: priority -100 starts these after every other test
# and is_parallel: false waits until all of those have finished, so they read
# the JSON that the smoke tests above have just written.  Without matplotlib
# plot.py exits 77 (SKIP), or fails when ISOCAST_REQUIRE_ALL=1 (as in CI).
bench_python = find_program('python3', required: false)
if bench_python.found()
  foreach b : ['hybrid', 'accuracy']
    test('bench-' + b + '-plot', bench_python, suite: 'bench', timeout: 120,
      args: [files('plot.py'), bench_out / 'bench-' + b + '-smoke.json', bench_out / 'bench-' + b + '-smoke.png',
             '--check'],
      priority: -100, is_parallel: false)
  endforeach
endif

# isocast-bench-layout: borrowed arrays read in the caller's linear layout
# against the library's 4^3 bricks (docs/performance.md, "Sample layout").
isocast_bench_layout = executable('isocast-bench-layout', 'layout_bench.c',
  dependencies: [isocast_dep])
test('bench-layout-smoke', isocast_bench_layout, suite: 'bench', timeout: 60,
  args: ['--size', '24', '--image', '32', '--repeat', '1', '--threads', '1'])

# isocast-bench-effects: the cost of each effect of the scene API alone and in
# combinations, against the base frame, on the CT-like head phantom
# (ISOCAST_GEN_HEAD_PHANTOM) and the turbulence (docs/bench/effects.md).
isocast_bench_effects = executable('isocast-bench-effects', 'effects_bench.c',
  link_with: bench_util,
  dependencies: [isocast_dep, threads_dep, m_dep])
test('bench-effects-smoke', isocast_bench_effects, suite: 'bench', timeout: 120,
  args: ['--size', '24', '--image', '48', '--repeat', '1',
         '--json', bench_out / 'bench-effects-smoke.json',
         '--markdown', bench_out / 'bench-effects-smoke.md'])

# isocast-bench-base: the base frame with the pre-effects API only, so that
# bench/compare_base.sh can run it against the library before the effects and
# against this one (docs/bench/effects_base.md).
isocast_bench_base = executable('isocast-bench-base', 'base_bench.c',
  dependencies: [isocast_dep, threads_dep, m_dep])
test('bench-base-smoke', isocast_bench_base, suite: 'bench', timeout: 60,
  args: ['--size', '24', '--image', '48', '--frames', '1'])

# isocast-bench-gen: generator throughput (samples/s per thread) and a hash of
# the samples, so an optimised generator can be shown to give the same bytes.
isocast_bench_gen = executable('isocast-bench-gen', 'gen_bench.c',
  link_with: bench_util,
  dependencies: [isocast_dep, m_dep])
test('bench-gen-smoke', isocast_bench_gen, suite: 'bench', timeout: 60,
  args: ['--size', '16', '--repeat', '1'])

# isocast-bench-soak: thousands of frames changing isovalue and view, and
# hundreds of whole create/render/release cycles; fails (exit 3) if the
# resident set grows after the warm-up (docs/bench/soak.md).
isocast_bench_soak = executable('isocast-bench-soak', 'soak_bench.c',
  dependencies: [isocast_dep, m_dep])
test('bench-soak-smoke', isocast_bench_soak, suite: 'bench', timeout: 120,
  args: ['--frames', '300', '--cycles', '20', '--size', '24', '--image', '32', '--threads', '2',
         '--sample-every', '50', '--warmup', '30', '--max-slope-kb', '1024'])

# isocast-bench-oracle: the physical-limit row of the peers benchmark (handed
# each pixel's hit cell, it only solves and shades it).  White box, like the
# accuracy benchmark.  Its smoke run is the peers driver's (bench/peers).
isocast_bench_oracle = executable('isocast-bench-oracle', 'oracle_bench.c',
  dependencies: [isocast_internal_dep, m_dep, threads_dep])

# isocast against the mesh route (VTK flying edges + Embree 3): bench/peers/.
subdir('peers')
