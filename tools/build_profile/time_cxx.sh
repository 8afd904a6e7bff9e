#!/usr/bin/env bash
# time_cxx.sh: compiler wrapper that logs each compile's CPU time and peak memory (build profile).
#
#   make CCACHE=$PWD/tools/build_profile/time_cxx.sh BUILD_PROFILE_LOG=/abs/log ...
# Appends one line per invocation to $BUILD_PROFILE_LOG: "user_s sys_s max_rss_kB output" (the
# output is the -o argument, "-" if none). Wall time is not logged: on a shared machine the summed
# CPU time of the compiles is the stable measure of build cost. Put ccache after it
# (BUILD_PROFILE_CCACHE=ccache) only to profile cached builds.
set -u
log=${BUILD_PROFILE_LOG:-build/build_profile.log}
out=-
prev=
for a in "$@"; do
  if [[ $prev == -o ]]; then out=$a; fi
  prev=$a
done
t=$(mktemp)
/usr/bin/time -f '%U %S %M' -o "$t" ${BUILD_PROFILE_CCACHE:-} "$@"
rc=$?
printf '%s %s\n' "$(tail -1 "$t")" "$out" >>"$log"
rm -f "$t"
exit $rc
