#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# expect.sh RC REGEX -- COMMAND...: runs COMMAND and passes when it exits with
# RC and its output (stdout and stderr, lines joined by spaces) matches the
# extended regular expression REGEX.
set -u
want_rc=$1; regex=$2; shift 2
[ "${1:-}" = "--" ] && shift
out=$("$@" 2>&1); rc=$?
printf '%s\n' "$out"
if [ "$rc" != "$want_rc" ]; then
  echo "expect.sh: exit code $rc, expected $want_rc" >&2; exit 1
fi
if ! printf '%s' "$out" | tr '\n' ' ' | grep -Eq -- "$regex"; then
  echo "expect.sh: output does not match: $regex" >&2; exit 1
fi
exit 0
