#!/usr/bin/env python3
"""scripts/lib/replay_check.py on two small logs: a replay that lacks the answer to an input is a
divergence, unless the feed says it went on without an answer to that input (mc_replay_feed
--stalls-out): then it is inconclusive, and a divergence before that input is still one."""
import os
import struct
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.environ.get("MC_ROOT", os.path.join(os.path.dirname(__file__), "..", "..")))
TYPES = os.environ.get("MC_LCMTYPES_PY", os.path.join(ROOT, "build", "lcmtypes", "python"))
sys.path.insert(0, TYPES)
from mc import joint_command_t, robot_state_t, service_status_t  # noqa: E402


def write_log(path, events):
    with open(path, "wb") as f:
        for n, (channel, msg) in enumerate(events):
            data, name = msg.encode(), channel.encode()
            f.write(struct.pack(">IqqII", 0xEDA1DA01, n, 1000 * n, len(name), len(data)) + name + data)


def heartbeat():
    s = service_status_t()
    s.name = "whole_body_ctrl"
    return ("MC_STATUS", s)


def state(utime):
    s = robot_state_t()
    s.utime = utime
    return ("EST_ROBOT_STATE", s)


def command(utime, torque=1.0):
    c = joint_command_t()
    c.utime = utime
    c.num_joints = 1
    c.joint_name, c.torque, c.position, c.velocity, c.kp, c.kd = ["j"], [torque], [0.0], [0.0], [0.0], [0.0]
    return ("ROBOT_COMMAND", c)


class ReplayCheck(unittest.TestCase):
    def check(self, replayed, stalls=None):
        d = tempfile.mkdtemp()
        write_log(os.path.join(d, "rec.lcmlog"),
                  [heartbeat()] + [e for u in (1, 2, 3) for e in (state(u), command(u))])
        write_log(os.path.join(d, "rep.lcmlog"), replayed)
        args = [sys.executable, os.path.join(ROOT, "scripts/lib/replay_check.py"), TYPES,
                os.path.join(ROOT, "config/channels.yaml"), "whole_body_ctrl", os.path.join(d, "rec.lcmlog"),
                os.path.join(d, "rep.lcmlog")]
        if stalls is not None:
            with open(os.path.join(d, "stalls.txt"), "w") as f:
                f.write("".join(f"{u}\n" for u in stalls))
            args.append(os.path.join(d, "stalls.txt"))
        p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        return p.returncode, p.stdout

    def test_identical(self):
        rc, out = self.check([command(1), command(2), command(3)])
        self.assertEqual(rc, 0, out)
        self.assertIn("identical: 3 messages", out)

    def test_a_missing_answer_diverges(self):
        rc, out = self.check([command(1), command(3)])
        self.assertEqual(rc, 1, out)
        self.assertIn("ROBOT_COMMAND message 1 (utime 2): the replay has no such message", out)

    def test_a_missing_answer_to_an_input_the_feed_went_on_without_is_inconclusive(self):
        rc, out = self.check([command(1), command(3)], stalls=[2])
        self.assertEqual(rc, 2, out)
        self.assertIn("follows the input at utime 2, which the replayed service never answered", out)
        self.assertIn("1 messages identical up to there", out)

    def test_a_divergence_before_the_unanswered_input_is_still_one(self):
        rc, out = self.check([command(1, torque=2.0), command(3)], stalls=[2])
        self.assertEqual(rc, 1, out)
        self.assertIn("diverged: ROBOT_COMMAND message 0 (utime 1), field torque", out)


if __name__ == "__main__":
    unittest.main()
