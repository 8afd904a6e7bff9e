#!/usr/bin/env bash
# forbidden_symbols_test.sh: the real check over every firmware, drivers and HAL object.
set -u
mapfile -t objs < "$BUILD/checks/embedded-objects.txt"
exec tools/checks/forbidden_symbols.sh ld/forbidden_symbols.txt "$BUILD/checks/embedded-partial.o" "${objs[@]}"
