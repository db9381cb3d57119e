#!/usr/bin/env bash
# What an installed faceover gives a host vendor and an operator, checked from outside
# the build tree (ctest Install.*):
#   sdk      cmake --install into a scratch prefix; a consumer project configured with
#            only CMAKE_PREFIX_PATH = that prefix finds vsp::abi, builds a plugin, and the
#            installed vshost loads it by name through VSP_PLUGIN_PATH; never from the
#            current directory implicitly.
#   plugin   the installed vshost finds the installed faceover.so by name (its own
#            lib/vsp-plugins) and runs it.
#   deb      cpack builds faceover_<version>_<arch>.deb whose Depends are Debian runtime
#            libraries (dpkg-shlibdeps), holding the layout; unpacked into a scratch root,
#            its vshost runs its faceover.so. (Installing it with apt-get into a clean
#            Debian root needs debootstrap and root: scripts/test-deb-clean-root.)
# Usage: install_test.sh BUILD_DIR SOURCE_DIR sdk|plugin|deb
set -euo pipefail
# Output is searched from here-strings, never `echo "$out" | grep -q`: under pipefail that
# pipeline fails when grep exits at its first match and echo then dies of SIGPIPE (a
# flake seen under load, session 9).
build=$1 src=$2 what=$3
scratch=$(mktemp -d "${TMPDIR:-/tmp}/faceover_install_${what}_XXXXXX")
trap 'rm -rf "$scratch"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

install_prefix() {
  cmake --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log" || { cat "$scratch/install.log"; fail "cmake --install"; }
  for f in bin/vshost include/vsp/vsp_plugin.h lib/cmake/vsp/vspConfig.cmake lib/cmake/vsp/vspConfigVersion.cmake \
           lib/cmake/vsp/vspTargets.cmake lib/vsp-plugins/faceover.so share/faceover/ocio/faceover_default.ocio \
           share/doc/faceover/vshost.md; do
    [ -f "$scratch/prefix/$f" ] || fail "the install has no $f"
  done
}

case "$what" in
  sdk)
    install_prefix
    mkdir -p "$scratch/consumer"
    cp "$src/tests/install/consumer/consumer_plugin.c" "$scratch/consumer/"
    cp "$src/tests/install/consumer/CMakeLists.txt.in" "$scratch/consumer/CMakeLists.txt"
    # Only the install: no path into the source or build tree.
    cmake -S "$scratch/consumer" -B "$scratch/cb" -G Ninja -DCMAKE_PREFIX_PATH="$scratch/prefix" \
      -DCMAKE_C_FLAGS="-Wall -Wextra -Werror" > "$scratch/cfg.log" || { cat "$scratch/cfg.log"; fail "configure the consumer"; }
    grep -q "vsp SDK 1.1; installed plugins in $scratch/prefix/lib/vsp-plugins" "$scratch/cfg.log" || { cat "$scratch/cfg.log"; fail "find_package(vsp)"; }
    cmake --build "$scratch/cb" > "$scratch/build.log" || { cat "$scratch/build.log"; fail "build the consumer plugin"; }
    out=$(VSP_PLUGIN_PATH="/nonexistent::$scratch/cb" "$scratch/prefix/bin/vshost" --plugin consumer_plugin --frames 3 \
          --width 32 --height 16 --sidecar "$scratch/faces.jsonl" 2>&1) || { echo "$out"; fail "vshost --plugin consumer_plugin"; }
    grep -qF -- "loaded tv.example.consumer 1.0.0 (ABI 1.1) from $scratch/cb/consumer_plugin.so" <<< "$out" || { echo "$out"; fail "loaded by name"; }
    [ "$(wc -l < "$scratch/faces.jsonl")" -eq 3 ] || fail "three records"
    # The current directory is never searched implicitly; ./name is explicit.
    cd "$scratch/cb"
    if out=$(env -u VSP_PLUGIN_PATH "$scratch/prefix/bin/vshost" --plugin consumer_plugin --frames 1 2>&1); then
      fail "found consumer_plugin in the current directory without being told: $out"
    fi
    grep -qF -- "plugin 'consumer_plugin': not found on VSP_PLUGIN_PATH" <<< "$out" || { echo "$out"; fail "the not-found message"; }
    env -u VSP_PLUGIN_PATH "$scratch/prefix/bin/vshost" --plugin ./consumer_plugin.so --frames 1 --width 8 --height 8 2>/dev/null \
      || fail "an explicit ./path"
    ;;
  plugin)
    install_prefix
    out=$(env -u VSP_PLUGIN_PATH "$scratch/prefix/bin/vshost" --plugin faceover --param layer_mode=transparent --frames 3 \
          --width 64 --height 36 --sidecar "$scratch/faces.jsonl" 2>&1) || { echo "$out"; fail "the installed faceover"; }
    grep -qF -- "from $scratch/prefix/lib/vsp-plugins/faceover.so" <<< "$out" || { echo "$out"; fail "found in lib/vsp-plugins"; }
    [ "$(wc -l < "$scratch/faces.jsonl")" -eq 3 ] || fail "three records"
    ;;
  deb)
    (cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -B "$scratch/pkg" > "$scratch/cpack.log") || { cat "$scratch/cpack.log"; fail "cpack"; }
    deb=$(ls "$scratch"/pkg/faceover_*.deb) || fail "no faceover_*.deb"
    depends=$(dpkg-deb -f "$deb" Depends)
    echo "Depends: $depends"
    for lib in libopencv libopenexr libopencolorio libaravis libc6; do
      grep -qF -- "$lib" <<< "$depends" || fail "Depends lacks $lib"
    done
    dpkg-deb -c "$deb" > "$scratch/contents"
    for f in ./usr/bin/vshost ./usr/lib/vsp-plugins/faceover.so ./usr/include/vsp/vsp_plugin.h ./usr/lib/cmake/vsp/vspConfig.cmake; do
      grep -q " $f\$" "$scratch/contents" || fail "the .deb has no $f"
    done
    dpkg-deb -x "$deb" "$scratch/root"
    out=$(env -u VSP_PLUGIN_PATH "$scratch/root/usr/bin/vshost" --plugin faceover --param layer_mode=transparent --frames 2 \
          --width 64 --height 36 2>&1) || { echo "$out"; fail "the packaged vshost and plugin"; }
    grep -qF -- "from $scratch/root/usr/lib/vsp-plugins/faceover.so" <<< "$out" || { echo "$out"; fail "the packaged plugin"; }
    ;;
  *) fail "unknown check '$what'" ;;
esac
echo "install $what: ok"
