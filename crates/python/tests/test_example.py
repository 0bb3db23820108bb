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


def test_the_example_replaces_only_its_own_figures(root, tmp_path):
    script = [sys.executable, root / "examples" / "python" / "paper.py", "--out", tmp_path]
    subprocess.run(script, check=True, capture_output=True)
    # Its own figures it replaces; a file of the user's, or a symlink to one, it refuses to.
    subprocess.run(script, check=True, capture_output=True)
    (tmp_path / "errors.svg").write_text("the user's own figure")
    theirs = tmp_path.parent / f"{tmp_path.name}-theirs.svg"
    theirs.write_text("kept")
    (tmp_path / "paths.svg").unlink()
    (tmp_path / "paths.svg").symlink_to(theirs)
    refused = subprocess.run(script, capture_output=True, text=True)
    assert refused.returncode == 1
    assert "paths.svg: not a regular file; nothing was replaced" in refused.stderr
    assert (tmp_path / "errors.svg").read_text() == "the user's own figure"
    assert theirs.read_text() == "kept"
    (tmp_path / "paths.svg").unlink()
    refused = subprocess.run(script, capture_output=True, text=True)
    assert "errors.svg: not written by this script" in refused.stderr
    assert (tmp_path / "errors.svg").read_text() == "the user's own figure"
