# examples/python/spt_knee_torque.py runs and draws its figure (small iteration budget).
import os
import subprocess
import sys


def test_example_script_writes_its_figure(tmp_path):
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "examples", "python", "spt_knee_torque.py")
    out = tmp_path / "fig"
    p = subprocess.run([sys.executable, script, "--knee-torque", "20", "--mass", "68", "--height", "1.7",
                        "--max-iterations", "2", "--output", str(out)], capture_output=True, text=True)
    assert p.returncode in (0, 1), p.stderr  # 1: not converged in 2 iterations, as expected
    assert "peak hand forces" in p.stdout and "figure:" in p.stdout
    png = (out / "hand_forces.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
