#!/usr/bin/env bash
# Soak.HeapProbeReportsTheProgramsLiveHeapAndTheStackDepot: scripts/soak_heap_probe.c,
# preloaded after libasan into an ASan program that holds 8 MiB for 3 s, must report
# that program's live heap (ASan's count: 8 MiB plus the runtime's few of its own, not
# the redzones or what ASan mapped) and print ASan's stack-depot line. The ASan soak's
# "program heap" figures in docs/reliability.md are this probe's.
# Usage: soak_heap_probe_test.sh PROBE_SOURCE
set -u
probe_src=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat >"$dir/hold.c" <<'C'
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
int main(void) {
  char *p = malloc(8u << 20);
  memset(p, 1, 8u << 20);
  sleep(3);
  free(p);
  return 0;
}
C
cc -fsanitize=address -g -o "$dir/hold" "$dir/hold.c" || { echo "FAIL: cannot build an ASan program" >&2; exit 1; }
cc -O2 -shared -fPIC -o "$dir/probe.so" "$probe_src" -ldl -lpthread || { echo "FAIL: the probe does not build" >&2; exit 1; }
libasan=$(ldd "$dir/hold" | awk '/libasan/ && !found {print $3; found = 1}')
[ -n "$libasan" ] || { echo "FAIL: no libasan in the test program" >&2; exit 1; }
LD_PRELOAD="$libasan $dir/probe.so" FACEOVER_SOAK_HEAP_PROBE="$dir/heap.txt" FACEOVER_SOAK_HEAP_STATS_S=1 \
  ASAN_OPTIONS=detect_leaks=0 "$dir/hold" 2>"$dir/stderr.txt"
rc=$?
[ "$rc" = 0 ] || { echo "FAIL: the probed program exited $rc" >&2; cat "$dir/stderr.txt" >&2; exit 1; }
[ -s "$dir/heap.txt" ] || { echo "FAIL: the probe wrote no heap.txt" >&2; exit 1; }
read -r live mapped _ <"$dir/heap.txt"
echo "live heap $live bytes, ASan mapped $mapped bytes"
[ "$live" -ge $((8 << 20)) ] && [ "$live" -lt $((9 << 20)) ] ||
  { echo "FAIL: live heap $live bytes, expected 8 MiB (+ < 1 MiB of the runtime's)" >&2; exit 1; }
[ "$mapped" -ge "$live" ] || { echo "FAIL: ASan's mapped bytes $mapped below the live heap $live" >&2; exit 1; }
grep -q "Stats: StackDepot: [0-9]* ids" "$dir/stderr.txt" || { echo "FAIL: no stack-depot line on stderr" >&2; exit 1; }
echo "PASS"
