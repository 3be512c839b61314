#!/usr/bin/env python3
"""Compares what a service published in a replay with what it published in the recording
(scripts/mc replay LOG --only SERVICE --check).

  replay_check.py TYPES_DIR CHANNELS_YAML SERVICE RECORDED_LOG REPLAYED_LOG

The recorded outputs are the events, from SERVICE's first heartbeat on, of the channels SERVICE
alone publishes; the replayed ones are every event of REPLAYED_LOG (mc_replay_feed's). Channel
by channel, in order (paired by utime where the type has one): a message equal byte for byte is
identical; one that differs only in the
fields config/channels.yaml lists as wall_clock (a planning time) is identical too. Prints
`identical: N messages` and exits 0, or the first divergence (channel, message index and utime,
field, both values) and exits 1, or exits 2 (inconclusive) when that divergence follows an input
the recording lost (lcm-logger drops messages on a loaded machine): the replay was then fed
another input stream than the service saw. The last line is always
`summary: K of N recorded messages identical` (K counts up to the first divergence).
"""
import importlib
import math
import os
import sys

import yaml

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from lcm_echo import log_events  # noqa: E402


def first_difference(a, b, path=""):
    """The dotted path of the first field where a and b differ, with both values; None if equal."""
    if hasattr(a, "__slots__"):
        for k in a.__slots__:
            d = first_difference(getattr(a, k), getattr(b, k), f"{path}.{k}" if path else k)
            if d:
                return d
        return None
    if isinstance(a, (list, tuple)):
        if len(a) != len(b):
            return (f"{path} (length)", len(a), len(b))
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}.{i}")
            if d:
                return d
        return None
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return None
    return None if a == b else (path, a, b)


