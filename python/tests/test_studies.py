"""The design studies of the camboost Python package against the command line.

Run by tests/cli/test_python.sh beside test_camboost.py (same environment:
CAMBOOST_LIB, CAMBOOST_CLI, CAMBOOST_SOURCE). Each study is run on the same
small input by the package and by `camboost ... --json`: the values must be
the CLI's (at the 10 digits JSON holds) and the files it writes the CLI's,
byte for byte. The studies are shrunk copies of examples/ (a 6-design
sweep, an optimisation of a few dozen evaluations, 6 bench points, models
at 2 degrees) so that the whole file runs in a few seconds.
"""

import contextlib
import io
import json
import os
import random
import re
import shutil
import subprocess
import tempfile
import unittest

import camboost
from test_camboost import CLI, SOURCE, same


def cli_json(*args):
    out = subprocess.run([CLI] + list(args), check=True, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE).stdout
    return json.loads(out)


def shrunk(src, dst, replace):
    """A copy of an example study file with some lines replaced (regex, text)."""
    with open(os.path.join(SOURCE, src)) as f:
        text = f.read()
    for pattern, repl in replace:
        text, n = re.subn(pattern, repl, text, flags=re.M)
        assert n == 1, (src, pattern)
    with open(dst, "w") as f:
        f.write(text)
    return dst


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def read(path):
    with open(path, "rb") as f:
        return f.read()


class StudyCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cb_pystudies.")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)


