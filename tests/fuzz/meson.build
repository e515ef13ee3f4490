# libFuzzer harnesses (meson option -Dfuzz=true, clang only).  Each harness
# links its own copy of the library's sources built with the fuzzer's
# coverage instrumentation and ASan + UBSan (UBSan findings abort, so the
# fuzzer sees them as crashes).  tests/fuzz/run.sh replays the corpus and
# fuzzes for a bounded time (.ci/run); the 'fuzz' suite replays the corpus.
if cc.get_id() != 'clang'
  error('-Dfuzz=true needs clang: CC=clang meson setup build-fuzz -Dfuzz=true')
endif

fuzz_cflags = ['-fsanitize=fuzzer-no-link,address,undefined', '-fno-sanitize-recover=undefined',
               '-fno-omit-frame-pointer', '-g', '-DISOCAST_STATIC']
fuzz_ldflags = ['-fsanitize=fuzzer,address,undefined']

isocast_fuzz_lib = static_library('isocast_fuzz', isocast_sources, isocast_version_h,
  c_args: fuzz_cflags,
  include_directories: [isocast_inc, isocast_src_inc],
  dependencies: isocast_deps,
  install: false)

fuzz_run = find_program('run.sh')
fuzz_harnesses = {}
foreach name : ['nrrd', 'raw', 'volume', 'settings']
  exe = executable('fuzz_' + name, 'fuzz_' + name + '.c', 'fuzz_common.c',
    c_args: fuzz_cflags,
    link_args: fuzz_ldflags,
    link_with: isocast_fuzz_lib,
    include_directories: isocast_inc,
    dependencies: isocast_deps)
  fuzz_harnesses += {name: exe}
  # Every corpus input once (no fuzzing): a crash fails the test.
  test('fuzz-corpus-' + name, fuzz_run,
       args: ['replay', exe.full_path(), meson.current_source_dir() / 'corpus' / name],
       depends: exe, suite: 'fuzz', timeout: 300)
endforeach
