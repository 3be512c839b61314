#!/usr/bin/env python3
"""scripts/lib/replay_check.py on two small logs: a replay that lacks the answer to an input is a
divergence, unless the feed says it went on without an answer to that input (mc_replay_feed
--stalls-out): then it is inconclusive, and a divergence before that input is still one. A map
whose image's state (`reads:` in config/channels.yaml) the recording lacks is inconclusive from
that map on, and a divergence with every state present is one."""
import os
import struct
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.environ.get("MC_ROOT", os.path.join(os.path.dirname(__file__), "..", "..")))
TYPES = os.environ.get("MC_LCMTYPES_PY", os.path.join(ROOT, "build", "lcmtypes", "python"))
sys.path.insert(0, TYPES)
from mc import depth_image_t, joint_command_t, robot_state_t, service_status_t, support_surface_t, \
    surface_map_t  # noqa: E402


def write_log(path, events):
    with open(path, "wb") as f:
        for n, (channel, msg) in enumerate(events):
            data, name = msg.encode(), channel.encode()
            f.write(struct.pack(">IqqII", 0xEDA1DA01, n, 1000 * n, len(name), len(data)) + name + data)


def heartbeat(name="whole_body_ctrl"):
    s = service_status_t()
    s.name = name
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


def image(utime):
    m = depth_image_t()
    m.utime, m.size, m.data = utime, 0, b""
    return ("CAMERA_DEPTH", m)


def surface_map(utime, x=0.5):
    surface = support_surface_t()
    surface.id, surface.centroid, surface.normal, surface.num_points, surface.boundary = 1, [x, 0.0, 0.0], \
        [0.0, 0.0, 1.0], 0, []
    m = surface_map_t()
    m.utime, m.num_surfaces, m.surfaces = utime, 1, [surface]
    return ("SURFACE_MAP", m)


def changed_map(utime):
    return surface_map(utime, x=0.5 + 1e-9)  # a state 1 ms off moves a centroid about this much


class SurfaceMapperReplayCheck(unittest.TestCase):
    """Each map answers an image and reads the state of its utime (the self filter)."""

    def check(self, states, replayed):
        d = tempfile.mkdtemp()
        recorded = [heartbeat("surface_mapper")]
        for u in (10, 20, 30):
            recorded += ([state(u)] if u in states else []) + [image(u), surface_map(u)]
        write_log(os.path.join(d, "rec.lcmlog"), recorded)
        write_log(os.path.join(d, "rep.lcmlog"), replayed)
        p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts/lib/replay_check.py"), TYPES,
                            os.path.join(ROOT, "config/channels.yaml"), "surface_mapper",
                            os.path.join(d, "rec.lcmlog"), os.path.join(d, "rep.lcmlog")],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        return p.returncode, p.stdout

    def test_a_divergence_at_a_map_whose_state_the_recording_lacks_is_inconclusive(self):
        rc, out = self.check({10, 30}, [surface_map(10), changed_map(20), changed_map(30)])
        self.assertEqual(rc, 2, out)
        self.assertIn("SURFACE_MAP at utime 20, whose EST_ROBOT_STATE of that utime the recording lacks", out)
        self.assertIn("1 messages identical up to there", out)

    def test_a_divergence_with_every_state_recorded_is_one(self):
        rc, out = self.check({10, 20, 30}, [surface_map(10), changed_map(20), changed_map(30)])
        self.assertEqual(rc, 1, out)
        self.assertIn("diverged: SURFACE_MAP message 1 (utime 20)", out)

    def test_a_lost_state_before_a_divergence_does_not_excuse_an_earlier_one(self):
        rc, out = self.check({10, 20}, [surface_map(10), changed_map(20), surface_map(30)])
        self.assertEqual(rc, 1, out)
        self.assertIn("diverged: SURFACE_MAP message 1 (utime 20)", out)


if __name__ == "__main__":
    unittest.main()
