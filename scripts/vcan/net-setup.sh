# Sourced by vcan-run inside the fresh network namespace (native) or the UML guest.
# Brings up what the tests need: lo with multicast routed to it (LCM, udpmc) and, unless
# VCAN_RUN_NO_VCAN=1, vcan0 and vcan1. Fails loudly on the first step that does not work.
vcan_net_setup() {
  ip link set lo up || return 1
  ip link set lo multicast on || return 1
  ip route add 224.0.0.0/4 dev lo || return 1
  if [ "${VCAN_RUN_NO_VCAN:-0}" != 1 ]; then
    for i in vcan0 vcan1; do
      ip link add dev "$i" type vcan || return 1
      ip link set up "$i" || return 1
    done
  fi
}