class SweepTest(StudyCase):
    """camboost.sweep: examples/sweep.ini with 6 designs instead of 24 (two
    of them infeasible: their rows carry the reason)."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.study = shrunk("examples/sweep.ini", os.path.join(cls.tmp, "sweep.ini"),
                           [(r"^samples = 24", "samples = 6")])

    def test_sweep_equals_cli(self):
        cli_dir, py_dir = self.path("sweep-cli"), self.path("sweep-py")
        want = cli_json("sweep", "-c", self.study, "-o", cli_dir, "--json", "--quiet",
                        "--no-plots")
        r = camboost.sweep(self.study, threads=1, output_dir=py_dir, plots=False)
        self.assertEqual(same(r.summary, without(want, "files")), [])
        self.assertEqual(set(r.summary), set(want) - {"files"})
        self.assertEqual([os.path.relpath(f, py_dir) for f in r.files],
                         [os.path.relpath(f, cli_dir) for f in want["files"]])
        for name in ("sweep.csv", "effects.csv", "sensitivity.csv"):
            self.assertEqual(read(os.path.join(py_dir, name)), read(os.path.join(cli_dir, name)),
                             name)
        self.assertFalse(os.path.exists(os.path.join(py_dir, "sweep.journal")))
        # the rows: sweep.csv's columns, the CLI's best design
        self.assertEqual(len(r), want["designs"])
        with open(os.path.join(cli_dir, "sweep.csv")) as f:
            self.assertEqual(r.columns, f.readline().strip().split(","))
        self.assertEqual(r.best_index, want["best"]["index"])
        self.assertEqual(same(r.best, want["best"]), [])
        self.assertEqual(same(r.best, want["best_evaluation"]), [])
        self.assertEqual(r.counts.ok + r.counts.no_solution + r.counts.infeasible, len(r))
        for row in r.rows:  # an infeasible design keeps its row and says why
            self.assertEqual(row["reason"] is not None, row["status"] != "ok")
        eta = r.column("efficiency")  # numpy with numpy (nan: no value), else a list (None)
        self.assertEqual(len(eta), len(r))
        for row, v in zip(r.rows, eta):
            if row["efficiency"] is None:
                self.assertTrue(v is None or v != v)
            else:
                self.assertEqual(v, row["efficiency"])
        self.assertIsInstance(eta, list if camboost._np is None else camboost._np.ndarray)
        self.assertEqual(r.keys, ["cam.stroke_mm", "piston.head_diameter_mm",
                                  "piston.foot_diameter_mm", "machine.pistons"])
        self.assertTrue(r.effects and set(r.effects[0]) >= {"key", "metric", "bin", "mean"})
        self.assertEqual(same(r.sensitivity, want["sensitivity"]), [])

    def test_rows_do_not_depend_on_threads(self):
        one = camboost.sweep(self.study, threads=1).rows
        two = camboost.sweep(self.study, threads=2).rows
        self.assertEqual(one, two)

    def test_bad_input_names_the_parameter(self):
        bad = shrunk("examples/sweep.ini", self.path("bad-sweep.ini"),
                     [(r"^cam.stroke_mm = 6:10", "cam.stroke_mm = 6:900")])
        with self.assertRaises(camboost.Error) as cm:
            camboost.sweep(bad)
        e = cm.exception
        self.assertEqual((e.param, e.value, e.max), ("cam.stroke_mm", 900.0, 100.0))
        self.assertIn("bad-sweep.ini:", e.message)
        typo = shrunk("examples/sweep.ini", self.path("typo-sweep.ini"),
                      [(r"^cam.stroke_mm", "cam.strok_mm")])
        with self.assertRaises(camboost.Error) as cm:
            camboost.sweep(typo)
        self.assertIn("did you mean 'stroke_mm'", cm.exception.message)
        with self.assertRaises(camboost.Error) as cm:
            camboost.sweep(self.study, resume=True)
        self.assertEqual(cm.exception.param, "output_dir")


class OptimizeTest(StudyCase):
    """camboost.optimize: examples/optimize.ini with budgets of 12 + 8 per
    lobe choice, no Pareto front, models at 2 degrees."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.study = shrunk("examples/optimize.ini", os.path.join(cls.tmp, "optimize.ini"),
                           [(r"^budget_global = 200", "budget_global = 12"),
                            (r"^budget_local = 100", "budget_local = 8"),
                            (r"^pareto = mass", "pareto = none"),
                            (r"^step_deg = 1", "step_deg = 2")])

    def test_optimize_equals_cli(self):
        want = cli_json("optimize", "-c", self.study, "--json", "--quiet")
        r = camboost.optimize(self.study)
        self.assertEqual(same(r, want), [])
        self.assertEqual(list(r), list(want))
        self.assertTrue(r.found)
        self.assertIsNone(r.best_design)  # no output_dir: no best.ini
        self.assertEqual(len(r.history), r.evaluations)
        self.assertEqual(r.history[r.best_index - 1]["objective"], r.best_value)
        self.assertGreaterEqual(r.best_value, r.reference_value)  # efficiency, maximised
        # the best design as a Design: its free keys are the history's
        best = r.history[r.best_index - 1]
        for key in ("cam.stroke_mm", "machine.lobes", "piston.head_diameter_mm"):
            self.assertEqual(r.design.get(key), best[key], key)
        # ... and evaluated again over the study's duty it gives the best evaluation
        self.assertEqual(same(r.design.evaluate(self.study, step_deg=2), want["best"]), [])

    def test_evaluate_is_the_optimiser_reference(self):
        """Design.evaluate is the evaluation the CLI reports for the base design."""
        want = cli_json("optimize", "-c", self.study, "--json", "--quiet")["reference"]
        e = camboost.Design.reference().evaluate(self.study, step_deg=2)
        self.assertEqual(same(e, want), [])
        self.assertEqual(set(e), set(want))
        # the same duty given as a list
        pts = [dict(p1_bar=p.p1_bar, q1_lpm=p.q1_lpm, weight=p.weight, name=p.name)
               for p in e.duty]
        self.assertEqual(camboost.Design.reference().evaluate(pts, step_deg=2), e)
        self.assertEqual(len(e.points), len(pts))

    def test_files_and_bad_input(self):
        out = self.path("opt-py")
        r = camboost.optimize(self.study, output_dir=out, plots=False)
        self.assertEqual(r.best_design, os.path.join(out, "best.ini"))
        # best.ini is the best design: loaded and evaluated, the same numbers
        self.assertEqual(camboost.Design.load(r.best_design).evaluate(self.study, step_deg=2),
                         r.best)
        self.assertIn(os.path.join(out, "history.csv"), r.files)
        bad = shrunk("examples/optimize.ini", self.path("bad-opt.ini"),
                     [(r"^cam.stroke_mm = 6:10", "cam.stroke_mm = 6:900")])
        with self.assertRaises(camboost.Error) as cm:
            camboost.optimize(bad)
        self.assertEqual(cm.exception.param, "cam.stroke_mm")
        with self.assertRaises(camboost.Error) as cm:
            camboost.Design.reference().evaluate([dict(p1_bar=20000, q1_lpm=20)])
        self.assertEqual((cm.exception.param, cm.exception.value), ("duty.p1_bar", 20000.0))


