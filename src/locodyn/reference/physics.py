"""The physics functions a component kind relies on, found by reading its module's source.

A kind's kernels call physics functions it imports (``from ..traction.magnetisation import
motor_emf``) or names in its docstring (``:mod:`locodyn.traction.circuit```); those functions call
others in turn. :class:`PhysicsIndex` follows these references through the source (the names a
function's body loads, resolved in its module) and collects every function and class defined in
locodyn outside the component layer, with the module it lives in: their docstrings carry the
equations, units and references.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import textwrap
import types
from dataclasses import dataclass, field

from .markdown import ROLE, anchor, code, heading, link, text_block

PACKAGE = "locodyn"
NOT_PHYSICS = ("locodyn.components", "locodyn.reference")


def unwrap(obj):
    """The Python function behind a compiled (numba) dispatcher, or the object itself."""
    return getattr(obj, "py_func", obj)


def is_physics(obj) -> bool:
    """A function or class defined in locodyn below the component layer."""
    obj = unwrap(obj)
    if not (inspect.isfunction(obj) or inspect.isclass(obj)):
        return False
    module = getattr(obj, "__module__", "") or ""
    return module.startswith(PACKAGE + ".") and not module.startswith(NOT_PHYSICS)


def listed_entry(obj) -> bool:
    """Listed in the reference: public, and not an error type."""
    target = unwrap(obj)
    if target.__name__.startswith("_"):
        return False
    return not (inspect.isclass(target) and issubclass(target, BaseException))


def qualified(obj) -> str:
    obj = unwrap(obj)
    return f"{obj.__module__}.{obj.__qualname__}"


def _source_tree(obj) -> ast.AST | None:
    try:
        source = inspect.getsource(obj)
    except (OSError, TypeError):
        return None
    return ast.parse(textwrap.dedent(source))


def _dotted(node) -> list[str] | None:
    """['a', 'b', 'c'] of an attribute chain a.b.c, None for anything else."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        return [node.id] + parts[::-1]
    return None


def referenced_objects(tree: ast.AST, namespace: types.ModuleType) -> list:
    """Objects the code loads by name or attribute chain, resolved in the module's namespace
    (import statements themselves do not count: only what the code uses)."""
    found, seen = [], set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        if not isinstance(node, (ast.Name, ast.Attribute)):
            continue
        parts = _dotted(node)
        if not parts:
            continue
        obj = getattr(namespace, parts[0], None)
        for part in parts[1:]:
            if obj is None:
                break
            if is_physics(obj):
                break  # a function's or class's attribute is not another reference
            obj = getattr(obj, part, None)
        if obj is not None and id(obj) not in seen:
            seen.add(id(obj))
            found.append(obj)
    return found


def resolve_role(target: str, module: str):
    """The module or object a docstring cross-reference (``:mod:`.creep```) names, or None."""
    if target.startswith("."):
        base = module.split(".")
        level = len(target) - len(target.lstrip("."))
        target = ".".join(base[:len(base) - level] + [target.lstrip(".")])
    if not target.startswith(PACKAGE + "."):
        return None
    parts = target.split(".")
    for split in range(len(parts), 1, -1):
        try:
            obj = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for part in parts[split:]:
            obj = getattr(obj, part, None)
            if obj is None:
                return None
        return obj
    return None


def docstring_references(text: str | None, module: str) -> list:
    return [obj for obj in (resolve_role(t, module) for t in ROLE.findall(text or "")) if obj is not None]


@dataclass
class Entry:
    """A physics function or class and the kinds that rely on it."""

    obj: object
    users: set = field(default_factory=set)

    @property
    def name(self) -> str:
        return qualified(self.obj)

    @property
    def module(self) -> str:
        return unwrap(self.obj).__module__


