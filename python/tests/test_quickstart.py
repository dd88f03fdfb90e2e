"""examples/quickstart.py runs and writes its figure."""

import os
import subprocess
import sys

from conftest import REPO


def test_quickstart(tmp_path, data_dir):
    out = tmp_path / "quick.png"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    r = subprocess.run([sys.executable, str(REPO / "examples" / "quickstart.py"), str(out)], cwd=REPO, env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "first MDS component" in r.stdout
