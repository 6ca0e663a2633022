#!/usr/bin/env bash
# The installed SDK, tried as a plugin author would: install the build to a temporary prefix,
# copy each example project out of the source tree (so nothing can reach the tree's headers),
# build it against the prefix alone with find_package(zmpctl 1), and run its test: a scenario
# run by the installed zmpctl with the example plugin on ZMPCTL_PLUGIN_PATH, checked against a
# closed form (examples/*/README.md).
#   bash scripts/check-sdk.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d /tmp/zmpctl-sdk.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
echo "check-sdk: installed to $prefix"
test -x "$prefix/bin/zmpctl"
test -f "$prefix/lib/cmake/zmpctl/zmpctlConfig.cmake"
test -f "$prefix/share/zmpctl/configs/scenarios/stepping.json"
if [ -d "$prefix/include/zmpctl/host" ]; then echo "check-sdk: host headers were installed" >&2; exit 1; fi
# The installed zmpctl carries the viewer (uPlot embedded; its licence installed beside the docs).
test -f "$prefix/share/doc/zmpctl/uPlot.LICENSE"
rc=0
"$prefix/bin/zmpctl" run "$prefix/share/zmpctl/configs/scenarios/balance.json" --set run.duration_s=0.2 \
  --out "$work/view-run" > "$work/view-run.log" 2>&1 || rc=$?
# 4: ran to its end, short of the scenario's success checks (they need the whole run)
[ "$rc" -eq 0 ] || [ "$rc" -eq 4 ] || { cat "$work/view-run.log"; exit 1; }
"$prefix/bin/zmpctl" view "$work/view-run" >> "$work/view-run.log"
grep -q "uPlot" "$work/view-run/view.html" \
  || { echo "check-sdk: the installed zmpctl view wrote a page without uPlot" >&2; exit 1; }
echo "check-sdk: the installed zmpctl view writes a self-contained page"
for example in examples/*/; do
  name=$(basename "$example")
  # Plugin projects only (examples/slurm holds a job script, not a plugin).
  [ -f "$example/CMakeLists.txt" ] || continue
  cp -r "$example" "$work/$name"
  echo "check-sdk: building $name against the installed SDK"
  cmake -S "$work/$name" -B "$work/$name/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/$name.configure.log"
  cmake --build "$work/$name/build" -j2 > "$work/$name.build.log" || { cat "$work/$name.build.log"; exit 1; }
  # The installed zmpctl lists the example plugin once it is on ZMPCTL_PLUGIN_PATH.
  listing=$(ZMPCTL_PLUGIN_PATH="$work/$name/build/zmpctl_plugins" "$prefix/bin/zmpctl" plugins)
  grep -q "$work/$name/build/zmpctl_plugins/zmpctl_" <<< "$listing" \
    || { echo "check-sdk: zmpctl plugins does not list the $name plugin" >&2; exit 1; }
  ctest --test-dir "$work/$name/build" --output-on-failure
done
echo "check-sdk: every example builds against the installed SDK and passes its check"
