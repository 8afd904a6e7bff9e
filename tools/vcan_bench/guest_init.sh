#!/bin/sh
# guest_init.sh: PID 1 of the user-mode Linux bench kernel: CAN modules, vcan buses, one job.
#
# Booted by uml_run.sh with the host filesystem as a read-only root. Its parameters come from
# the kernel command line, which the kernel hands to init as environment variables:
#   fwroot=DIR   the checkout (binaries are run from there; /tmp is a tmpfs, a checkout below
#                /tmp is mounted again at its path)
#   fwout=DIR    host folder mounted read-write at /mnt/out: the only way results get back
#   fwvcan=LIST  buses to create, e.g. vcan0:72,vcan1:16 (name:MTU; 72 = CAN FD, 16 = classic)
#   fwjob=FILE   shell script to run with /mnt/out as its output folder (FW_OUT)
#   fwparams=FILE  handed to the job as FW_PARAMS
# The job's exit status lands in /mnt/out/job.rc (the kernel's own exit status means nothing).
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs tmpfs /mnt
mount -t tmpfs tmpfs /tmp
# A checkout below /tmp would be hidden by that tmpfs: mount it again, read-only, at its path.
case "$fwroot" in
  /tmp/*) mkdir -p "$fwroot" && mount -t hostfs none "$fwroot" -o "$fwroot" && mount -o remount,ro "$fwroot" ;;
esac
mkdir -p /mnt/out
if ! mount -t hostfs none /mnt/out -o "$fwout"; then
  echo "guest: cannot mount $fwout" >&2
  halt -f
fi
log=/mnt/out/guest.log
{
  echo "guest: kernel $(uname -r)"
  mods=/usr/lib/uml/modules/$(uname -r)/kernel
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
    insmod "$mods/$m" || echo "guest: insmod $m failed"
  done
  ip link set lo up
  # One `ip` process for every bus (process start-up is slow in this kernel).
  batch=/tmp/vcan.batch
  : >"$batch"
  for spec in $(echo "$fwvcan" | tr ',' ' '); do
    echo "link add dev ${spec%%:*} mtu ${spec#*:} type vcan" >>"$batch"
    echo "link set ${spec%%:*} up" >>"$batch"
  done
  ip -batch "$batch" && echo "guest: vcan buses up: $fwvcan" || echo "guest: cannot create the vcan buses"
} >"$log" 2>&1
cd "$fwroot" || halt -f
FW_OUT=/mnt/out FW_PARAMS="$fwparams" sh "$fwjob" >/mnt/out/job.log 2>&1
echo $? >/mnt/out/job.rc
sync
halt -f
