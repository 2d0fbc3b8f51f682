"""The layers of the README are the imports: each module imports only from its own layer or those
below it (imports inside functions counted too), there are no circles between modules, and an
import inside a function is there only for an optional or heavy dependency."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "ftc_ros"
#: The order, ground first (the README's "Layout" and ftc_ros/__init__.py).
LAYERS = ("rules", "wire", "native", "arm", "laws", "params", "run", "results", "bag", "studies", "nodes", "cli",
          "entry")
#: Imports inside a function, each for a reason the README names: matplotlib (figures), rclpy (the
#: nodes' QoS in a bench), Optuna (tuning).
LAZY = {("cli.core_commands", "results.figures"), ("results.report", "results.figures"),
        ("cli.bench_ros", "nodes.common"), ("cli.tune", "studies.tuning")}


def modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        out[".".join(parts)] = path
    return out


def imports(name: str, path: Path) -> list[tuple[str, int, bool]]:
    """(imported module, line, inside a function) for every import of the package in ``path``."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    tree = ast.parse(path.read_text())
    inside = {id(n) for f in ast.walk(tree) if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
              for n in ast.walk(f) if n is not f}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join([*base, *([node.module] if node.module else [])])
            elif node.module and node.module.startswith("ftc_ros"):
                target = node.module.removeprefix("ftc_ros").lstrip(".")
            else:
                continue
            found.append((target, node.lineno, id(node) in inside))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("ftc_ros."):
                    found.append((alias.name.removeprefix("ftc_ros."), node.lineno, id(node) in inside))
    return found


def layer(module: str) -> str:
    return module.split(".")[0] if module else ""


def test_every_module_imports_only_its_layer_or_those_below():
    wrong = []
    for name, path in modules().items():
        if not name:
            continue
        assert layer(name) in LAYERS, f"{name}: a module of no layer (add it to LAYERS and the README)"
        for target, line, _ in imports(name, path):
            if target and LAYERS.index(layer(target)) > LAYERS.index(layer(name)):
                wrong.append(f"ftc_ros/{path.relative_to(PACKAGE)}:{line} imports {target}")
    assert not wrong, "\n".join(wrong)


def test_imports_inside_functions_are_only_for_optional_or_heavy_dependencies():
    lazy = {(name, target) for name, path in modules().items() for target, _, inside in imports(name, path) if inside}
    assert lazy <= LAZY, sorted(lazy - LAZY)


def test_no_circle_between_modules():
    mods = modules()
    graph = {name: {t for t, _, _ in imports(name, path) if t in mods and t != name} for name, path in mods.items()}
    state: dict[str, int] = {}

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                raise AssertionError("an import circle: " + " -> ".join([*trail[trail.index(nxt):], nxt]))
            if nxt not in state:
                visit(nxt, [*trail, nxt])
        state[node] = 2
    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
