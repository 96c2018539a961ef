# The same scenario gives the same bits whatever the process did before and whatever the thread count,
# and the same bits from Python as from the CLI (docs/spt.md, "Reproducibility").
import json
import os
import subprocess

import numpy as np
import pytest

import mcmotion

ITERATIONS = 15  # enough for factorizations, inertia corrections and line searches; far from the optimum


def config(threads):
    cfg = mcmotion.spt.default_config()
    cfg["solver"]["max_iterations"] = ITERATIONS
    cfg["solver"]["threads"] = threads
    return cfg


def solve(threads):
    r = mcmotion.spt.run_scenario(config(threads), "Sc4", samples=3)
    assert r["iterations"] == ITERATIONS, r["status"]
    return r


@pytest.fixture(scope="module")
def first():
    return solve(1)


def test_the_same_bits_with_1_2_and_4_threads_after_other_allocations(first):
    kept = []
    for threads, size in ((2, 1003), (4, 77), (1, 4099)):
        # odd-sized buffers kept alive between the solves: every solve's buffers land at new addresses
        kept.append(np.random.default_rng(size).standard_normal(size))
        kept.append(bytearray(size * 13))
        r = solve(threads)
        assert r["x"].tobytes() == first["x"].tobytes(), f"{threads} threads: x differs"
        assert r["cost"] == first["cost"]
        np.testing.assert_array_equal(r["tau"], first["tau"])


def test_the_cli_gives_the_same_bits(first, tmp_path):
    cli = os.environ.get("MCMOTION_SPT_CLI")
    if not cli:
        pytest.skip("MCMOTION_SPT_CLI is not set (the SPT application is not built)")
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config(2)))
    out = tmp_path / "out"
    done = subprocess.run([cli, "-c", str(path), "-s", "Sc4", "-o", str(out), "-q"], capture_output=True, text=True)
    assert done.returncode == 1, done.stderr  # 1: the scenario was not accepted (its iteration limit), as here
    with open(out / "Sc4_solution.json") as f:
        x = np.array(json.load(f)["x"], dtype=float)  # written with 17 significant digits: exact
    assert x.tobytes() == first["x"].tobytes()
