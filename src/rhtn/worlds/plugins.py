"""A registry by name that third-party packages join through Python entry points.

:data:`rhtn.worlds.registry.WORLDS` and :data:`rhtn.worlds.variants.VARIANTS` are
:class:`Registry` objects: rhtn's own entries first, then every entry point of the
registry's group (``rhtn.worlds``, ``rhtn.variants``) of the installed distributions,
loaded on the first lookup. An entry point names either an entry (a
:class:`~rhtn.worlds.registry.WorldInfo`, a :class:`~rhtn.worlds.variants.Variant`) or a
function of no arguments that returns one::

    [project.entry-points."rhtn.worlds"]
    wildfire = "rhtn_wildfire:WILDFIRE"

This is how pytest, Gymnasium and Flask find their plugins. A plugin that fails to load
raises :class:`~rhtn.errors.PluginError` naming the entry point, its group and its
distribution, so ``rhtn`` prints one line instead of a traceback.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from importlib.metadata import EntryPoint, entry_points
from typing import Generic, Protocol, TypeVar

from rhtn.errors import ConfigError, PluginError


class Named(Protocol):
    """What a registry holds: anything with a ``name``."""

    @property
    def name(self) -> str:
        """The entry's name, its key in the registry."""
        ...


T = TypeVar("T", bound=Named)


def installed_entry_points(group: str) -> tuple[EntryPoint, ...]:
    """The entry points of ``group`` in every installed distribution, sorted by name."""
    return tuple(sorted(entry_points(group=group), key=lambda ep: ep.name))


class Registry(Mapping[str, T], Generic[T]):
    """A read-only mapping name -> entry: built-in entries, then the group's entry points.

    Args:
        what: what an entry is, for messages (``"world"``, ``"agent"``).
        group: the entry-point group (``"rhtn.worlds"``).
        kind: the class every entry is an instance of.
        builtins: rhtn's own entries, in the order listings show them.
        find: where entry points come from (default: the installed distributions); a
            test may pass its own.
    """

    def __init__(
        self,
        what: str,
        group: str,
        kind: type[T],
        builtins: Iterable[T],
        find: Callable[[str], Iterable[EntryPoint]] = installed_entry_points,
    ) -> None:
        self.what = what
        self.group = group
        self.kind = kind
        self._builtins: tuple[T, ...] = tuple(builtins)
        self._find = find
        self._entries: dict[str, T] | None = None

    def _loaded(self) -> dict[str, T]:
        if self._entries is None:
            entries: dict[str, T] = {}
            for entry in self._builtins:
                entries[entry.name] = entry
            for point in self._find(self.group):
                entry = self._load(point)
                if entry.name in entries:
                    raise PluginError(
                        f"{self._where(point)}: the {self.what} name {entry.name!r} is taken "
                        f"already; give the plugin's {self.what} another name"
                    )
                entries[entry.name] = entry
            self._entries = entries
        return self._entries

    def _where(self, point: EntryPoint) -> str:
        dist = getattr(point, "dist", None)
        source = f" of {dist.name}" if dist is not None else ""
        return f"entry point {point.name} = {point.value} (group {self.group}{source})"

    def _load(self, point: EntryPoint) -> T:
        """The entry ``point`` names, checked; PluginError naming the entry point otherwise."""
        try:
            value = point.load()
            entry = value() if callable(value) and not isinstance(value, self.kind) else value
        except Exception as err:  # a plugin's own bug: name it, do not hide it
            raise PluginError(
                f"{self._where(point)} cannot be loaded: {type(err).__name__}: {err}"
            ) from err
        if not isinstance(entry, self.kind):
            raise PluginError(
                f"{self._where(point)} gives {type(entry).__name__}, not a "
                f"{self.kind.__name__}"
            )
        if entry.name != point.name:
            raise PluginError(
                f"{self._where(point)} gives the {self.what} {entry.name!r}; name the entry "
                f"point after it"
            )
        return entry

    def reload(self) -> None:
        """Forget the loaded entry points; the next lookup finds them again."""
        self._entries = None

    def __getitem__(self, name: str) -> T:
        return self._loaded()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._loaded())

    def __len__(self) -> int:
        return len(self._loaded())

    def __repr__(self) -> str:
        return f"Registry({self.group!r}: {', '.join(self._loaded())})"

    def named(self, name: object, hint: str = "choose one of") -> T:
        """The entry called ``name``, or :class:`ConfigError` listing every name."""
        entry = self._loaded().get(name) if isinstance(name, str) else None
        if entry is None:
            raise ConfigError(f"unknown {self.what} {name!r}; {hint} {', '.join(self)}")
        return entry
