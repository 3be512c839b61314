#!/usr/bin/env python3
"""scripts/lib/bench.py's BENCH parser: every line format the benchmarks print parses, and a
malformed BENCH line is an error that quotes it (never a figure dropped in silence)."""
import glob
import os
import re
import sys
import unittest

ROOT = os.environ.get("MC_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
import bench  # noqa: E402

# printf-style format strings that start with BENCH, in C++ sources and shell scripts
FORMAT = re.compile(r'"(BENCH [^"]*)"')
CONVERSION = re.compile(r"%(?:[-+ #0]*\d*(?:\.\d+)?)(?:zu|ld|lld|[sdfgeu%])")


def instantiate(fmt):
    """The format with sample values: names get a word, numbers 12.5 or 7."""
    def sample(m):
        c = m.group(0)
        if c == "%%":
            return "%"
        if c.endswith("s"):
            return "transition_a"
        if c.endswith(("d", "u", "zu", "ld", "lld")):
            return "7"
        return "12.5"
    # shell scripts print variables: $name or ${name} stands for a number
    text = re.sub(r"\$\{?[A-Za-z_][A-Za-z0-9_]*\}?", "7", fmt.replace("\\n", ""))
    return CONVERSION.sub(sample, text)


def bench_formats():
    found = []
    for path in glob.glob(os.path.join(ROOT, "test", "bench", "*")):
        with open(path) as f:
            for fmt in FORMAT.findall(f.read()):
                found.append((os.path.basename(path), fmt))
    return found


class BenchParser(unittest.TestCase):
    def test_every_format_the_benches_print_parses(self):
        formats = bench_formats()
        self.assertGreater(len(formats), 20, "the benchmark sources were not found")
        for where, fmt in formats:
            line = instantiate(fmt)
            with self.subTest(where=where, fmt=fmt):
                parsed = bench.parse_bench_line(line)
                self.assertIsNotNone(parsed, line)
                name, value, unit = parsed
                self.assertTrue(name)
                self.assertNotIn(" ", unit)

    def test_plain_lines_are_not_figures(self):
        self.assertIsNone(bench.parse_bench_line("seed 3: ok"))
        self.assertIsNone(bench.parse_bench_line(""))

    def test_well_formed_lines(self):
        self.assertEqual(bench.parse_bench_line("BENCH a_b 1.5 ms"), ("a_b", 1.5, "ms"))
        self.assertEqual(bench.parse_bench_line("BENCH push 17.2 N_s\n"), ("push", 17.2, "N_s"))
        self.assertEqual(bench.parse_bench_line("BENCH ok 100 %"), ("ok", 100.0, "%"))

    def test_malformed_bench_lines_are_errors_that_quote_the_line(self):
        for bad in ["BENCH push 17.2 N s", "BENCH name", "BENCH name abc ms", "BENCH name nan ms",
                    "BENCH name inf x", "BENCH bad-name 1 ms", "BENCHx 1 ms", "BENCH  a 1 ms"]:
            with self.subTest(line=bad):
                with self.assertRaises(bench.BenchLineError) as e:
                    bench.parse_bench_line(bad)
                self.assertIn(bad, str(e.exception))

    def test_a_command_printing_a_malformed_line_fails_the_run(self):
        results = []
        with self.assertRaises(bench.BenchLineError):
            bench.lines("echo 'BENCH good 1 ms'; echo 'BENCH broken 2 N s'", results)

    def test_a_failing_command_fails_the_run(self):
        with self.assertRaises(SystemExit):
            bench.lines("echo 'BENCH good 1 ms'; exit 3", [])


if __name__ == "__main__":
    unittest.main(verbosity=2)
