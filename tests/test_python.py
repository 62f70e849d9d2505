#!/usr/bin/python3
"""test_python.py — the Python binding (python/dogbox) against the command
line: each call returns what `dogbox ... --json` prints for the same car,
overrides and arguments (the same keys and the same numbers, as both run the
library's steps), refusals raise dogbox.Error with the status and message,
and the whole design returns its results.json. Run by ctest with DOGBOX_LIB
(the built libdogbox.so) and DOGBOX_BIN (the built dogbox) in the environment.
SPDX-License-Identifier: GPL-3.0-or-later"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import dogbox  # noqa: E402

BIN = os.environ.get("DOGBOX_BIN", "dogbox")


def cli(*args):
    """The JSON the command line prints for args."""
    out = subprocess.run([BIN, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


class Binding(unittest.TestCase):
    def test_analytic_equals_the_command(self):
        py = dogbox.analytic(gears=(3, 5), set={"analytic.objective": "accel_time"})
        sh = cli("ratios", "analytic", "--gears", "3-5", "--json", "--set",
                 "analytic.objective=accel_time")
        self.assertEqual(py, sh)
        self.assertEqual(sorted(py[0]), sorted(["gears", "ratios", "n_start_rpm", "upshift_rpm",
                                                "delta_t_s", "accel_time_s",
                                                "wheel_torque_max_Nm", "u_max_kmh",
                                                "launch_first_gear_ratio",
                                                "steps_at_ratio_crit", "solver", "note"]))
        self.assertEqual([s["gears"] for s in py], [3, 4, 5])

    def test_lap_equals_the_command(self):
        py = dogbox.lap(track="FSG", laps=2, ratios=[12.5, 9.2, 7.13],
                        set={"vehicle.mass_kg": 240})
        sh = cli("lap", "--track", "FSG", "--laps", "2", "--ratios", "12.5,9.2,7.13", "--json",
                 "--set", "vehicle.mass_kg=240")
        self.assertEqual(py, sh)
        self.assertEqual(len(py["lap_times_s"]), 2)
        self.assertEqual(len(py["gear_usage"]), 3)

    def test_gear_pair_and_its_checks_equal_the_command(self):
        for k in (1, 4):
            py = dogbox.gear(pair=k)
            self.assertEqual(py, cli("gear", "--pair", str(k), "--json"))
            self.assertIn(py["checks"]["undercut"]["result"], ("pass", "fail"))

    def test_rating_equals_the_command(self):
        py = dogbox.strength(pair=2, width_mm=20, life_h=40)
        sh = cli("strength", "--pair", "2", "--width-mm", "20", "--life-h", "40", "--json")
        self.assertEqual(py, sh)
        self.assertEqual(len(py["S_F"]), 2)

    def test_car_equals_config(self):
        self.assertEqual(dogbox.car(set={"vehicle.mass_kg": 240}),
                         cli("config", "--set", "vehicle.mass_kg=240"))

    def test_bad_input_raises_with_status_and_message(self):
        with self.assertRaises(dogbox.Error) as c:
            dogbox.analytic(set={"vehicle.mass_kg": -3})
        self.assertEqual(c.exception.status, "bad input")
        self.assertIn("vehicle.mass_kg must be > 0", c.exception.message)
        with self.assertRaises(dogbox.Error) as c:
            dogbox.gear(pair=99)
        self.assertEqual(c.exception.status, "bad input")
        self.assertIn("gears.pairs", c.exception.message)
        with self.assertRaises(dogbox.Error) as c:
            dogbox.lap(track="no-such-track")
        self.assertEqual(c.exception.status, "bad input")
        self.assertIn("unknown track no-such-track", c.exception.message)

    def test_whole_design(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "d")
            res = dogbox.design(out, set={"optimiser.in_design": False, "fea.in_design": False})
            with open(os.path.join(out, "results.json")) as f:
                self.assertEqual(res, json.load(f))
            # the stages in the order they ran, each with its key
            self.assertEqual(res["meta"]["stages"],
                             ["analytic", "gears", "strength", "drum", "lap"])
            for stage in res["meta"]["stages"]:
                self.assertIn(stage, res)
            self.assertEqual(len(res["gears"]), len(res["car"]["gears"]["pairs"]))
            self.assertTrue(os.path.exists(os.path.join(out, "report.md")))
            # a drum the car's arrangement cannot make: refused, nothing written
            bad = os.path.join(tmp, "bad")
            with self.assertRaises(dogbox.Error) as c:
                dogbox.design(bad, set={"optimiser.in_design": "no", "fea.in_design": "no",
                                        "shiftdrum.sliders":
                                            "[{gear: 4, shaft: input, engages: [3, 1]}]"})
            self.assertEqual(c.exception.status, "bad input")
            self.assertIn("no slider engages gear 2", c.exception.message)
            self.assertFalse(os.path.exists(bad))

    def test_version_is_the_commands(self):
        out = subprocess.run([BIN, "--version"], check=True, capture_output=True,
                             text=True).stdout
        self.assertEqual(out.strip(), "dogbox " + dogbox.version())


if __name__ == "__main__":
    unittest.main(verbosity=2)
