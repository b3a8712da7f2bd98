#!/usr/bin/env bash
# The sanitizer run's verdict: no process of the suite wrote a report (an AddressSanitizer
# memory error, a leak not in leak_suppressions.txt, or an UndefinedBehaviorSanitizer
# "runtime error"). Prints every report found.
dir=${1:?usage: $0 REPORT_DIR}
shopt -s nullglob
# A process whose only leaks were suppressed still writes a file, with the table of
# suppressions used and no ERROR line: listed, not counted.
reports=()
for file in "$dir"/report*; do
  if grep -q -e "ERROR: " -e "runtime error: " "$file"; then
    reports+=("$file")
  else
    echo "note: $file: suppressed leaks only ($(grep -E '^ +[0-9]+ +[0-9]+ ' "$file" | awk '{print $3 " x" $1}' | tr '\n' ' '))"
  fi
done
if [ ${#reports[@]} -eq 0 ]; then
  echo "sanitizers: no reports"
  exit 0
fi
echo "sanitizers: ${#reports[@]} report(s)"
for report in "${reports[@]}"; do
  echo "=== $report"
  head -60 "$report"
done
exit 1
