#!/usr/bin/env python3
"""Where the wire bytes of each DDS writer go: per writer, its datagrams and their submessages.

Needs root (a read-only AF_PACKET socket; changes nothing). On the host, during a run:
    deploy/netns/rtps_writers.py --interface lo --seconds 30 --ports 29150-29399
(TEAM domain d uses UDP ports 7400 + 250 d ... + 249: domain 87 is 29150-29399.) Inside a
namespace run: ip netns exec <prefix>-r1 deploy/netns/rtps_writers.py --interface team0 ...

Groups the datagrams by (GUID prefix of the sender, entity id of the first DATA writer;
"control" for datagrams without DATA) and prints, per group: datagrams, samples, UDP payload
bytes per datagram (what Fast DDS's RTPS_SENT statistic counts), serialized payload per
sample, the mean bytes per datagram of each submessage kind (0x80 is the statistics
submessage Debian's build adds), and the destination addresses. User writers' entity ids
end in 02/03 and are numbered in creation order (robot_agent: 0x103 telemetry, 0x303 map
deltas, 0x503 view deltas, as identified by rate and size in docs/network.md).
"""

import argparse
import collections
import socket
import struct
import time

NAMES = {0x01: "PAD", 0x06: "ACKNACK", 0x07: "HEARTBEAT", 0x08: "GAP", 0x09: "INFO_TS", 0x0C: "INFO_SRC",
         0x0E: "INFO_DST", 0x12: "NACK_FRAG", 0x13: "HB_FRAG", 0x15: "DATA", 0x16: "DATA_FRAG"}
PACKET_OUTGOING = 4


def submessages(rtps):
    """(kind, bytes, writer entity id or None, payload bytes) of each submessage after the header."""
    off, out = 20, []
    while off + 4 <= len(rtps):
        sid, flags = rtps[off], rtps[off + 1]
        length = struct.unpack("<H" if flags & 1 else ">H", rtps[off + 2:off + 4])[0]
        if length == 0:
            length = len(rtps) - off - 4
        writer = rtps[off + 12:off + 16].hex() if sid == 0x15 else None
        out.append((NAMES.get(sid, "0x%02x" % sid), 4 + length, writer, 4 + length - 24 if writer else 0))
        off += 4 + length
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--interface", default="lo")
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--ports", default="7400-65535", help="destination UDP ports, lo-hi")
    ap.add_argument("--top", type=int, default=30)
    args = ap.parse_args()
    low, high = (int(p) for p in args.ports.split("-"))
    sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
    sock.bind((args.interface, 0))
    sock.settimeout(0.5)
    groups = collections.defaultdict(lambda: {"dgrams": 0, "udp": 0, "samples": 0, "payload": 0,
                                              "sub": collections.Counter(), "dst": collections.Counter()})
    end = time.time() + args.seconds
    while time.time() < end:
        try:
            frame, addr = sock.recvfrom(70000)
        except socket.timeout:
            continue
        if args.interface == "lo" and addr[2] == PACKET_OUTGOING:
            continue  # lo shows every frame twice
        if len(frame) < 62 or frame[12:14] != b"\x08\x00":
            continue
        ip = frame[14:]
        if ip[9] != 17:
            continue
        udp = ip[(ip[0] & 15) * 4:]
        dport = struct.unpack("!H", udp[2:4])[0]
        rtps = udp[8:]
        if not low <= dport <= high or rtps[:4] != b"RTPS":
            continue
        subs = submessages(rtps)
        writers = [s for s in subs if s[2]]
        g = groups[(rtps[8:20].hex(), writers[0][2] if writers else "control")]
        g["dgrams"] += 1
        g["udp"] += len(rtps)
        g["dst"][socket.inet_ntoa(ip[16:20])] += 1
        for kind, size, writer, payload in subs:
            g["sub"][kind] += size
            if writer:
                g["samples"] += 1
                g["payload"] += payload
    print("sender prefix | writer | datagrams | samples | UDP B/datagram | payload B/sample | submessage B/datagram | destinations")
    for (prefix, writer), g in sorted(groups.items(), key=lambda kv: -kv[1]["udp"])[:args.top]:
        subs = ", ".join("%s %.1f" % (k, v / g["dgrams"]) for k, v in g["sub"].items())
        print("%s | %s | %d | %d | %.0f | %.0f | %s | %s" % (prefix, writer, g["dgrams"], g["samples"], g["udp"] / g["dgrams"],
              g["payload"] / max(1, g["samples"]), subs, dict(g["dst"])))


if __name__ == "__main__":
    main()
