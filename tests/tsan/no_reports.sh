#!/usr/bin/env bash
# The ThreadSanitizer conformance run's verdict: no process wrote a report (a data race,
# a lock-order inversion, a signal-unsafe call in a handler, ...). Prints every report.
dir=${1:?usage: $0 REPORT_DIR}
shopt -s nullglob
reports=()
for file in "$dir"/report*; do
  grep -q "ThreadSanitizer" "$file" && reports+=("$file")
done
if [ ${#reports[@]} -eq 0 ]; then
  echo "ThreadSanitizer: no reports"
  exit 0
fi
echo "ThreadSanitizer: ${#reports[@]} report(s)"
for report in "${reports[@]}"; do
  echo "=== $report"
  head -80 "$report"
done
exit 1
