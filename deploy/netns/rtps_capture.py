#!/usr/bin/env python3
"""Classifies what a namespace robot sends on TEAM, per second, by RTPS submessage.

Run inside a robot's namespace while a netns run goes (needs root; docs/network.md):
    ip netns exec <prefix>-r1 deploy/netns/rtps_capture.py --interface team0 --seconds 30 --out r1.json
(deploy/netns/capture_run.sh wraps a whole capped run with one capture per robot.)

Counts outgoing Ethernet frame bytes (what the interface counters and tbf count) and puts
each datagram in one class: spdp (participant announcements), sedp (endpoint discovery),
wlp (liveliness), data (first send of a user sample or fragment), repair (a user sample or
fragment sent again), heartbeat, acknack, gap, other. IP fragments after the first count with
the datagram they belong to. Prints a table and writes per-second bins as JSON.
"""

import argparse
import json
import os
import signal
import socket
import struct
import time

ETH_P_ALL = 0x0003
PACKET_OUTGOING = 4
CLASSES = ["spdp", "sedp", "wlp", "data", "repair", "heartbeat", "acknack", "gap", "other"]
BUILTIN = {0x000100C2: "spdp", 0x000003C2: "sedp", 0x000004C2: "sedp", 0x000200C2: "wlp"}


def classify(rtps, seen):
    """The class of one RTPS message (the first data/control submessage decides)."""
    if len(rtps) < 20 or rtps[:4] != b"RTPS":
        return "other"
    prefix = rtps[8:20]
    pos = 20
    kinds = []
    while pos + 4 <= len(rtps):
        sid, flags, length = rtps[pos], rtps[pos + 1], None
        length = struct.unpack("<H" if flags & 1 else ">H", rtps[pos + 2:pos + 4])[0]
        body = rtps[pos + 4:pos + 4 + length]
        little = "<" if flags & 1 else ">"
        if sid in (0x15, 0x16) and len(body) >= 20:  # DATA, DATA_FRAG
            writer = struct.unpack(">I", body[8:12])[0]
            if writer in BUILTIN:
                kinds.append(BUILTIN[writer])
            else:
                high, low = struct.unpack(little + "iI", body[12:20])
                frag = struct.unpack(little + "I", body[20:24])[0] if sid == 0x16 and len(body) >= 24 else 0
                key = (prefix, writer, (high << 32) | low, frag)
                kinds.append("repair" if key in seen else "data")
                seen.add(key)
        elif sid in (0x07, 0x13):
            kinds.append("heartbeat")
        elif sid in (0x06, 0x12):
            kinds.append("acknack")
        elif sid == 0x08:
            kinds.append("gap")
        if length == 0:
            break
        pos += 4 + length
    for k in ("spdp", "sedp", "wlp", "repair", "data", "gap", "heartbeat", "acknack"):
        if k in kinds:
            return k
    return "other"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--interface", default="team0")
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--out", default="")
    ap.add_argument("--while-pid", type=int, default=0, help="stop when this process has exited (e.g. the launcher)")
    args = ap.parse_args()
    sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    sock.bind((args.interface, 0))
    sock.settimeout(0.2)
    # The launcher's tear-down sends SIGTERM to everything left in the namespace: finish then.
    def on_term(*_):
        raise KeyboardInterrupt
    signal.signal(signal.SIGTERM, on_term)
    seen = set()
    frag_class = {}  # IP id -> class of the datagram's first fragment
    bins = {}
    start = time.monotonic()
    try:
        capture(sock, args, start, seen, frag_class, bins)
    except KeyboardInterrupt:
        pass
    report(bins, args)


def capture(sock, args, start, seen, frag_class, bins):
    while time.monotonic() - start < args.seconds:
        if args.while_pid and not os.path.exists(f"/proc/{args.while_pid}"):
            break
        try:
            frame, addr = sock.recvfrom(65535)
        except socket.timeout:
            continue
        except OSError:
            break  # the interface went away
        if addr[2] != PACKET_OUTGOING or len(frame) < 34 or frame[12:14] != b"\x08\x00":
            continue
        ip = frame[14:]
        ihl = (ip[0] & 0x0F) * 4
        ident, frag_field = struct.unpack(">HH", ip[4:8])
        offset = (frag_field & 0x1FFF) * 8
        if ip[9] != 17:
            cls = "other"
        elif offset:
            cls = frag_class.get(ident, "other")
        else:
            cls = classify(ip[ihl + 8:], seen)
            if frag_field & 0x2000:
                frag_class[ident] = cls
        second = int(time.monotonic() - start)
        row = bins.setdefault(second, dict.fromkeys(CLASSES, 0))
        row[cls] += len(frame) + 4  # the frame check sequence the counters include


def report(bins, args):
    seconds = max(bins) + 1 if bins else 0
    series = [bins.get(s, dict.fromkeys(CLASSES, 0)) for s in range(seconds)]
    totals = {c: sum(r[c] for r in series) for c in CLASSES}
    print("class      mean B/s")
    for c in CLASSES:
        print(f"{c:10s} {totals[c] / max(seconds, 1):9.0f}")
    window = [sum(sum(r.values()) for r in series[i:i + 5]) / 5.0 for i in range(max(seconds - 4, 1))]
    peak = max(range(len(window)), key=lambda i: window[i]) if window else 0
    print(f"total mean {sum(totals.values()) / max(seconds, 1):.0f} B/s; busiest 5 s from {peak} s: {window[peak] if window else 0:.0f} B/s")
    if window:
        share = {c: sum(r[c] for r in series[peak:peak + 5]) / 5.0 for c in CLASSES}
        print("busiest 5 s by class: " + ", ".join(f"{c} {v:.0f}" for c, v in share.items() if v))
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"interface": args.interface, "seconds": seconds, "bins": series, "totals": totals}, f)


if __name__ == "__main__":
    main()
