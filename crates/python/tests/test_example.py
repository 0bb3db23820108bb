"""examples/python/paper.py runs headless and draws Fig. 7's paths and the errors, labelled."""

import subprocess
import sys


def test_the_example_draws_the_paths_and_the_errors(root, tmp_path):
    out = subprocess.run(
        [sys.executable, root / "examples" / "python" / "paper.py", "--out", tmp_path],
        check=True,
        capture_output=True,
        text=True,
    )
    assert "tuned {'g1'" in out.stdout and "intercept: ITSE" in out.stdout
    paths = (tmp_path / "paths.svg").read_text()
    for label in ["target's path (eq. 27)", "theta_TR (the reference)", "theta_LOS", "theta_TVR (interception)", "x (m)", "y (m)"]:
        assert label in paths, label
    errors = (tmp_path / "errors.svg").read_text()
    for label in ["x_e (m)", "y_e (m)", "theta_e (rad)", "t (s)", "Tracking errors"]:
        assert label in errors, label
