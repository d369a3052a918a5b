#!/usr/bin/env bash
# Install the SDK into a scratch prefix, build the out-of-tree wavefront planner against it
# (strata::framework + strata::grid only) and run it in a real pipeline beside grid_astar: the
# simulated campus -> virtual scans -> colored_2d_map's cost grid product -> both planners across
# the bike rack, which they must go around.
# Usage: run_sdk_planner_test.sh BUILD_DIR PLUGIN_SOURCE_DIR WORK_DIR CAMPUS_WORLD
set -euo pipefail
# `cmd | has PATTERN`: reads all of cmd's output first (grep -q exits at the first match, and
# under pipefail the writer's SIGPIPE would fail the pipeline).
has() {
  local text
  text=$(cat)
  grep -q -- "$1" <<<"$text"
}
build_dir=$1 plugin_src=$2 work=$3 world=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >"$work/install.log"
cmake -S "$plugin_src" -B "$work/plugin-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure.log"
cmake --build "$work/plugin-build" -j 2 >"$work/build.log"
lib=$(find "$work/plugin-build" -name 'libstrata_wavefront_planner.so' | head -n1)
[ -n "$lib" ] || fail "plugin library was not built"
# Linked against the installed SDK only: no library of the build tree.
for sdk in libstrata libstrata_grid; do
  ldd "$lib" | has "=> $work/prefix/lib/$sdk\.so" || fail "$sdk is not the installed one"
done
if ldd "$lib" | has "$build_dir/lib/"; then fail "linked to the build tree: $(ldd "$lib")"; fi
export STRATA_PLUGIN_PATH=$(dirname "$lib")
strata="$work/prefix/bin/strata"

"$strata" plugins >"$work/plugins.txt"
grep -q "wavefront_planner" "$work/plugins.txt" || fail "strata plugins does not list it"
grep -q "$(dirname "$lib")  (STRATA_PLUGIN_PATH)" "$work/plugins.txt" || fail "folder not listed"
# The cost-grid parameters are the SDK's, under the same names as grid_astar's.
"$strata" describe wavefront_planner | has "robot_radius" || fail "no robot_radius"

cat >"$work/pipeline.ini" <<INI
[pipeline]
sources = sim
sensors = perception
mappers = cmap
planners = astar, wavefront
pose_source = ground_truth
seed = 1
output = $work/run

[sim]
plugin = sim_robot
world = $world
route = acquisition
sensors = rotating_laser
dwell = 4.8

[perception]
plugin = virtual_scans

[cmap]
plugin = colored_2d_map
robot_radius = 0.45
INI
# Both planners with the same request on colored_2d_map's cost grid (the robot stated once, in
# [cmap]): only the search differs.
for planner in astar:grid_astar wavefront:wavefront_planner; do
  printf '\n[%s]\nplugin = %s\nmap = cmap.costgrid\nstart = 30 21.5 0\ngoal = 30 28.2 0\n' \
    "${planner%%:*}" "${planner#*:}" >>"$work/pipeline.ini"
done
"$strata" run "$work/pipeline.ini" --quiet
grep -q '"plugin": "wavefront_planner"' "$work/run/run.json" || fail "not in run.json"
tr -d ' \n' <"$work/run/run.json" | has '"wavefront":{"expanded":[0-9]*,"first_solution_time_s":[0-9.e-]*,"length_m":[0-9.e-]*,"planning_time_s":[0-9.e-]*,"raw_waypoints":[0-9]*,"status":"found"' \
  || fail "wavefront plan not found in run.json"
# The path: the exact start and goal, 4-connected cell centres (0.1 m apart) in between.
awk -F, 'NR > 1 { x[NR] = $1; y[NR] = $2 }
  END {
    if (x[2] != 30 || y[2] != 21.5 || x[NR] != 30 || y[NR] != 28.2) exit 1
    for (k = 4; k < NR; ++k) {
      d = (x[k] - x[k - 1]) ^ 2 + (y[k] - y[k - 1]) ^ 2
      if (d < 0.0099 || d > 0.0101) exit 1
    }
  }' "$work/run/wavefront/path.csv" || fail "wavefront/path.csv is no 4-connected cell path"
length() { awk -F, 'NR > 2 { l += sqrt(($1 - x) ^ 2 + ($2 - y) ^ 2) } NR > 1 { x = $1; y = $2 } END { printf "%.3f", l }' "$1"; }
wave=$(length "$work/run/wavefront/path.csv")
astar=$(length "$work/run/astar/path.csv")
echo "across the bike rack: wavefront $wave m, grid_astar $astar m (straight line 6.7 m)"
# Both go around the rack (the straight line crosses it); a 4-connected path is at most
# sqrt(2) longer than any path through the same free space, and A* (8-connected, weighting the
# avoid zone, splined) at most that much longer than the shortest 4-connected one.
awk -v w="$wave" -v a="$astar" 'BEGIN { exit !(w > 6.8 && a > 6.8 && w <= 1.42 * a && a <= 1.42 * w) }' \
  || fail "lengths out of bounds"
tr -d ' \n' <"$work/run/run.json" | has '"cost_grid":"published"' || fail "not on the published cost grid"
# The run folder's config.ini shows only what applies: no cost key in either planner's section
# (they plan on [cmap]'s grid), and it runs again; a cost key given beside the cost grid, even
# at its default value, is a ConfigError naming the section and key.
for planner in astar wavefront; do
  section=$(awk -v s="[$planner]" '$0 == s { on = 1; next } /^\[/ { on = 0 } on' "$work/run/config.ini")
  has "^; not used by this configuration (left out): robot_radius avoid_zone" <<<"$section" \
    || fail "[$planner] in config.ini does not name its unused cost keys"
  if has "^robot_radius = " <<<"$section"; then fail "[$planner] in config.ini lists robot_radius"; fi
done
"$strata" check "$work/run/config.ini" >"$work/check.log" 2>&1 || fail "config.ini does not check: $(cat "$work/check.log")"
set +e
"$strata" check "$work/pipeline.ini" --set astar.robot_radius=0.3 >"$work/given.log" 2>&1
rc=$?
set -e
[ "$rc" = 2 ] || fail "a default-valued robot_radius beside the cost grid: exit $rc, not 2"
has "\[astar\] robot_radius" <"$work/given.log" || has "astar.*robot_radius" <"$work/given.log" \
  || fail "the error does not name [astar] robot_radius: $(cat "$work/given.log")"
echo "out-of-tree planner built against the installed SDK planned on colored_2d_map's cost grid"
