"""The floors of the package (docs/architecture.md): each package imports only from the floors
below it (or from itself), and no module imports itself back through others. Every import
counts: at the top of a file, inside a function, under TYPE_CHECKING."""

import ast
from pathlib import Path

SRC = Path(__file__).parents[2] / "src" / "rlv_takeoff"
# lowest first; a module is on the floor of the longest prefix listed. The top-level
# __init__ (the lazy public API) may name anything; the console script sits on the CLI.
FLOORS = {
    "core.layout": 0,
    "core._jit": 0,
    "core.plant": 1,
    "core.gnc": 2,
    "core.sim": 3,
    "core.entry": 4,
    "core": 4,
    "config": 5,
    "scenarios": 5,
    "design": 6,
    "simulation": 7,
    "laws": 7,  # the users' names for their own control laws (docs/open-loop.md)
    "envs": 8,  # the Gymnasium environments, the one package that imports gymnasium
    "analysis": 9,
    "files": 10,
    "studies": 11,
    "views": 12,
    "cli": 13,
    "_entry": 14,
}


def floor(module: str) -> tuple[str, int]:
    """(the unit of ``module``, e.g. "core.gnc" or "studies", and its floor)."""
    parts = module.split(".")[1:]
    for n in range(len(parts), 0, -1):
        unit = ".".join(parts[:n])
        if unit in FLOORS:
            return unit, FLOORS[unit]
    raise AssertionError(f"{module}: on no floor; add its package to FLOORS")


def imports(tree: ast.AST, module: str, is_package: bool) -> set[tuple[str, str]]:
    """(module, name) of each name ``tree`` imports from the package (relative imports
    resolved; name "" for ``import module``)."""
    here = module.split(".") if is_package else module.split(".")[:-1]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {(a.name, "") for a in node.names if a.name.startswith("rlv_takeoff")}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join([*here[: len(here) - node.level + 1], *filter(None, [base])])
            if base.startswith("rlv_takeoff"):
                found |= {(base, a.name) for a in node.names}
    return found


def graph(src: Path) -> dict[str, set[str]]:
    """Each module of the package under ``src`` -> the package's modules it imports (a name
    that is a module is that module, any other name its module)."""
    modules = {}
    for path in sorted(src.rglob("*.py")):
        parts = path.relative_to(src.parent).with_suffix("").parts
        package = parts[-1] == "__init__"
        modules[".".join(parts[:-1] if package else parts)] = (path, package)
    edges = {}
    for name, (path, package) in modules.items():
        found = imports(ast.parse(path.read_text()), name, package)
        # the version is the one name of the public API the package reads of itself
        found -= {("rlv_takeoff", "__version__")}
        targets = {f"{m}.{n}" if f"{m}.{n}" in modules else m for m, n in found}
        edges[name] = {m for m in targets if m in modules and m != name}
    return edges


def upward(edges: dict[str, set[str]]) -> list[str]:
    """The imports from a lower floor to a higher one."""
    bad = []
    for module, targets in edges.items():
        if module == "rlv_takeoff":
            continue
        unit, mine = floor(module)
        for target in sorted(targets):
            if target == "rlv_takeoff":
                bad.append(f"{module} -> {target} (the public API is for users)")
                continue
            other, theirs = floor(target)
            if theirs > mine and not other.startswith(unit):
                bad.append(f"{module} (floor {mine}) -> {target} (floor {theirs})")
    return bad


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Import circles among modules (depth-first search; each found once by its back edge)."""
    done: set[str] = set()
    found = []

    def visit(module: str, path: list[str]) -> None:
        for target in sorted(edges.get(module, ())):
            if target in path:
                found.append([*path[path.index(target) :], target])
            elif target not in done:
                visit(target, [*path, target])
        done.add(module)

    for module in sorted(edges):
        if module not in done and module != "rlv_takeoff":
            visit(module, [module])
    return found


def test_every_import_goes_down_the_floors():
    bad = upward(graph(SRC))
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_no_import_circle():
    found = circles({m: t - {"rlv_takeoff"} for m, t in graph(SRC).items()})
    assert not found, "import circles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_an_upward_import_and_a_circle_are_found(tmp_path):
    src = tmp_path / "rlv_takeoff"
    for package in ("", "core", "config", "studies", "views"):
        (src / package).mkdir(exist_ok=True)
        (src / package / "__init__.py").write_text('"""A package."""\n')
    (src / "core" / "layout.py").write_text("X = 1\n")
    (src / "config" / "models.py").write_text(
        "from rlv_takeoff.core import layout\n"
        "def lazy():\n    from rlv_takeoff.views import page\n"  # up, inside a function
    )
    (src / "views" / "page.py").write_text("from rlv_takeoff.studies.study import run\n")
    (src / "studies" / "study.py").write_text("from ..views.page import draw\n")  # relative
    edges = graph(src)
    assert upward(edges) == [
        "rlv_takeoff.config.models (floor 5) -> rlv_takeoff.views.page (floor 12)",
        "rlv_takeoff.studies.study (floor 11) -> rlv_takeoff.views.page (floor 12)",
    ]
    assert circles(edges) == [
        ["rlv_takeoff.views.page", "rlv_takeoff.studies.study", "rlv_takeoff.views.page"]
    ]


def test_the_top_level_holds_the_packages_and_at_most_three_modules():
    modules = sorted(p.name for p in SRC.glob("*.py"))
    assert len(modules) <= 3, modules
    assert {p.name for p in SRC.iterdir() if p.is_dir() and (p / "__init__.py").exists()} == {
        unit.split(".")[0] for unit in FLOORS if not unit.startswith("_")
    }


def test_no_source_file_has_more_than_600_lines():
    long = {
        str(p.relative_to(SRC)): n
        for p in SRC.rglob("*.py")
        if (n := len(p.read_text().splitlines())) > 600
    }
    assert not long, f"a file this long has two jobs: {long}"
