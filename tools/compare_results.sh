#!/usr/bin/env bash
# Compare the deterministic content of two results databases: every episode's key, outcome,
# reason, flight time, path length, clearances, replans, failures, trajectory digest and
# failure facts, and every mover's facts. Ids, dates, code versions and timings are left
# out (they are not results). Prints the md5 of each side's dump and the episodes that differ;
# exits 0 when the two are identical, 1 when they differ, 2 on bad input.
#
#   tools/compare_results.sh OLD.sqlite NEW.sqlite [--exclude METHOD]... [--only METHOD]...
#
# --exclude leaves a method out of both sides (for example one whose config changed on
# purpose); --only keeps just the named methods.
set -euo pipefail

usage() {
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}

[ $# -ge 2 ] || usage
a=$1 b=$2
shift 2
exclude=() only=()
while [ $# -gt 0 ]; do
  case $1 in
    --exclude) [ $# -ge 2 ] || usage; exclude+=("$2"); shift 2 ;;
    --only) [ $# -ge 2 ] || usage; only+=("$2"); shift 2 ;;
    -h|--help) usage ;;
    *) echo "compare_results: unknown argument '$1' (expected --exclude M or --only M)" >&2; exit 2 ;;
  esac
done
command -v sqlite3 >/dev/null || { echo "compare_results: sqlite3 not found (tools/bootstrap.sh installs it)" >&2; exit 2; }
for f in "$a" "$b"; do
  [ -f "$f" ] || { echo "compare_results: $f: no such file" >&2; exit 2; }
  sqlite3 -readonly "$f" "select count(*) from episodes" >/dev/null 2>&1 ||
    { echo "compare_results: $f: not a results database (no episodes table)" >&2; exit 2; }
done

# Method names are SQL string literals: refuse a quote rather than escape it.
filter=""
for m in ${exclude[@]+"${exclude[@]}"}; do
  case $m in *"'"*) echo "compare_results: bad method name '$m'" >&2; exit 2 ;; esac
  filter+=" and m.name <> '$m'"
done
if [ ${#only[@]} -gt 0 ]; then
  list=""
  for m in "${only[@]}"; do
    case $m in *"'"*) echo "compare_results: bad method name '$m'" >&2; exit 2 ;; esac
    list+="${list:+,}'$m'"
  done
  filter+=" and m.name in ($list)"
fi

dump() {
  sqlite3 -readonly -separator '|' "$1" "
    select m.name, e.env, e.run, e.goal, e.seed, e.outcome, e.reason, e.flight_time_s,
           e.path_length_m, e.min_clearance_static_m, e.min_clearance_dynamic_m, e.replans,
           e.planner_failures, e.digest, e.end_event, e.contact_mover, e.hold_start_s,
           e.hold_mover, e.hold_mover_clearance_m,
           (select group_concat(v.mover || ':' || v.name || ':' || ifnull(v.first_in_view_s, '') ||
                   ':' || ifnull(v.last_in_view_s, '') || ':' || ifnull(v.first_dynamic_s, '') ||
                   ':' || ifnull(v.last_dynamic_s, '') || ':' || v.in_view_last_frame || ':' ||
                   v.dynamic_last_frame, ';')
              from (select * from episode_movers where episode_id = e.id order by mover) v)
      from episodes e join methods m on m.id = e.method_id
     where 1 $filter
     order by m.name, e.env, e.run, e.goal"
}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dump "$a" >"$tmp/a"
dump "$b" >"$tmp/b"
echo "$a: $(wc -l <"$tmp/a") episodes, md5 $(md5sum <"$tmp/a" | cut -d' ' -f1)"
echo "$b: $(wc -l <"$tmp/b") episodes, md5 $(md5sum <"$tmp/b" | cut -d' ' -f1)"
if cmp -s "$tmp/a" "$tmp/b"; then
  echo "identical"
  exit 0
fi
# The keys (method|env|run|goal) of the episodes that differ or are on one side only.
cut -d'|' -f1-4 "$tmp/a" | sort >"$tmp/ka"
cut -d'|' -f1-4 "$tmp/b" | sort >"$tmp/kb"
only_a=$(comm -23 "$tmp/ka" "$tmp/kb" | wc -l)
only_b=$(comm -13 "$tmp/ka" "$tmp/kb" | wc -l)
changed=$(comm -13 <(sort "$tmp/a") <(sort "$tmp/b") | cut -d'|' -f1-4 | sort |
  comm -12 - "$tmp/ka" | wc -l)
echo "differ: $changed episodes changed, $only_a only in $a, $only_b only in $b"
comm -13 <(sort "$tmp/a") <(sort "$tmp/b") | cut -d'|' -f1-4 | head -20 | sed 's/^/  changed or new: /'
exit 1
