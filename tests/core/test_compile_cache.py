"""The compiled core's cache: named by a digest of every file below core/ (a stale kernel must
never run after an edit), and numba's CACHE_DIR left to the rest of the process."""

import shutil
import subprocess
import sys

from rlv_takeoff.core._jit import CORE, core_digest


def test_the_digest_changes_with_any_file_below_core(tmp_path):
    core = tmp_path / "core"
    shutil.copytree(CORE, core, ignore=shutil.ignore_patterns("__pycache__"))
    first = core_digest(core)
    assert first == core_digest(CORE)  # by its path below core/, not where core/ is
    loop = core / "sim" / "loop.py"
    loop.write_text(loop.read_text() + "\n# an edit in a subfolder\n")
    edited = core_digest(core)
    assert edited != first
    (core / "gnc" / "laws").mkdir()
    (core / "gnc" / "laws" / "new.py").write_text("X = 1\n")  # a file in a new subfolder
    added = core_digest(core)
    assert added != edited
    (core / "gnc" / "laws" / "new.py").rename(core / "gnc" / "laws" / "other.py")
    assert core_digest(core) != added  # the same text under another name


def test_importing_the_core_leaves_numbas_cache_dir_to_the_process():
    code = (
        "import numba\n"
        "numba.config.CACHE_DIR = '/elsewhere'\n"
        "from rlv_takeoff.core._jit import CACHE_DIR\n"
        "from rlv_takeoff.core.sim.loop import advance\n"
        "assert numba.config.CACHE_DIR == '/elsewhere', numba.config.CACHE_DIR\n"
        "where = getattr(getattr(advance, '_cache', None), '_cache_path', None)\n"  # numba's own
        "assert where is None or where.startswith(CACHE_DIR), (where, CACHE_DIR)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
