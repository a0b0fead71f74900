#!/usr/bin/env python3
"""reports/frontend/callgrind_table.py: function names without arguments, binary and lambdas,
and a file that is not a callgrind output refused by name."""
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "reports", "frontend", "callgrind_table.py")
spec = importlib.util.spec_from_file_location("callgrind_table", SCRIPT)
table = importlib.util.module_from_spec(spec)
spec.loader.exec_module(table)


class CallgrindTable(unittest.TestCase):
    def test_names_drop_arguments_binary_lambdas_and_the_namespace(self):
        self.assertEqual(table.short_name(
            "???:gpeio::frontend::alignToFrame(gpeio::frontend::FrameAlignTemplate const&, "
            "Eigen::Matrix<double, 2, 1, 0, 2, 1> const&)::{lambda(Eigen::Matrix<double, 2, 1, 0, "
            "2, 1> const&)#1}::operator()(Eigen::Matrix<double, 2, 1, 0, 2, 1> const&) const [bin]"),
            "alignToFrame")
        self.assertEqual(table.short_name(
            "???:gpeio::frontend::detail::TrackerWorker::buildPatch(gpeio::frontend::detail::"
            "TrackedFeature const&, int, long*, long*, long*) [bin]"), "TrackerWorker::buildPatch")
        self.assertEqual(table.short_name(
            "./string/../sysdeps/x86_64/multiarch/memset-vec-unaligned-erms.S:"
            "__memset_avx2_unaligned_erms [libc.so.6]"), "__memset_avx2_unaligned_erms")

    def test_a_file_that_is_not_a_callgrind_output_is_refused_naming_it(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "not_callgrind.out")
            with open(bad, "w") as f:
                f.write("hello\n")
            r = subprocess.run([sys.executable, SCRIPT, bad, bad], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("not_callgrind.out", r.stderr)
            self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main()
