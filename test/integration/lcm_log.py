"""The events of an LCM log file, read by its own format (the tests check files lcm-logger and
mc_recorder wrote without trusting either): (event number, timestamp us, channel, data size)."""
import struct


def events(path):
    with open(path, "rb") as f:
        while True:
            head = f.read(28)
            if len(head) < 28:
                return
            sync, number, stamp, channel_len, data_len = struct.unpack(">IqqII", head)
            assert sync == 0xEDA1DA01, f"{path} is not an LCM log"
            channel = f.read(channel_len).decode()
            f.seek(data_len, 1)
            yield number, stamp, channel, data_len
