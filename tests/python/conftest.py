# Shared fixtures of the Python tests: the module, the C++ reference values and the test data paths
# (set by CTest, tests/CMakeLists.txt; run by hand with the same variables, docs/python.md).
import json
import os
import subprocess

import numpy as np
import pytest

import mcmotion


def env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set (run the Python tests through ctest, or set it as tests/CMakeLists.txt does)")
    return value


@pytest.fixture(scope="session")
def data_dir():
    return env_path("MCMOTION_TEST_DATA_DIR")


@pytest.fixture(scope="session")
def spt_dir():
    return env_path("MCMOTION_SPT_DIR")


@pytest.fixture(scope="session")
def human38(data_dir):
    return mcmotion.urdf.load(os.path.join(data_dir, "human38.urdf"))


@pytest.fixture(scope="session")
def reference(data_dir, tmp_path_factory):
    """The values tests/python/reference_values.cpp computes in C++."""
    out = tmp_path_factory.mktemp("reference") / "reference.json"
    subprocess.run([env_path("MCMOTION_REFERENCE"), os.path.join(data_dir, "human38.urdf"), str(out)], check=True)
    return json.loads(out.read_text())


def fixed_state(nv):
    """The state of reference_values.cpp: q_k = 0.3 sin(k + 1), v_k = cos(2k + 1), a_k = 0.5 sin(3k + 2)."""
    k = np.arange(nv, dtype=float)
    return 0.3 * np.sin(k + 1), np.cos(2 * k + 1), 0.5 * np.sin(3 * k + 2)


def assert_close(actual, expected, rtol=1e-12, atol=1e-12):
    np.testing.assert_allclose(np.asarray(actual), np.asarray(expected), rtol=rtol, atol=atol)