SCALE = "friction.roller_bushing_scale"


class BenchTest(StudyCase):
    """Design.compare and Design.calibrate on the first 6 points of
    examples/bench_example.csv, and a calibration on data the model made."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.bench = os.path.join(cls.tmp, "bench.csv")
        with open(os.path.join(SOURCE, "examples/bench_example.csv")) as f:
            lines = f.readlines()[:8]  # a comment, the header, 6 points
        with open(cls.bench, "w") as f:
            f.writelines(lines)

    def test_compare_equals_cli(self):
        cli_dir, py_dir = self.path("cmp-cli"), self.path("cmp-py")
        want = cli_json("compare", "--measured", self.bench, "-o", cli_dir, "--json",
                        "--no-plots", "--quiet")
        r = camboost.Design.reference().compare(self.bench, output_dir=py_dir, plots=False)
        self.assertEqual(same(r, without(want, "files")), [])
        self.assertEqual(set(r), set(want) - {"files"})
        self.assertEqual(read(os.path.join(py_dir, "compare.csv")),
                         read(os.path.join(cli_dir, "compare.csv")))
        self.assertEqual(len(r.rows), 6)

    def test_calibrate_equals_cli(self):
        cli_dir, py_dir = self.path("cal-cli"), self.path("cal-py")
        want = cli_json("calibrate", "--measured", self.bench, "--fit", SCALE, "--loo", "linear",
                        "--step", "2", "--no-plots", "-o", cli_dir, "--json")
        r = camboost.Design.reference().calibrate(self.bench, [SCALE], loo="linear", step_deg=2,
                                                  output_dir=py_dir, plots=False)
        self.assertEqual(same(r, without(want, "files", "calibrated_design")), [])
        self.assertEqual(set(r), set(want) - {"files"})
        self.assertEqual(r.estimates[SCALE], (r.fitted[SCALE].value, r.fitted[SCALE].std_error))
        self.assertEqual(r.design.get(SCALE), r.fitted[SCALE].value)
        for name in ("calibrate_params.csv", "calibrate_table1.csv", "calibrated.ini"):
            self.assertEqual(read(os.path.join(py_dir, name)), read(os.path.join(cli_dir, name)),
                             name)

    def test_calibration_recovers_a_planted_coefficient(self):
        """Bench data made by the model with the roller/bushing friction scale
        at 0.7, seeded Gaussian noise of 0.3 % on p2 and Q2 (as
        tests/test_calibrate.c): fitted from the reference's 1.0, the scale
        comes back within 3 standard errors (a 99.7 % interval), and the
        residual scale is the noise's, within a factor 2."""
        planted = camboost.Design.reference().set(SCALE, 0.7)
        rng = random.Random(20261215)
        rows = ["p1_bar,q1_lpm,p2_bar,q2_lpm"]
        for p1 in (100, 200, 300):
            for q1 in (10, 20, 30):
                p = planted.point(p1_bar=p1, q1_lpm=q1, step_deg=2)
                self.assertEqual(p.status, "ok")
                rows.append("%g,%g,%.10g,%.10g" % (p1, q1, p.p2_bar * (1 + 0.003 * rng.gauss(0, 1)),
                                                   p.q2_lpm * (1 + 0.003 * rng.gauss(0, 1))))
        bench = self.path("planted.csv")
        with open(bench, "w") as f:
            f.write("\n".join(rows) + "\n")
        r = camboost.Design.reference().calibrate(bench, [SCALE], loo="none", step_deg=2)
        value, se = r.estimates[SCALE]
        self.assertGreater(se, 0)
        self.assertLessEqual(abs(value - 0.7), 3 * se, (value, se))
        self.assertLess(abs(value - 0.7), 0.3)  # moved from 1.0 most of the way
        self.assertTrue(0.15 <= r.residual_sigma_pct <= 0.6, r.residual_sigma_pct)

    def test_bad_input_names_the_parameter(self):
        d = camboost.Design.reference()
        with self.assertRaises(camboost.Error) as cm:
            d.calibrate(self.bench, [SCALE[:-1]])
        self.assertEqual(cm.exception.param, "calibrate.fit")
        self.assertIn("did you mean 'roller_bushing_scale'", cm.exception.message)
        with self.assertRaises(camboost.Error) as cm:
            d.calibrate(self.bench, [SCALE], loo="sometimes")
        self.assertEqual(cm.exception.param, "calibrate.loo")
        with self.assertRaises(camboost.Error) as cm:
            d.compare(self.path("missing.csv"))
        self.assertIn("missing.csv", cm.exception.message)


