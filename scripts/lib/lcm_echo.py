#!/usr/bin/env python3
"""Decoded LCM messages as JSON lines, live or from a log, for grep and jq (scripts/mc echo).

  lcm_echo.py TYPES_DIR CHANNELS_YAML CHANNEL_REGEX [--log LOG] [--lcm-url URL]
              [--fields a.b,c] [--rate HZ] [--count N] [--full]

Each line: {"channel": ..., "time": seconds (the log's or the receive time), "msg": {...}};
with --fields, "msg" holds those dotted paths only (a number indexes an array: steps.0.foot).
The types are lcm-gen's Python classes (TYPES_DIR, made by the build); the channel's type comes
from config/channels.yaml. Arrays of more than 64 numbers are summarised (length, min, max)
unless --full; byte arrays always are. --rate keeps at most HZ messages a second per channel
(by message time); --count stops after N lines. Live, it joins the URL's multicast group and
reassembles LCM's fragments itself (Debian has no Python LCM module).
"""
import argparse
import importlib
import json
import math
import re
import socket
import struct
import sys
import time

import yaml

LOG_SYNC = 0xEDA1DA01
SHORT_MAGIC, LONG_MAGIC = 0x4C433032, 0x4C433033  # "LC02", "LC03"


def to_json(value, full):
    if hasattr(value, "__slots__"):
        return {k: to_json(getattr(value, k), full) for k in value.__slots__}
    if isinstance(value, (bytes, bytearray)):
        return {"bytes": len(value)}
    if isinstance(value, (list, tuple)):
        if not full and len(value) > 64 and all(isinstance(v, (int, float)) for v in value):
            finite = [v for v in value if not (isinstance(v, float) and not math.isfinite(v))]
            return {"length": len(value), "min": to_json(min(finite), full) if finite else None,
                    "max": to_json(max(finite), full) if finite else None}
        return [to_json(v, full) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)  # JSON has no nan or inf
    return value


def pick(obj, path):
    for part in path.split("."):
        if isinstance(obj, dict) and part in obj:
            obj = obj[part]
        elif isinstance(obj, list) and part.isdigit() and int(part) < len(obj):
            obj = obj[int(part)]
        else:
            raise KeyError(path)
    return obj


def log_events(path):
    """(channel, seconds, payload) of each event of an LCM log file."""
    with open(path, "rb") as f:
        while True:
            head = f.read(28)
            if len(head) < 28:
                return
            sync, _, utime, channel_len, data_len = struct.unpack(">IqqII", head)
            if sync != LOG_SYNC:
                sys.exit(f"mc echo: {path} is not an LCM log (bad sync word at byte {f.tell() - 28})")
            channel = f.read(channel_len).decode("utf-8", "replace")
            data = f.read(data_len)
            if len(data) < data_len:
                return  # a log cut short (the recorder stopped): what came before stands
            yield channel, utime * 1e-6, data


def live_events(url):
    """(channel, seconds, payload) of each message on an udpm:// URL."""
    m = re.match(r"udpm://([0-9.]+):([0-9]+)", url or "udpm://239.255.76.67:7667")
    if not m:
        sys.exit(f"mc echo: only udpm:// URLs, not {url!r}")
    group, port = m.group(1), int(m.group(2))
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    if hasattr(socket, "SO_REUSEPORT"):
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    sock.bind(("", port))
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, socket.inet_aton(group) + socket.inet_aton("0.0.0.0"))
    partial = {}  # (sender, seqno) -> [channel, size, fragments left, buffer]
    while True:
        packet, sender = sock.recvfrom(65536)
        if len(packet) < 8:
            continue
        magic, seqno = struct.unpack(">II", packet[:8])
        if magic == SHORT_MAGIC:
            end = packet.find(b"\0", 8)
            if end > 0:
                yield packet[8:end].decode("utf-8", "replace"), time.time(), packet[end + 1:]
        elif magic == LONG_MAGIC and len(packet) >= 20:
            size, offset, number, count = struct.unpack(">IIHH", packet[8:20])
            body = packet[20:]
            key = (sender, seqno)
            if number == 0:
                end = body.find(b"\0")
                if end < 0:
                    continue
                partial[key] = [body[:end].decode("utf-8", "replace"), size, count, bytearray(size)]
                body = body[end + 1:]
            entry = partial.get(key)
            if entry is None or offset + len(body) > size:
                continue  # its first fragment was lost: the message is
            entry[3][offset:offset + len(body)] = body
            entry[2] -= 1
            if entry[2] == 0:
                del partial[key]
                yield entry[0], time.time(), bytes(entry[3])
            if len(partial) > 256:  # lost fragments leave entries: forget the oldest
                partial.pop(next(iter(partial)))


def main():
    ap = argparse.ArgumentParser(description="decoded LCM messages as JSON lines")
    ap.add_argument("types_dir")
    ap.add_argument("channels_yaml")
    ap.add_argument("channel", help="a regular expression matching whole channel names")
    ap.add_argument("--log")
    ap.add_argument("--lcm-url")
    ap.add_argument("--fields", help="comma-separated dotted paths of the message")
    ap.add_argument("--rate", type=float, help="at most this many messages a second per channel")
    ap.add_argument("--count", type=int, help="stop after this many lines")
    ap.add_argument("--full", action="store_true", help="print long arrays whole")
    a = ap.parse_args()
    if a.rate is not None and not a.rate > 0:
        sys.exit("mc echo: --rate must be > 0")
    if a.count is not None and a.count < 1:
        sys.exit("mc echo: --count must be >= 1")
    try:
        pattern = re.compile(a.channel)
    except re.error as e:
        sys.exit(f"mc echo: bad channel regex {a.channel!r}: {e}")
    sys.path.insert(0, a.types_dir)
    channels = yaml.safe_load(open(a.channels_yaml))
    types = {}
    for name, info in channels.items():
        package, type_name = info["type"].split(".")
        types[name] = getattr(importlib.import_module(f"{package}.{type_name}"), type_name)
    if not any(pattern.fullmatch(c) for c in channels):
        sys.exit(f"mc echo: no channel matches {a.channel!r}; channels: {', '.join(channels)}")
    fields = a.fields.split(",") if a.fields else None
    last = {}
    printed = 0
    events = log_events(a.log) if a.log else live_events(a.lcm_url)
    try:
        for channel, stamp, data in events:
            if not pattern.fullmatch(channel) or channel not in types:
                continue
            if a.rate and channel in last and stamp - last[channel] < 1.0 / a.rate:
                continue
            last[channel] = stamp
            try:
                msg = to_json(types[channel].decode(data), a.full)
            except Exception as e:  # a message that does not decode is reported, not fatal
                print(json.dumps({"channel": channel, "time": stamp, "error": f"does not decode: {e}"}), flush=True)
                continue
            if fields:
                try:
                    msg = {f: pick(msg, f) for f in fields}
                except KeyError as e:
                    sys.exit(f"mc echo: {channel} has no field {e.args[0]!r}; it has: {', '.join(msg)}")
            print(json.dumps({"channel": channel, "time": stamp, "msg": msg}), flush=True)
            printed += 1
            if a.count and printed >= a.count:
                return
    except (BrokenPipeError, KeyboardInterrupt):
        pass


if __name__ == "__main__":
    main()
