import fcntl

import pytest

from rlv_takeoff.config import load_vehicle


@pytest.fixture(scope="session")
def vehicle():
    """The shipped default vehicle."""
    return load_vehicle()


# The layer folders whose tests fly the compiled core; the others (config, files_cli, docs) are
# the shell's, and a test of theirs that flies is marked ``compiled`` where it is written.
COMPILED_FOLDERS = {"core", "verification", "control", "studies", "regression", "envs"}
# a fixture of these scopes is made once for several tests: they stay on one xdist worker
SHARED_SCOPES = {"module", "class"}


def _shares_a_fixture(item: pytest.Item) -> bool:
    """Whether ``item`` uses a fixture made once for several tests of its module (or class)."""
    info = getattr(item, "_fixtureinfo", None)
    defs = info.name2fixturedefs.values() if info is not None else ()
    return any(d and d[-1].scope in SHARED_SCOPES for d in defs)


@pytest.hookimpl(tryfirst=True)  # before -m deselects and before xdist reads the groups
def pytest_collection_modifyitems(config, items):
    """Each test ``compiled`` or ``shell`` (docs/architecture.md, "Tests by layer"). Under
    pytest-xdist (``make test``: ``-n 2 --dist loadgroup``) the tests of a module that share a
    module fixture are one group, run by one worker, so that the fixture (a campaign, a
    reproduce) is made once; and the slow tests are handed out first, so that the last ones
    to finish are short."""
    for item in items:
        if _shares_a_fixture(item):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
        if item.get_closest_marker("compiled") or item.get_closest_marker("shell"):
            continue
        folder = item.path.parent.name
        item.add_marker(pytest.mark.compiled if folder in COMPILED_FOLDERS else pytest.mark.shell)
    if hasattr(config, "workerinput"):  # every worker collects and sorts alike
        items.sort(key=lambda item: item.get_closest_marker("slow") is None)


def compile_the_core() -> None:
    """Everything of the core a test may fly, compiled into the cache or loaded from it: the
    loop's kernels with the controller and the vector environments' (``entry.kernels``,
    ``entry.batch_kernel``), and every built-in law (``entry.builtin_laws`` of parameters
    that name it). Not a user law's binding (``entry.stepper``: a few seconds a process,
    never cached)."""
    import numpy as np

    from rlv_takeoff.core import entry
    from rlv_takeoff.core import layout as lay
    from rlv_takeoff.core.gnc.laws import LATERAL_LAWS, PITCH_LAWS

    entry.batch_kernel()
    p = np.zeros(lay.N_P)
    p[lay.Par.mode] = lay.Mode.CLOSED_LOOP
    for code in PITCH_LAWS:
        p[lay.Par.pitch_ctrl] = code
        entry.builtin_laws(p)
    for code in LATERAL_LAWS:
        p[lay.Par.lat_ctrl] = code
        entry.builtin_laws(p)


@pytest.fixture(scope="session")
def _compiled_core(request, tmp_path_factory):
    """Under pytest-xdist, the compiled core in the cache before a worker's first test that
    flies: the first worker to need it compiles it (``compile_the_core``; about 1.5 min on 2
    cores when the cache is cold) while the others wait on a lock of the session, then load
    it; without the lock each worker would compile the same kernels into the same cache at
    once."""
    if not hasattr(request.config, "workerinput"):
        return  # one process: it compiles what it flies, when it flies it
    with open(tmp_path_factory.getbasetemp().parent / "compiled-core.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file is closed
        compile_the_core()


@pytest.fixture(autouse=True)
def _by_layer(request, monkeypatch):
    """A ``compiled`` test finds the compiled core in the cache (``_compiled_core``); a
    ``shell`` test that calls the compiled loop fails, so that ``-m shell`` stays true."""
    if request.node.get_closest_marker("shell") is None:
        request.getfixturevalue("_compiled_core")
        return
    from rlv_takeoff.core import entry

    def refuse(*args, **kwargs):
        raise AssertionError(
            f"{request.node.nodeid} is marked shell but flew the compiled core: "
            "mark it @pytest.mark.compiled"
        )

    monkeypatch.setattr(entry, "kernels", refuse)