class PhysicsIndex:
    """Every physics function and module reached from the component kinds."""

    def __init__(self):
        self.entries: dict[str, Entry] = {}
        self.modules: dict[str, set] = {}  # module name → kinds that name or use it
        self._expanded: set = set()  # (entry, kind) whose references were followed
        self._lines: dict[str, int] = {}  # entry → first line in its source (read once: slow)

    def _physics_module(self, module: types.ModuleType) -> bool:
        return module.__name__.startswith(PACKAGE + ".") and not module.__name__.startswith(NOT_PHYSICS)

    def _visit(self, obj, user: str, expand: bool = True) -> list[str]:
        """Add obj and, if expand, all its code references; return the names of the entries
        added or used. A docstring's cross-reference is added without expanding it: it is a
        pointer to read, not code the kind runs."""
        if isinstance(obj, types.ModuleType):
            if self._physics_module(obj):
                self.modules.setdefault(obj.__name__, set()).add(user)
                return [obj.__name__]
            return []
        if not is_physics(obj):
            return []
        name = qualified(obj)
        entry = self.entries.setdefault(name, Entry(obj))
        self.modules.setdefault(entry.module, set()).add(user)
        entry.users.add(user)
        if expand and (name, user) not in self._expanded:
            self._expanded.add((name, user))
            target = unwrap(obj)
            namespace = importlib.import_module(target.__module__)
            tree = _source_tree(target)
            for reference in referenced_objects(tree, namespace) if tree is not None else []:
                if unwrap(reference) is not target:
                    self._visit(reference, user)
            for reference in docstring_references(target.__doc__, target.__module__):
                if unwrap(reference) is not target:
                    self._visit(reference, user, expand=False)
        return [name] if listed_entry(obj) else []

    def add_kind_module(self, module: types.ModuleType, kind_name: str, description: str) -> list[str]:
        """Follow a kind's module (its code and its description's cross-references);
        return the names of the physics entries it uses directly."""
        direct = []
        tree = _source_tree(module)
        for reference in referenced_objects(tree, module) if tree is not None else []:
            direct += self._visit(reference, kind_name)
        for reference in docstring_references(description, module.__name__):
            direct += self._visit(reference, kind_name, expand=False)
        return sorted(set(direct))

    def used_by(self, kind_name: str) -> list[str]:
        """The listed entries a kind reaches, directly or not, in module and source order."""
        return [e.name for module in self.ordered_modules() for e in self.entries_of(module)
                if kind_name in e.users]

    def docstring(self, name: str) -> str | None:
        """The docstring of an entry or a module by its dotted name."""
        if name in self.entries:
            return unwrap(self.entries[name].obj).__doc__
        return importlib.import_module(name).__doc__ if name in self.modules else None

    def ordered_modules(self) -> list[str]:
        return sorted(self.modules)

    def entries_of(self, module: str) -> list[Entry]:
        """The module's public entries in the order of its source (private helpers are followed
        for what they call, not listed)."""
        def line(entry):
            if entry.name not in self._lines:
                try:
                    self._lines[entry.name] = inspect.getsourcelines(unwrap(entry.obj))[1]
                except (OSError, TypeError):
                    self._lines[entry.name] = 0
            return self._lines[entry.name]
        listed = [e for e in self.entries.values() if e.module == module and listed_entry(e.obj)]
        return sorted(listed, key=lambda e: (line(e), e.name))


def signature(obj) -> str:
    target = unwrap(obj)
    try:
        text = str(inspect.signature(target))
    except (TypeError, ValueError):
        text = "(…)"
    prefix = "class " if inspect.isclass(target) else ""
    return f"{prefix}{target.__qualname__}{text}"


def _class_members(cls) -> list[tuple[str, object]]:
    """Public methods and properties a class defines itself, in source order."""
    members = []
    for name, value in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(value, property):
            members.append((name, value.fget))
        elif isinstance(value, (staticmethod, classmethod)):
            members.append((name, value.__func__))
        elif inspect.isfunction(value):
            members.append((name, value))
    return members


def render(index: PhysicsIndex) -> str:
    """The physics section: per module its docstring, then each function's signature and docstring."""
    parts = []
    for module in index.ordered_modules():
        imported = importlib.import_module(module)
        users = sorted(index.modules[module])
        parts.append(heading(3, code(module), module))
        parts.append("Used by: " + ", ".join(link(code(u), f"kind {u}") for u in users) + ".\n")
        parts.append(text_block(imported.__doc__))
        for entry in index.entries_of(module):
            target = unwrap(entry.obj)
            compiled = " (compiled)" if target is not entry.obj else ""
            parts.append(heading(4, code(target.__qualname__) + compiled, entry.name))
            parts.append(f"`{signature(entry.obj)}`\n")
            parts.append(text_block(target.__doc__))
            members = [f"- `{name}`: " + " ".join(inspect.cleandoc(member.__doc__).split())
                       for name, member in (_class_members(target) if inspect.isclass(target) else [])
                       if member.__doc__]
            if members:
                parts.append("\n".join(members) + "\n")
    return "\n".join(parts)


def kind_anchor(kind_name: str) -> str:
    return anchor(f"kind {kind_name}")
