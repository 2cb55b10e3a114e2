#!/bin/bash
# Loads the bash completion ($1) and completes command lines of the imutrack in $2 the way bash
# does on TAB: COMP_WORDS and COMP_CWORD set, the function called, COMPREPLY read.
set -eu
completion=$1 imutrack=$2
# shellcheck source=/dev/null
source "$completion"

failures=0
# expect "WORDS..." "EXPECTED...": completing the last word (may be empty) offers exactly these.
expect() {
  read -r -a COMP_WORDS <<<"$1"
  [[ $1 == *" " ]] && COMP_WORDS+=("")
  COMP_WORDS[0]=$imutrack
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _imutrack
  local got
  got=$(printf '%s\n' "${COMPREPLY[@]}" | sort | xargs)
  if [[ $got != "$2" ]]; then
    echo "completing \"$1\": expected \"$2\", got \"$got\"" >&2
    failures=$((failures + 1))
  fi
}

expect "imutrack re" "replay"
expect "imutrack ca" "calibrate capture"
expect "imutrack calibrate " "bias mag multipos"
expect "imutrack calibrate m" "mag multipos"
expect "imutrack replay --tr" "--truth --truth-from-message --truth-output"
expect "imutrack replay log.csv --seg" "--segments"
expect "imutrack replay -" "$("$imutrack" replay --help | grep -Eo '^  (-[[:alnum:]],)?--[[:alnum:]-]+' |
  tr ',' '\n' | tr -d ' ' | sort | xargs)"
expect "imutrack replay --integrator " "first second"
expect "imutrack replay --protocol v" "vectornav"
expect "imutrack calibrate bias --" "$("$imutrack" calibrate bias --help |
  grep -Eo '^  (-[[:alnum:]],)?--[[:alnum:]-]+' | sed 's/.*,//; s/ //g' | sort | xargs)"

# A file name where a log goes.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
touch "$dir/trial_07.csv.gz"
expect "imutrack replay $dir/trial" "$dir/trial_07.csv.gz"

if ((failures)); then
  echo "$failures completions wrong" >&2
  exit 1
fi
echo "bash completion: subcommands, options, option values and files complete"
