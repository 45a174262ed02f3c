#!/usr/bin/env bash
# libFuzzer runs of flexrom's readers (tools/fuzz/README.md).
#   tools/fuzz.sh [TARGET|all] [SECONDS]     default: all targets, 1200 s each, one after another
# Targets: bdf surface_csv surface_fluent surface_hdf5 toml reduced_model.
# Builds build-fuzz/ with clang (the readers with -fsanitize=fuzzer,address,undefined, linked with
# the gcc build's other libraries: tools/fuzz/CMakeLists.txt; tools/fuzz_setup.sh installs clang), collects the seed corpus (shipped and test decks, case files, surface files, the kept
# inputs of tests/fuzz/<target>/) and runs each target at nice 19 with -fork=1, so a crash, a
# timeout (10 s) or an out-of-memory (2 GiB) is written to build-fuzz/findings/<target>/ and the
# run goes on. The working corpus stays in build-fuzz/corpus/<target>/ between runs. Each run
# ends with one line "fuzz TARGET: N executions in S s, corpus C files, F findings"; the log is
# build-fuzz/logs/<target>.log. Kept findings go to tests/fuzz/<target>/ (replayed by ctest).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all=(bdf surface_csv surface_fluent surface_hdf5 toml reduced_model)
target="${1:-all}"
seconds="${2:-1200}"
if [[ "$target" == all ]]; then targets=("${all[@]}"); else targets=("$target"); fi
"$here/tools/fuzz_setup.sh"
# FLEXROM_FUZZ_NO_BUILD=1: run the fuzz targets as they are in build-fuzz/ (built earlier), without
# rebuilding build/ or build-fuzz/ -- for a run while the worktree is mid-rebase or mid-change on a
# busy machine; the log then fuzzes the sources the binaries were built from.
if [[ -n "${FLEXROM_FUZZ_NO_BUILD:-}" ]]; then :
# the gcc build (build/) provides flexrom, the seed maker and the uninstrumented libraries; an
# existing build/ is used as configured (rerunning tools/build.sh could flip its -Werror setting
# and rebuild everything)
elif [[ -f "$here/build/build.ninja" ]]; then
  ninja -C "$here/build" flexrom flexrom_fuzz_make_seeds flexrom_cli >/dev/null
else
  "$here/tools/build.sh" flexrom flexrom_fuzz_make_seeds flexrom_cli >/dev/null
fi
b="$here/build-fuzz"
if [[ ! -f "$b/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S "$here" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" \
    -DFLEXROM_FUZZ=ON -DFLEXROM_FUZZ_BASE_BUILD="$here/build" \
    -DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v ccache || true)" >"$b.cmake.log" 2>&1 || { cat "$b.cmake.log"; exit 1; }
fi
[[ -n "${FLEXROM_FUZZ_NO_BUILD:-}" ]] || nice -n 19 ninja -C "$b" "${targets[@]/#/fuzz_}" >/dev/null

# ---- seeds ----------------------------------------------------------------------------------------
shared="$here/../shared/reference-cases"
fixtures="$here/tests/fuzz/fixtures"
# the reference cases reuse file names (modal_mode09.csv in many folders): each copy is named by
# its folder so that none overwrites another (and cp never fails the run on a repeated name)
shared_seeds() {  # dir MAX FIND-TESTS...
  local d="$1" max="$2" f files; shift 2
  mapfile -t files < <(find "$shared" -type f "$@" | sort)
  for f in "${files[@]:0:max}"; do cp "$f" "$d/$(basename "$(dirname "$f")")_$(basename "$f")"; done
}
seeds() {  # target dir
  local t="$1" d="$2"
  mkdir -p "$d"
  case "$t" in
    bdf)
      cp "$here"/data/models/*.bdf "$here"/data/models/high_lift/*.bdf "$here"/validation/cases/cli/*.bdf \
        "$fixtures"/*.bdf "$here"/tools/fuzz/seeds/*.bdf "$d"/
      [[ -d "$shared" ]] && shared_seeds "$d" 100000 -name '*.bdf' -size -64k ;;
    surface_csv)
      cp "$fixtures"/*.csv "$d"/
      [[ -d "$shared" ]] && shared_seeds "$d" 20 -name '*.csv' -size -16k ;;
    surface_fluent)
      cp "$fixtures"/fluent_*.txt "$d"/ ;;
    surface_hdf5)
      "$here/build/tools/fuzz/flexrom_fuzz_make_seeds" "$fixtures" "$d" ;;
    toml)
      cp "$here"/tools/fuzz/seeds/*.toml "$fixtures"/synth.toml "$d"/ ;;
    reduced_model)
      local tmp; tmp="$(mktemp -d)"
      cp "$fixtures"/left.bdf "$tmp"/
      "$here/build/validation/flexrom" reduce cb "$tmp/left.bdf" -n 3 --no-check -q -o "$d/left.h5"
      "$here/build/validation/flexrom" reduce cb "$tmp/left.bdf" -n 2 --resvec 3 --output-grids 4 --no-check -q -o "$d/left_resvec.h5"
      rm -rf "$tmp" ;;
  esac
}

export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="suppressions=$here/tools/sanitizer/lsan.supp:print_suppressions=0"
for t in "${targets[@]}"; do
  corpus="$b/corpus/$t" seed="$b/seeds/$t" found="$b/findings/$t" log="$b/logs/$t.log"
  rm -rf "$seed"
  mkdir -p "$corpus" "$found" "$(dirname "$log")"
  seeds "$t" "$seed"
  cp "$here/tests/fuzz/$t"/* "$seed"/ 2>/dev/null || true
  # the HDF5 targets: whole allocation stacks through libhdf5 (built without frame pointers), so
  # that the lsan.supp entries for libhdf5's own leaks on damaged files can match; and malloc
  # returning NULL for an absurd size libhdf5 read from a damaged file, as glibc does (libhdf5
  # then fails cleanly), instead of ASan's abort
  opts="$ASAN_OPTIONS"
  [[ "$t" == surface_hdf5 || "$t" == reduced_model ]] && opts="$opts:fast_unwind_on_malloc=0:allocator_may_return_null=1"
  start=$(date +%s)
  ( cd "$found" && ASAN_OPTIONS="$opts" nice -n 19 "$b/tools/fuzz/fuzz_$t" "$corpus" "$seed" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
      -artifact_prefix="$found/" -print_final_stats=1 ) >"$log" 2>&1 || true
  end=$(date +%s)
  execs=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#')
  nfound=$(find "$found" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  echo "fuzz $t: ${execs:-0} executions in $((end - start)) s, corpus $(ls "$corpus" | wc -l) files, $nfound findings ($found)"
done
