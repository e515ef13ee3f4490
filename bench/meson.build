# Benchmarks, linked against the shared library exactly as a user would.
# plot.c (a tiny PNG line/scatter plotter) is shared by the benchmark programs.
bench_plot = static_library('isocast_bench_plot', 'plot.c',
  dependencies: [png_dep, m_dep],
  install: false)

# benchutil.c: the infrastructure the benchmark programs share (option parsing,
# timing, medians, markdown tables, JSON helpers, the machine description).
bench_util = static_library('isocast_bench_util', 'benchutil.c',
  dependencies: [isocast_dep, m_dep],
  install: false)

isocast_bench_hybrid = executable('isocast-bench-hybrid', 'hybrid_bench.c',
  link_with: [bench_plot, bench_util],
  dependencies: [isocast_dep, png_dep, m_dep])

# Benchmarks are run by hand (see docs/bench/); the one smoke test below only
# proves that the program runs end to end and writes its three outputs.
bench_out = meson.current_build_dir()
test('bench-hybrid-smoke', isocast_bench_hybrid, suite: 'bench', timeout: 120,
  args: ['--dataset', 'ml', '--size', '32', '--image', '64', '--repeat', '1', '--views', 'far',
         '--sweep', '--kmax', '4',
         '--json', bench_out / 'bench-hybrid-smoke.json',
         '--markdown', bench_out / 'bench-hybrid-smoke.md',
         '--plot', bench_out / 'bench-hybrid-smoke.png'])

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
  link_with: bench_plot,
  dependencies: [isocast_internal_dep, png_dep, m_dep, threads_dep])
test('bench-accuracy-smoke', isocast_bench_accuracy, suite: 'bench', timeout: 120,
  args: ['--quick', '--only', 'ml41,sphere41', '--image', '48', '--repeat', '1', '--grazing', '50',
         '--threads', '1',
         '--json', bench_out / 'bench-accuracy-smoke.json',
         '--markdown', bench_out / 'bench-accuracy-smoke.md',
         '--plot', bench_out / 'bench-accuracy-smoke.png'])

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

# isocast against the mesh route (VTK flying edges + Embree 3): bench/peers/.
subdir('peers')