def main():
    types_dir, channels_yaml, service, recorded_log, replayed_log = sys.argv[1:6]
    # the utimes of the inputs the feed went on without an answer to (mc_replay_feed --stalls-out):
    # the replayed service did not get them (lost on its bus) or ignored them
    stalls = sys.argv[6] if len(sys.argv) > 6 else ""
    unanswered_inputs = [int(x) for x in open(stalls).read().split()] if stalls and os.path.exists(stalls) else []
    sys.path.insert(0, types_dir)
    channels = yaml.safe_load(open(channels_yaml))
    own = [n for n, info in channels.items() if info["publishers"] == [service]]
    types, wall = {}, {}
    for name in own + ["MC_STATUS"]:
        package, type_name = channels[name]["type"].split(".")
        types[name] = getattr(importlib.import_module(f"{package}.{type_name}"), type_name)
        wall[name] = set(channels[name].get("wall_clock") or [])

    # the recorded outputs, and the utimes of the inputs the log holds (every message type starts
    # with utime, after the 8-byte fingerprint): a recorded output whose input the log lacks
    # cannot be replayed
    shared = [n for n, info in channels.items() if service in info["publishers"] and n not in own]
    recorded = {n: [] for n in own}
    input_utimes = set()
    # an output that answers one input channel (`answers:`, surface_mapper's maps the depth
    # image of their utime) lacks its input when that channel has no message of its utime
    answered = {n: channels[n]["answers"] for n in own if channels[n].get("answers")}
    answer_inputs = {c: set() for c in answered.values()}
    # and may read a message of another channel at its input's utime (`reads:`, the robot's state
    # at an image's time for surface_mapper's self filter): without it the replay read another
    reads = {n: channels[n]["reads"] for n in answered if channels[n].get("reads")}
    read_utimes = {c: set() for c in reads.values()}
    started = False
    for channel, _, data in log_events(recorded_log):
        if not started:
            started = channel == "MC_STATUS" and types["MC_STATUS"].decode(data).name == service
        elif channel in recorded:
            recorded[channel].append(data)
        elif channel not in shared and channel != "MC_STATUS" and len(data) >= 16:
            input_utimes.add(int.from_bytes(data[8:16], "big", signed=True))
            if channel in answer_inputs:
                answer_inputs[channel].add(int.from_bytes(data[8:16], "big", signed=True))
            if channel in read_utimes:
                read_utimes[channel].add(int.from_bytes(data[8:16], "big", signed=True))
    if not started:
        sys.exit(f"mc replay --check: {recorded_log} holds no heartbeat of {service}: it was not running")
    replayed = {n: [] for n in own}
    for channel, _, data in log_events(replayed_log):
        if channel in replayed:
            replayed[channel].append(data)

    identical = unrecorded = lost_inputs = 0
    first_lost = None  # utime of the first input the recording lacks
    # utime of the first input the replay answered and the recording has no answer to: lcm-logger
    # dropped the answer, or the service never received that input live (a UDP receive queue
    # overflowing on a loaded machine), after which its state differs from the replay's
    first_unanswered = None

    total = sum(len(recorded[c]) for c in own)
    # the first recorded answer whose `reads:` message the recording lacks: from it on the replay
    # answered from another input than the service did
    partial = [(u, c) for c in reads for u in (int.from_bytes(d[8:16], "big", signed=True) for d in recorded[c])
               if u not in read_utimes[reads[c]]]
    first_partial = min(partial) if partial else None

    def summary():
        print(f"summary: {identical} of {total} recorded messages identical")

    def diverged(text, utime):
        code = judged(text, utime)
        summary()
        return code

    def judged(text, utime):
        # past an input the recording lost, the replay was fed another input stream than the
        # service was: not the service's divergence, and nothing more can be compared exactly
        if first_lost is not None and utime is not None and utime > first_lost:
            print(f"inconclusive: {text}; it follows the input at utime {first_lost}, which the recording lacks "
                  f"(lcm-logger dropped it): {identical} messages identical up to there")
            return 2
        if first_unanswered is not None and utime is not None and utime > first_unanswered:
            print(f"inconclusive: {text}; it follows the input at utime {first_unanswered}, whose answer the "
                  f"recording lacks (lcm-logger dropped it, or the service never received the input live): "
                  f"{identical} messages identical up to there")
            return 2
        if first_partial is not None and utime is not None and utime >= first_partial[0]:
            u, c = first_partial
            print(f"inconclusive: {text}; it follows the {c} at utime {u}, whose {reads[c]} of that utime the "
                  f"recording lacks (lcm-logger dropped it; the replay read another): {identical} messages identical "
                  f"up to there")
            return 2
        fed_unanswered = [u for u in unanswered_inputs if u >= 0 and utime is not None and utime >= u]
        if fed_unanswered:
            print(f"inconclusive: {text}; it follows the input at utime {min(fed_unanswered)}, which the replayed "
                  f"service never answered (the feed went on without it: lost on the replay's bus, or ignored): "
                  f"{identical} messages identical up to there")
            return 2
        print(f"diverged: {text}")
        return 1

    for channel in own:
        # Paired by utime (the time of the input a message answers) where the type has one: a
        # message the replay has and the recording lacks is one lcm-logger dropped (its queue
        # overflows on a loaded machine), counted, not compared; the reverse is a divergence.
        rec = [(types[channel].decode(r), r) for r in recorded[channel]]
        rep = [(types[channel].decode(p), p) for p in replayed[channel]]
        keyed = bool(rec) and hasattr(rec[0][0], "utime")
        j = 0
        for i, (a, r) in enumerate(rec):
            if keyed:
                while j < len(rep) and rep[j][0].utime < a.utime:
                    if first_unanswered is None:
                        first_unanswered = rep[j][0].utime
                    j += 1
                    unrecorded += 1
            if j >= len(rep) or (keyed and rep[j][0].utime != a.utime):
                utime = getattr(a, "utime", None)
                inputs = answer_inputs[answered[channel]] if channel in answered else input_utimes
                if keyed and utime not in inputs:
                    lost_inputs += 1  # it answered an input lcm-logger dropped
                    first_lost = utime if first_lost is None else min(first_lost, utime)
                    continue
                return diverged(f"{channel} message {i} (utime {utime}): the replay has no such message; "
                                f"{identical} identical before it", utime)
            b, p = rep[j]
            j += 1
            if r == p:
                identical += 1
                continue
            for f in wall[channel]:
                setattr(b, f, getattr(a, f))
            d = first_difference(a, b)
            if d is None:
                identical += 1
                continue
            field, want, got = d
            utime = getattr(a, "utime", None)
            return diverged(f"{channel} message {i} (utime {utime}), field {field}: recorded {want!r}, replayed "
                            f"{got!r}; {identical} identical before it", utime)
        unrecorded += len(rep) - j
    left_out = ", ".join(f"{c}.{f}" for c in own for f in sorted(wall[c]))
    counts = ", ".join(f"{c} {len(recorded[c])}" for c in own)
    print(f"identical: {identical} messages ({counts})" + (f"; wall-clock fields left out: {left_out}" if left_out else "")
          + (f"; {unrecorded} replayed messages are not in the recording (lcm-logger dropped them)" if unrecorded else "")
          + (f"; {lost_inputs} recorded messages answer inputs the recording lacks" if lost_inputs else ""))
    summary()
    return 0


if __name__ == "__main__":
    sys.exit(main())
