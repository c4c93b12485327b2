#!/usr/bin/env bash
# Runs each libFuzzer harness (params, lti_json, input_table, cli_options,
# measurement, sweep, weights)
# for a bounded time, with ASan and UBSan.
#   tests/fuzz/run.sh BUILD_DIR [SECONDS_EACH]      (default 60 s each)
# BUILD_DIR is a Clang build configured with
#   -DKIWI_FUZZ=ON -DKIWI_SANITIZE=address,undefined
# Each harness starts from its seed corpus (tests/fuzz/corpus/<name>) and
# grows a working copy in BUILD_DIR/fuzz-corpus/<name>. A crash leaves
# BUILD_DIR/fuzz-artifacts/<name>/crash-*: copy it into the seed corpus,
# where every build replays it as a regression test (test_fuzz_<name>).
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR [SECONDS_EACH]}
seconds=${2:-60}
here=$(cd "$(dirname "$0")" && pwd)
status=0
for name in params lti_json input_table cli_options measurement sweep weights; do
  fuzzer="$build/tests/fuzz/fuzz_$name"
  [ -x "$fuzzer" ] || { echo "run.sh: $fuzzer missing (configure with -DKIWI_FUZZ=ON)" >&2; exit 2; }
  work="$build/fuzz-corpus/$name"
  artifacts="$build/fuzz-artifacts/$name"
  mkdir -p "$work" "$artifacts"
  log="$build/fuzz-$name.log"
  echo "fuzz_$name: ${seconds} s"
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
     UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     "$fuzzer" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
       -dict="$here/$name.dict" \
       -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" "$work" "$here/corpus/$name" \
       >"$log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$log" | sed 's/^/  /'
    grep -E "cov: [0-9]+" "$log" | tail -1 | sed 's/^/  last: /'
  else
    echo "fuzz_$name FAILED; the end of $log:" >&2
    tail -60 "$log" >&2
    status=1
  fi
done
exit $status