class DiffTest(StudyCase):
    """Design.diff: the reference against a 5-piston/6-lobe variant."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.five = os.path.join(cls.tmp, "five.ini")
        with open(cls.five, "w") as f:
            f.write("[machine]\npistons = 5\nlobes = 6\n")

    def test_diff_equals_cli(self):
        want = cli_json("diff", "-", self.five, "--json")
        r = camboost.Design.reference().diff(camboost.Design.load(self.five))
        self.assertEqual(same(r, want), [])
        self.assertEqual(set(r), set(want))
        self.assertEqual(r.cells, [])
        cli_dir, py_dir = self.path("diff-cli"), self.path("diff-py")
        want = cli_json("diff", "-", self.five, "--json", "-o", cli_dir, "--p1", "100:300:5",
                        "--q1", "10:30:4", "--no-plots", "--quiet")
        r = camboost.Design.reference().diff(camboost.Design.load(self.five), output_dir=py_dir,
                                             p1=(100, 300, 5), q1=(10, 30, 4), plots=False)
        self.assertEqual(same(r, want), [])
        self.assertEqual(len(r.cells), 20)
        self.assertEqual(read(os.path.join(py_dir, "diff_map.csv")),
                         read(os.path.join(cli_dir, "diff_map.csv")))

    def test_bad_input(self):
        with self.assertRaises(camboost.Error) as cm:
            camboost.Design.reference().diff(self.five)
        self.assertEqual(cm.exception.param, "other")


class ReadmeStudiesTest(StudyCase):
    def test_readme_studies_example(self):
        """The README's second Python block (the studies) runs, in a scratch
        directory holding examples/ (optimize.ini with small budgets), and
        prints the CLI's numbers."""
        with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
            text = f.read()
        section = re.search(r"(?ms)^## Python\n(.*?)(?=^## )", text).group(1)
        blocks = re.findall(r"(?ms)^```python\n(.*?)^```", section)
        self.assertGreaterEqual(len(blocks), 2, "README.md's Python section: no studies example")
        os.makedirs(self.path("examples"))
        for name in ("sweep.ini", "bench_example.csv"):
            shutil.copy(os.path.join(SOURCE, "examples", name), self.path("examples"))
        shrunk("examples/optimize.ini", self.path("examples/optimize.ini"),
               [(r"^budget_global = 200", "budget_global = 10"),
                (r"^budget_local = 100", "budget_local = 5"),
                (r"^pareto = mass", "pareto = none")])
        here = os.getcwd()
        out = io.StringIO()
        try:
            os.chdir(self.tmp)
            with contextlib.redirect_stdout(out):
                exec(compile(blocks[1], "README.md", "exec"), {})
            want = cli_json("sweep", "-c", "examples/sweep.ini", "-o", "cli-sweep", "--json",
                            "--quiet", "--no-plots")
        finally:
            os.chdir(here)
        printed = out.getvalue()
        self.assertIn("%d of %d designs ok; best #%d: efficiency %.3f"
                      % (want["ok"], want["designs"], want["best"]["index"],
                         want["best_evaluation"]["efficiency"]), printed)
        self.assertTrue(os.path.exists(self.path("best.ini")))
        self.assertTrue(os.path.exists(self.path("out/sweep/sweep.csv")))


if __name__ == "__main__":
    unittest.main()
