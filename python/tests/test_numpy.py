"""The camboost Python package's numpy path: with numpy importable, the
columns of a result (MapResult.column, RippleResult.samples,
SimulateResult.series) are numpy arrays holding the values of the rows.

Run by tests/cli/test_python.sh with an interpreter that has numpy
(CAMBOOST_EXPECT_NUMPY=1: then numpy must be what the package found);
skipped where numpy is absent (the columns are lists there, which
test_camboost.py covers).
"""

import math
import os
import unittest

import camboost

np = camboost._np
EXPECT = os.environ.get("CAMBOOST_EXPECT_NUMPY") == "1"


class NumpyFound(unittest.TestCase):
    @unittest.skipUnless(EXPECT, "not asked to expect numpy")
    def test_package_uses_numpy(self):
        self.assertIsNotNone(np, "numpy is importable here but the package did not take it")


@unittest.skipIf(np is None, "numpy not installed: columns are lists")
class NumpyColumns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.design = camboost.Design.reference()
        # reaches into the inoperable corner (low p1, high Q1; paper fig. 16)
        cls.map = cls.design.map(p1=(60, 300, 5), q1=(5, 80, 4), threads=1)

    def test_map_columns_are_the_rows_over_the_grid(self):
        m = self.map
        for name in ("efficiency", "p2_bar", "q2_lpm", "power_in_w"):
            a = m.column(name)
            self.assertIsInstance(a, np.ndarray)
            self.assertEqual(a.dtype, np.float64)
            self.assertEqual(a.shape, (m.n_q1, m.n_p1))
            # row-major over the grid, p1 varying fastest, as map.csv
            for k, row in enumerate(m.rows):
                self.assertEqual(a[k // m.n_p1, k % m.n_p1], row[name])

    def test_map_grid_axes(self):
        m = self.map
        p1 = m.column("p1_bar")
        q1 = m.column("q1_lpm")
        # p1 along the last axis, Q1 along the first (the points' own inputs,
        # the grid values to round-off of the unit conversion)
        for j in range(m.n_q1):
            self.assertTrue(np.allclose(p1[j], m.p1_bar, rtol=1e-12, atol=0.0))
        for i in range(m.n_p1):
            self.assertTrue(np.allclose(q1[:, i], m.q1_lpm, rtol=1e-12, atol=0.0))

    def test_map_text_columns_and_best(self):
        m = self.map
        region = m.column("region")
        self.assertEqual(region.dtype, object)
        self.assertEqual(region.shape, (m.n_q1, m.n_p1))
        eff = m.column("efficiency")
        self.assertIn("inoperable", set(region.ravel()))
        # paper fig. 13: efficiency 0 where the machine does not run, a
        # fraction of 1 elsewhere; the best point is the most efficient valid one
        self.assertTrue(np.all(eff[region == "inoperable"] == 0.0))
        self.assertTrue(np.all((eff >= 0.0) & (eff < 1.0)))
        self.assertEqual(eff[region == "valid"].max(), m.best.efficiency)
        i = m.best_index
        self.assertEqual(region[i // m.n_p1, i % m.n_p1], "valid")

    def test_map_power_balance_over_the_grid(self):
        # where the machine runs, the power that leaves is less than the power
        # fed in (the losses are positive): a vectorised check of the rows
        m = self.map
        region = m.column("region")
        runs = (region != "inoperable") & (region != "not converged")
        pin = m.column("power_in_w")
        pout = m.column("power_out_w")
        self.assertTrue(np.all(pout[runs] < pin[runs]))

    def test_ripple_samples(self):
        r = self.design.ripple(p1_bar=200, q1_lpm=20)
        t = r.samples["time_ms"]
        q = r.samples["booster_q2_lpm"]
        qi = r.samples["intensifier_q_lpm"]
        for a in (t, q, qi):
            self.assertIsInstance(a, np.ndarray)
            self.assertEqual(a.dtype, np.float64)
            self.assertEqual(a.shape, t.shape)
        self.assertGreater(len(t), 10)
        self.assertTrue(np.all(np.diff(t) > 0.0))
        # the samples span the window; their mean and ripple are the study's
        # figures (sampled finely: within 0.2 %)
        self.assertTrue(math.isclose(t[-1] - t[0], r.window_ms, rel_tol=2e-3))
        self.assertTrue(math.isclose(q.mean(), r.booster_mean_lpm, rel_tol=2e-3))
        ripple = 100.0 * (q.max() - q.min()) / (2.0 * q.mean())
        self.assertTrue(math.isclose(ripple, r.booster_ripple_pct, rel_tol=2e-3))
        # an intensifier delivers nothing while it reverses: its flow drops to 0
        self.assertEqual(qi.min(), 0.0)
        self.assertTrue(math.isclose(qi.mean(), r.intensifier_mean_lpm, rel_tol=2e-3))

    def test_simulate_series(self):
        r = self.design.simulate(q1_lpm=20, p2_bar=550)
        angle = r.series["angle_deg"]
        self.assertIsInstance(angle, np.ndarray)
        for name, a in r.series.items():
            self.assertEqual(a.shape, angle.shape, name)
            self.assertTrue(np.all(np.isfinite(a)), name)
        # one turn of the block, the mean P2 line pressure the one asked for
        self.assertEqual(angle[0], 0.0)
        self.assertTrue(np.all(np.diff(angle) > 0.0))
        self.assertTrue(np.all(np.diff(r.series["time_ms"]) > 0.0))
        self.assertTrue(math.isclose(r.series["p_line2_bar"].mean(), 550.0, rel_tol=0.01))


if __name__ == "__main__":
    unittest.main()
