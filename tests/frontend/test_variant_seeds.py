#!/usr/bin/python3
"""reports/report/variant_seeds.py: the paired per-seed change of a variant against a reference."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "reports", "report", "variant_seeds.py")

REF = ["gp-imu room 1.0 3 2 0\n", "ct-imu room 0.8 3 2 0\n",
       "gp-imu room 0.5 3 2 0\n", "ct-imu room 0.4 3 2 0\n"]
VAR = ["gp-imu room 1.1 3 2 0\n", "ct-imu room 0.8 3 2 0\n",
       "gp-imu room 0.45 3 2 0\n", "ct-imu room 0.6 3 2 0\n"]


class VariantSeeds(unittest.TestCase):
    def run_script(self, ref, var):
        with tempfile.TemporaryDirectory() as d:
            paths = []
            for name, rows in (("v_main.rows", ref), ("v_var.rows", var)):
                paths.append(os.path.join(d, name))
                with open(paths[-1], "w") as f:
                    f.writelines(rows)
            return subprocess.run([sys.executable, SCRIPT, *paths], capture_output=True, text=True)

    def test_pairs_each_seed_with_the_reference_seed_in_file_order(self):
        r = self.run_script(REF, VAR)
        self.assertEqual(r.returncode, 0, r.stderr)
        gp = [line for line in r.stdout.splitlines() if line.startswith("| var | room | gp-imu")]
        self.assertEqual(len(gp), 1)
        # mean 0.75 -> 0.775 (+3.3 %), seeds +10 % and -10 % (s.e. 20 / sqrt(2) / sqrt(2)), one better
        self.assertIn("| 0.750 | 0.775 | +3.3 % | -10.0 / +10.0 % | 10.0 % | 1 of 2 |", gp[0])
        self.assertIn("| room | ct-imu | 0.800 / 0.400 | 2.00 |", r.stdout)

    def test_a_variant_with_other_seeds_than_the_reference_is_refused_by_name(self):
        r = self.run_script(REF, VAR[:2])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("has 1 runs, the reference 2", r.stderr)
        self.assertIn("v_var.rows", r.stderr)


if __name__ == "__main__":
    unittest.main()
