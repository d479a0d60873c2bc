#!/bin/bash
# PID 1 of the user-mode Linux guest that scripts/vcan-run boots (root = the host's / via
# hostfs). Loads the kernel's CAN modules, sets up the network, runs the command described in
# $vcanrun_dir (from the kernel command line) and records its output and exit status there.
# It must never exit: PID 1 exiting panics the guest. It always ends in poweroff.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
dir=${vcanrun_dir:?}
log() { echo "vcan-run guest: $*" >> "$dir/guest.log"; }
finish() {
  sync
  poweroff -f > /dev/null 2>&1
  echo o > /proc/sysrq-trigger
  sleep 10
}
trap finish EXIT

mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs tmpfs /run 2> /dev/null
mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm 2> /dev/null
date +%s.%N > "$dir/t_booted"

modules=/usr/lib/uml/modules/$(uname -r)/kernel
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  if ! insmod "$modules/$m" 2>> "$dir/guest.log"; then
    log "insmod $modules/$m failed"
    echo 125 > "$dir/rc.tmp" && mv "$dir/rc.tmp" "$dir/rc"
    exit
  fi
done
. "$dir/net-setup.sh"
if ! VCAN_RUN_NO_VCAN=$(cat "$dir/no_vcan") vcan_net_setup 2>> "$dir/guest.log"; then
  log "network setup failed"
  echo 125 > "$dir/rc.tmp" && mv "$dir/rc.tmp" "$dir/rc"
  exit
fi

while IFS== read -r k v; do
  echo "$v" > "/proc/sys/net/core/$k" 2>> "$dir/guest.log" || log "cannot set net.core.$k to $v"
done < "$dir/net_core"

# The caller's environment and working directory, then the command itself.
. "$dir/env"
cd "$(cat "$dir/cwd")" || { log "cannot cd to $(cat "$dir/cwd")"; echo 125 > "$dir/rc"; exit; }
date +%s.%N > "$dir/t_ready"
timeout --kill-after=2 "$(cat "$dir/timeout")" "${cmd[@]}" < /dev/null > "$dir/stdout" 2> "$dir/stderr"
rc=$?
awk '$1 == "Udp:" && ++n == 2 { print $6 }' /proc/net/snmp > "$dir/udp_rcvbuf_errors"
sync
echo $rc > "$dir/rc.tmp" && mv "$dir/rc.tmp" "$dir/rc"
sync
