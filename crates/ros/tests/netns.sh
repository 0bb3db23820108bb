#!/bin/sh
# Runs "$@" inside a network namespace of its own that holds only the loopback interface, with
# multicast routed on it: DDS discovery works there and nothing reaches the host's interfaces.
# Needs root (or CAP_SYS_ADMIN), as CI has.
exec unshare -n sh -c 'ip link set lo up multicast on && ip route add 224.0.0.0/4 dev lo && exec "$@"' netns "$@"
