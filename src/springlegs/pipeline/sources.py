"""The code a workflow job runs: the project modules its script imports, transitively.

Snakemake reruns a job when one of its inputs changes, but it does not follow the
imports of a ``script:``. The rules therefore list, as input ``code``, the files that
:func:`imported_files` finds: the script, and every module of the given packages that
it imports, directly or through other modules (a package's ``__init__`` included, as
Python runs it). Imports are read from the source (``ast``), not executed, and an
import inside a function counts like one at the top: the job may run it.
A file's imports are read and resolved to files once per version of it (its mtime and
size) in a process: a module created while a process runs is found once a file importing
it changes (a Snakemake process reads its Snakefile once).
"""

from __future__ import annotations

import ast
from collections.abc import Mapping
from pathlib import Path


def module_file(name: str, roots: Mapping[str, Path]) -> Path | None:
    """File of module ``name`` (``pkg.sub.mod``) under ``roots`` (top name -> package
    directory, or a single module's file); None for a module outside them."""
    top, *rest = name.split(".")
    base = roots.get(top)
    if base is None:
        return None
    if base.is_file():
        return base if not rest else None
    p = base.joinpath(*rest)
    if (p / "__init__.py").is_file():
        return p / "__init__.py"
    if p.with_suffix(".py").is_file():
        return p.with_suffix(".py")
    return None


def _module_name(path: Path, roots: Mapping[str, Path]) -> tuple[str, bool]:
    """(dotted name, is a package ``__init__``) of a file under ``roots``."""
    for top, base in roots.items():
        if base.is_file():
            if path == base:
                return top, False
            continue
        try:
            rel = path.relative_to(base)
        except ValueError:
            continue
        parts = [top, *rel.with_suffix("").parts]
        if parts[-1] == "__init__":
            return ".".join(parts[:-1]), True
        return ".".join(parts), False
    return "__main__", False


def _with_parents(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[: i + 1]) for i in range(len(parts))]


def _imported_modules(path: Path, roots: Mapping[str, Path]) -> list[Path]:
    """The files under ``roots`` of the modules that ``path`` may import, parsed and
    resolved once per version of ``path`` in a process (a workflow asks for many rules'
    code, and a Snakemake process reads its Snakefile once)."""
    st = path.stat()
    key = (path, st.st_mtime_ns, st.st_size, tuple(sorted((k, str(v)) for k, v in roots.items())))
    if key not in _RESOLVED:
        found = (module_file(name, roots) for name in _parse_imports(path, roots))
        _RESOLVED[key] = sorted({m for m in found if m is not None})
    return _RESOLVED[key]


#: the imported files per (file, mtime, size, roots)
_RESOLVED: dict = {}


def _statements(body):
    """Every statement of ``body``, nested ones included (an import is a statement: the
    expressions, nine in ten of a module's nodes, need no visit; a third of the time of
    ``ast.walk`` at every Snakemake start)."""
    for node in body:
        yield node
        for field in ("body", "orelse", "finalbody"):
            yield from _statements(getattr(node, field, ()))
        for part in (*getattr(node, "handlers", ()), *getattr(node, "cases", ())):
            yield from _statements(part.body)  # except clauses, match cases


def _parse_imports(path: Path, roots: Mapping[str, Path]) -> set[str]:
    name, is_pkg = _module_name(path, roots)
    package = name.split(".") if is_pkg else name.split(".")[:-1]
    found: set[str] = set()
    for node in _statements(ast.parse(path.read_text(), filename=str(path)).body):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.update(_with_parents(alias.name))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = package[: len(package) - node.level + 1]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            if not base:
                continue
            found.update(_with_parents(base))
            for alias in node.names:  # ``from pkg import submodule``
                found.add(f"{base}.{alias.name}")
    return found


def imported_files(entry: str | Path, roots: Mapping[str, Path]) -> list[str]:
    """``entry`` and every file under ``roots`` it imports, transitively (sorted)."""
    roots = {k: Path(v).resolve() for k, v in roots.items()}
    first = Path(entry).resolve()
    seen: set[Path] = set()
    todo = [first]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        todo.extend(m for m in _imported_modules(f, roots) if m not in seen)
    return sorted(str(p) for p in seen)
