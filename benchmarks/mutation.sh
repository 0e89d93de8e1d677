#!/usr/bin/env bash
# Mutation testing of quadnav's core modules with mutmut 3 (issue 19). Slow, so not in CI.
#
# Usage: benchmarks/mutation.sh [GROUP ...]       (default: every group, one after another)
#   groups: maps gait kinematics pickles search body steps
#   MUTATION_DIR  where the copy of the tree is made (default /tmp/quadnav-mutation)
#   MUTATION_REV  the commit to test (default HEAD: commit the tests you want counted)
#   MUTATION_JOBS parallel mutants (default: the number of cores)
#   MUTATION_SAMPLE test only this many of each group's mutants, drawn at random (seeded)
#
# mutmut mutates a copy of the code in its own mutants-GROUP/ folder, so it runs in a git
# worktree of MUTATION_REV, never in this checkout. Each group mutates only its modules and
# runs only the fast tests about them (mutmut then picks, per mutant, the tests that call
# the mutated function). A surviving mutant is listed with `mutmut results` and shown with
# `mutmut show NAME`, run inside MUTATION_DIR after writing that group's setup.cfg (this
# script leaves the last group's in place). results/mutation.md holds the scores and the
# survivors that are equivalent. Re-running resumes: mutmut keeps what it already tested
# (delete MUTATION_DIR to start again, e.g. after MUTATION_REV moved).
set -euo pipefail
repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
work=${MUTATION_DIR:-/tmp/quadnav-mutation}
rev=${MUTATION_REV:-HEAD}
jobs=${MUTATION_JOBS:-$(nproc)}
groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(maps gait kinematics pickles search body steps)

command -v mutmut >/dev/null || { echo "mutmut not found: pip install 'mutmut>=3.3,<4'" >&2; exit 1; }
if [ ! -d "$work" ]; then
  git -C "$repo" worktree add --detach "$work" "$rev"
fi
cd "$work"
echo "mutating $(git rev-parse --short HEAD) in $work"

# one CPU thread per mutant process; nice, since this takes every core for a long time
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1

modules() {  # GROUP -> the files it mutates (globs, from the top of the tree)
  case $1 in
    maps) echo "quadnav/maps/*.py" ;;
    gait) echo "quadnav/gait/support_region.py quadnav/gait/swing.py" ;;
    kinematics) echo "quadnav/robot/kinematics.py" ;;
    pickles) echo "quadnav/io/pickles.py" ;;
    search) echo "quadnav/planning/search.py" ;;
    body) echo "quadnav/planning/body/*.py" ;;
    steps) echo "quadnav/planning/steps/*.py" ;;
    *) echo "unknown group $1 (maps gait kinematics pickles search body steps)" >&2; return 1 ;;
  esac
}
tests_of() {  # GROUP -> the fast tests that are about it (not the crawl's, the stage cache's
  # or the reach sampler's: they run whole stages, 10-30 s a mutant, and test these modules
  # only in passing)
  case $1 in
    maps) echo "tests/maps tests/property" ;;
    # (not the OMPL tests of gait/cspace.py: time-limited, they fail now and then on a busy
    # machine, and mutmut then stops at its clean run)
    gait) echo "tests/gait/test_gait_geometry.py tests/gait/test_support_region_known_answers.py
      tests/property
      --deselect tests/gait/test_gait_geometry.py::test_joint_space_planner_goes_around_a_wall" ;;
    kinematics) echo "tests/robot/test_kinematics.py tests/robot/test_ik_batch.py
      tests/robot/test_kinematics_known_answers.py tests/property" ;;
    pickles) echo "tests/maps/test_map_pickles.py tests/property" ;;
    # (OMPL's planners given 1-2 s to go round a box fail now and then on a busy machine:
    # every such go-round test is left out, the built-in worlds' too; an iteration budget
    # would need OMPL's planner itself to take one)
    search | body) echo "tests/planning/body tests/property
      --deselect tests/planning/body/test_ompl.py::test_obstacle_world_goes_around
      --deselect tests/planning/body/test_ompl.py::test_built_in_worlds" ;;
    steps) echo "tests/planning/steps tests/property" ;;
  esac
}

sample_mutants() {  # MUTANTS_DIR N GLOB... -> N of the mutants' names, drawn with seed 19
  python3 - "$@" <<'PICK'
import fnmatch, pathlib, random, re, sys
root, n, globs = pathlib.Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3:]
names = []
for path in sorted(root.joinpath("quadnav").rglob("*.py")):
    rel = str(path.relative_to(root))
    if any(fnmatch.fnmatch(rel, g) for g in globs):
        module = rel[: -len(".py")].replace("/", ".")
        for m in re.finditer(r"^\s*def (x\S+?__mutmut_\d+)\(", path.read_text(), re.M):
            names.append(f"{module}.{m.group(1)}")
print("\n".join(sorted(random.Random(19).sample(sorted(names), min(n, len(names))))))
PICK
}

for group in "${groups[@]}"; do
  mods=$(modules "$group")
  {
    echo "[mutmut]"
    echo "source_paths = quadnav"
    echo "mutants_dir = mutants-$group"
    echo "only_mutate ="
    for m in $mods; do echo "    $m"; done
    echo "also_copy ="
    for d in conf worlds robots benchmarks; do echo "    $d"; done  # benchmarks: the plain reference planner a steps test compares with
    echo "pytest_add_cli_args_test_selection ="
    for t in $(tests_of "$group"); do  # tests/property only once it exists
      case $t in -* | *::*) echo "    $t" ;; *) [ ! -e "$t" ] || echo "    $t" ;; esac
    done
    echo "pytest_add_cli_args ="
    printf '    %s\n' -m "not slow" -p no:cacheprovider -q
  } >setup.cfg
  echo "== $group: $mods"
  start=$(date +%s)
  names=()
  if [ -n "${MUTATION_SAMPLE:-}" ]; then
    # a seeded random sample of the group's mutants (for the big modules; the score is then
    # an estimate): generate them all (a filter that matches none stops right after), pick
    nice -n 15 mutmut run "no-such-mutant" >"mutmut-$group.log" 2>&1 || true
    mapfile -t names < <(sample_mutants "mutants-$group" "$MUTATION_SAMPLE" $mods)
  fi
  # mutmut exits non-zero when mutants survive; the summary below is what counts
  nice -n 15 mutmut run --max-children "$jobs" "${names[@]}" >>"mutmut-$group.log" 2>&1 || true
  tail -n 3 "mutmut-$group.log"
  mutmut results --all true 2>&1 | grep -v ": not checked$" >"results-$group.txt" || true
  # per file: killed (with timeouts) and not killed (survived, or no test calls it)
  python3 - "$group" "$(($(date +%s) - start))" <<'EOF'
import collections, re, sys
group, seconds = sys.argv[1], sys.argv[2]
counts = collections.defaultdict(collections.Counter)
for line in open(f"results-{group}.txt"):
    name, sep, status = line.strip().partition(": ")
    if sep and "__mutmut_" in name:
        counts[re.split(r"\.x(?:_|ǁ)", name)[0]][status.strip()] += 1
for module, c in sorted(counts.items()):
    killed = c["killed"] + c["timeout"]
    alive = c["survived"] + c["no tests"] + c["suspicious"]
    score = 100 * killed / max(killed + alive, 1)
    print(f"{module}: {killed} killed, {alive} not ({c['no tests']} of them no test), "
          f"{score:.1f}% ({dict(c)}; {seconds} s for the group)")
EOF
done
