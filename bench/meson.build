# Benchmarks, linked against the shared library exactly as a user would.
# plot.c (a tiny PNG line/scatter plotter) is shared by the benchmark programs.
bench_plot = static_library('isocast_bench_plot', 'plot.c',
  dependencies: [png_dep, m_dep],
  install: false)

isocast_bench_hybrid = executable('isocast-bench-hybrid', 'hybrid_bench.c',
  link_with: bench_plot,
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
