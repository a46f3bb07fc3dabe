#!/usr/bin/env python3
"""Reference cases for quadctl's Wilcoxon signed-rank test, computed by scipy.

Writes crates/quadctl/tests/data/wilcoxon.json: for each case the paired differences d and
scipy.stats.wilcoxon(d) with its defaults (zero_method="wilcox", correction=False,
alternative="two-sided", method="auto"): the statistic and the p-value, and which explicit
methods ("exact", "asymptotic", "permutation") give the same p-value as "auto" -- found by
calling scipy with each, not by restating its rule.

    pip install scipy numpy
    python3 tools/wilcoxon_cases.py
"""

import json
import pathlib

import numpy as np
import scipy
from scipy import stats

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/quadctl/tests/data/wilcoxon.json"


def cases():
    rng = np.random.default_rng(20261216)
    out = []

    def add(name, d):
        out.append((name, [float(x) for x in d]))

    # No ties, no zeros: exact up to n = 50.
    add("n5_exact_all_positive", [0.5, 1.25, 2.0, 3.5, 4.75])
    add("n10_exact", rng.normal(0.3, 1.0, 10))
    add("n20_exact", rng.normal(0.2, 1.0, 20))
    add("n25_exact_all_positive", rng.uniform(0.1, 1.0, 25))
    add("n50_exact_boundary", rng.normal(0.1, 1.0, 50))
    add("n51_asymptotic_boundary", rng.normal(0.1, 1.0, 51))
    add("n200_asymptotic", rng.normal(0.05, 1.0, 200))
    add("n2000_asymptotic", rng.standard_t(3, 2000) + 0.05)
    # Ties and zeros at small n: permutation (every sign pattern, n <= 13).
    add("n8_ties_permutation", [1.0, -1.0, 2.0, 2.0, 3.0, -0.5, 0.5, 4.0])
    add("n10_zeros_permutation", [0.0, 1.5, -0.7, 2.2, 0.0, 3.1, 1.1, -0.2, 0.9, 1.8])
    add("n13_ties_and_zeros_permutation", np.round(rng.normal(0.3, 1.0, 13), 0))
    add("n6_one_nonzero", [0.0, 0.0, 0.0, 0.0, 0.0, 2.0])
    # Ties or zeros with 13 < n <= 50: asymptotic with the tie-corrected variance.
    add("n14_one_tie_asymptotic", list(rng.normal(0.2, 1.0, 12)) + [0.75, -0.75])
    add("n30_ties_asymptotic", np.round(rng.normal(0.3, 1.0, 30), 1))
    add("n40_zeros_asymptotic", list(rng.normal(0.3, 1.0, 36)) + [0.0, 0.0, 0.0, 0.0])
    add("n50_ties_and_zeros_asymptotic", np.round(rng.normal(0.2, 0.8, 50), 0))
    # Large n with many ties and zeros.
    add("n500_ties_and_zeros", np.round(rng.normal(0.05, 1.0, 500), 1))
    add("n1000_integers", rng.integers(-5, 6, 1000).astype(float))
    return out


def method_of(d, auto_p):
    candidates = {
        "exact": lambda: stats.wilcoxon(d, method="exact").pvalue,
        "asymptotic": lambda: stats.wilcoxon(d, method="asymptotic").pvalue,
        "permutation": lambda: stats.wilcoxon(d, method=stats.PermutationMethod()).pvalue,
    }
    matches = []
    for name, p in candidates.items():
        try:
            if np.isclose(p(), auto_p, rtol=1e-13, atol=0):
                matches.append(name)
        except ValueError:
            pass
    # Several can agree (without ties a full enumeration is the exact distribution).
    return matches


def main():
    records = []
    for name, d in cases():
        res = stats.wilcoxon(d)
        records.append(
            {
                "name": name,
                "d": d,
                "statistic": float(res.statistic),
                "pvalue": float(res.pvalue),
                "methods": method_of(d, float(res.pvalue)),
            }
        )
    doc = {
        "source": "scipy.stats.wilcoxon(d) defaults, scipy " + scipy.__version__,
        "script": "tools/wilcoxon_cases.py",
        "cases": records,
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(doc, indent=1) + "\n")
    for r in records:
        print(f"{r['name']:34s} n={len(r['d']):5d} W={r['statistic']:12.1f} "
              f"p={r['pvalue']:.6e} {','.join(r['methods'])}")


if __name__ == "__main__":
    main()
