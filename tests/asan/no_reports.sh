#!/usr/bin/env bash
# The AddressSanitizer run's verdict: no process of the conformance suite wrote a report
# (a memory error, or a leak not in leak_suppressions.txt). Prints every report found.
dir=${1:?usage: $0 REPORT_DIR}
shopt -s nullglob
reports=("$dir"/report*)
if [ ${#reports[@]} -eq 0 ]; then
  echo "AddressSanitizer: no reports"
  exit 0
fi
echo "AddressSanitizer: ${#reports[@]} report(s)"
for report in "${reports[@]}"; do
  echo "=== $report"
  head -60 "$report"
done
exit 1
