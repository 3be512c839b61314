#!/usr/bin/env python3
"""Queries of config/channels.yaml for scripts/mc.

  channels.py CHANNELS_YAML published-by SERVICE   channels SERVICE publishes, one per line
  channels.py CHANNELS_YAML exclude-regex SERVICE  a GLib regex matching every other channel
  channels.py CHANNELS_YAML outputs-regex SERVICE  the channels SERVICE alone publishes (replay --check)
  channels.py CHANNELS_YAML shared SERVICE         those it publishes with others (neither fed nor compared)
  channels.py CHANNELS_YAML inputs-regex SERVICE   every channel it does not publish, but MC_STATUS
  channels.py CHANNELS_YAML answered SERVICE       INPUT=OUTPUT for each output of SERVICE that answers
                                                   an input it may drop unseen (`answers:`)
"""
import re
import sys

import yaml


def published_by(channels, service):
    return [name for name, info in channels.items()
            if service in info["publishers"] or "*" in info["publishers"]]


def main():
    path, query, service = sys.argv[1:4]
    channels = yaml.safe_load(open(path))
    known = sorted({p for info in channels.values() for p in info["publishers"] if p != "*"})
    if service not in known:
        sys.exit(f"mc: error: unknown service '{service}'; services that publish: {', '.join(known)}")
    names = published_by(channels, service)
    if query == "published-by":
        print("\n".join(names))
    elif query == "exclude-regex":
        print("^(?!(?:" + "|".join(re.escape(n) for n in names) + ")$).*$")
    elif query in ("outputs-regex", "inputs-regex", "shared"):
        # a channel others publish too cannot be told apart in a log: neither fed nor compared
        own = [n for n in channels if channels[n]["publishers"] == [service]]
        shared = [n for n in channels if service in channels[n]["publishers"] and n not in own]
        if query == "outputs-regex":
            print("^(" + "|".join(re.escape(n) for n in own) + ")$")
        elif query == "shared":
            print(" ".join(shared))
        else:
            print("^(?!(?:" + "|".join(re.escape(n) for n in own + shared + ["MC_STATUS"]) + ")$).*$")
    elif query == "answered":
        for n, info in channels.items():
            if info["publishers"] == [service] and info.get("answers"):
                print(f"{info['answers']}={n}")
    else:
        sys.exit(f"unknown query {query}")


if __name__ == "__main__":
    main()
