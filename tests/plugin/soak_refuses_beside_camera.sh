#!/usr/bin/env bash
# Soak.GigeRefusesToStartBesideAnotherCamera: with another GigE camera on the machine
# (a fake camera on 127.0.0.1, holding GVCP port 3956), `scripts/soak --camera gige`
# must refuse to start (exit 1, naming the reason) instead of soaking beside it: the
# other camera's traffic would be counted as the soak camera's losses.
# Usage: soak_refuses_beside_camera.sh SOAK VSHOST PLUGIN
set -u
soak=$1 vshost=$2 plugin=$3
arv-fake-gv-camera-0.8 -i 127.0.0.1 -s "SOAKBUSY$$" >/dev/null 2>&1 &
camera=$!
trap 'kill $camera 2>/dev/null; wait $camera 2>/dev/null' EXIT
for _ in $(seq 50); do  # until it holds the port (at most 5 s)
  awk '$2 ~ /:0F74$/' /proc/net/udp | grep -q . && break
  sleep 0.1
done
out=$(timeout 120 "$soak" --camera gige --ticks 1000 --vshost "$vshost" --plugin "$plugin" 2>&1)
rc=$?
echo "$out"
[ "$rc" = 1 ] || { echo "FAIL: scripts/soak exited $rc, expected 1" >&2; exit 1; }
grep -q "another GigE camera is already on this machine" <<<"$out" || { echo "FAIL: no refusal naming the other camera" >&2; exit 1; }
echo "PASS: refused"
