# help: render the latest measurements under build/ (bench, soak, faults, fuzz, mutate) into build/report/*.md
# shellcheck shell=bash
#
# Measures nothing: tools/report/render.py reads what bench, soak, faults, fuzz and mutate left
# in build/ and writes one page per kind plus build/report/index.md. Each page names the files
# its figures come from and when they were written; a measurement that has not been run is
# listed as such with the command that makes it. The docs describe the measurements; the
# figures of the latest runs are these pages.

report_usage() {
  cat <<'EOF2'
usage: tools/arcsym report [--build DIR] [--out DIR]
  --build DIR   where the measurements are (default build)
  --out DIR     where the pages go (default DIR/report, i.e. build/report)
EOF2
}

cmd_report() {
  local build="$ARCSYM_ROOT/build" out=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --build) build=${2:?--build needs a directory}; shift 2 ;;
      --out) out=${2:?--out needs a directory}; shift 2 ;;
      -h|--help) report_usage; return 0 ;;
      *) report_usage >&2; die "report: unknown argument '$1'" ;;
    esac
  done
  command -v python3 >/dev/null || die "report: python3 not found (apt-get install python3)"
  python3 "$ARCSYM_ROOT/tools/report/render.py" --build "$build" --out "${out:-$build/report}"
}
