import pytest

from rlv_takeoff.config import load_vehicle


@pytest.fixture(scope="session")
def vehicle():
    """The shipped default vehicle."""
    return load_vehicle()


# The layer folders whose tests fly the compiled core; the others (config, files_cli, docs) are
# the shell's, and a test of theirs that flies is marked ``compiled`` where it is written.
COMPILED_FOLDERS = {"core", "verification", "control", "studies", "regression", "envs"}


def pytest_collection_modifyitems(items):
    """Each test ``compiled`` or ``shell`` (docs/architecture.md, "Tests by layer")."""
    for item in items:
        if item.get_closest_marker("compiled") or item.get_closest_marker("shell"):
            continue
        folder = item.path.parent.name
        item.add_marker(pytest.mark.compiled if folder in COMPILED_FOLDERS else pytest.mark.shell)


@pytest.fixture(autouse=True)
def _a_shell_test_flies_nothing(request, monkeypatch):
    """A ``shell`` test that calls the compiled loop fails, so that ``-m shell`` stays true."""
    if request.node.get_closest_marker("shell") is None:
        return
    from rlv_takeoff.core import entry

    def refuse(*args, **kwargs):
        raise AssertionError(
            f"{request.node.nodeid} is marked shell but flew the compiled core: "
            "mark it @pytest.mark.compiled"
        )

    monkeypatch.setattr(entry, "kernels", refuse)
