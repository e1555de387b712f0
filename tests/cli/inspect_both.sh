#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# inspect_both.sh RUBBLE FILE: validates FILE, then lists it (one output for expect.sh).
set -eu
"$1" inspect --validate "$2"
"$1" inspect "$2"
