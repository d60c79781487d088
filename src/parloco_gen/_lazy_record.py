"""Result records that decode their fields from one owned copy of a C call's outputs.

A single call from Python should cost little more than its C call (issue 15, item 2: at most
the C call + 3 us). Building a result's numpy arrays and Python objects field by field cost
more than the C call itself for the tracker's estimate, the stance forward displacement and
the leg inverse kinematics. A :class:`LazyRecord` keeps what the call wrote (its own copy:
never a view of a buffer that the next call overwrites) and decodes a field the first time it
is read, then keeps it (``__slots__``: a decoded field is a plain slot read afterwards).

To the user it is the ``NamedTuple`` it replaced: the same fields, read-only (assignment
raises AttributeError), iteration, indexing and ``len`` in field order, ``_fields``,
``_field_defaults``, ``_asdict()``, ``_replace()``, ``_make()``, the constructor with the
fields as arguments, equality as the tuple of fields, a NamedTuple-style repr, and pickle,
copy and deepcopy (which decode every field). It is not a ``tuple`` subclass (a tuple's items
are fixed when it is made, so nothing in it can be decoded later).

A subclass lists ``_fields`` (each one also a slot), optional ``_field_defaults``, and its
private slots holding the raw outputs; for each field that it does not set when it is made,
a method ``_decode_<field>(self)`` returns the value, or ``_decode_<group>`` set through
``_groups`` (field -> group name) sets several fields at once and returns nothing.
:class:`LazyFields` is the decoding alone, for a frozen ``dataclass(slots=True)`` result
(which keeps ``dataclasses.fields``/``asdict``, its repr, equality and pickling: each reads
the fields through ``getattr``, so decodes them).
"""
from __future__ import annotations

from typing import Any, Callable, ClassVar

_set = object.__setattr__
_new = object.__new__


class LazyFields:
    """A field slot not set yet is decoded on first read by ``_decode_<field>`` (or by
    ``_decode_<group>`` for the fields that ``_groups`` maps to a group) and kept."""

    __slots__ = ()
    _groups: ClassVar[dict[str, str]] = {}
    # field -> (decoder, whether it decodes a group), built once per class
    _decoders: ClassVar[dict[str, tuple[Callable, bool]]] = {}

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        decoders = {}
        for attribute in dir(cls):
            if attribute.startswith("_decode_"):
                name = attribute[len("_decode_"):]
                members = [field for field, group in cls._groups.items() if group == name]
                for field in members or [name]:
                    decoders[field] = (getattr(cls, attribute), bool(members))
        cls._decoders = decoders

    def __getattr__(self, name: str):
        # Only reached when normal lookup fails: a field not decoded yet (or no such name).
        try:
            decode, group = type(self)._decoders[name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}") from None
        if group:
            decode(self)
            return object.__getattribute__(self, name)  # (no second __getattr__ if unset)
        value = decode(self)
        _set(self, name, value)
        return value


class Record:
    """The NamedTuple's protocol for a record whose fields are attributes (see the module
    docstring), without the decoding: a subclass that decodes through descriptors of its own
    (no ``__getattr__``, whose presence slows every attribute read) derives from this."""

    __slots__ = ()
    _fields: ClassVar[tuple[str, ...]] = ()
    _field_defaults: ClassVar[dict[str, Any]] = {}

    def __new__(cls, *args, **kwargs):
        """A record from its field values, as the NamedTuple's constructor."""
        if len(args) > len(cls._fields):
            raise TypeError(f"{cls.__name__} takes at most {len(cls._fields)} fields, got {len(args)}")
        values = dict(zip(cls._fields, args))
        for name, value in kwargs.items():
            if name not in cls._fields:
                raise TypeError(f"{cls.__name__} has no field {name!r}")
            if name in values:
                raise TypeError(f"{cls.__name__} got field {name!r} twice")
            values[name] = value
        record = _new(cls)
        for name in cls._fields:
            if name in values:
                _set(record, name, values[name])
            elif name in cls._field_defaults:
                _set(record, name, cls._field_defaults[name])
            else:
                raise TypeError(f"{cls.__name__} is missing field {name!r}")
        return record

    @classmethod
    def _make(cls, iterable):
        return cls(*iterable)

    def __setattr__(self, name: str, value) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable: cannot delete {name!r}")

    # ---- the NamedTuple's protocol -------------------------------------------------------

    def __iter__(self):
        return iter([getattr(self, name) for name in self._fields])

    def __len__(self) -> int:
        return len(self._fields)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self)[index]
        return getattr(self, self._fields[index])

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return tuple(self) == tuple(other)

    def __ne__(self, other):
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    def __hash__(self) -> int:
        return hash(tuple(self))  # raises for array fields, as the NamedTuple's hash does

    def _asdict(self) -> dict:
        return {name: getattr(self, name) for name in self._fields}

    def _replace(self, **changes):
        values = self._asdict()
        values.update(changes)
        return type(self)(**values)

    def __repr__(self) -> str:
        fields = ", ".join(f"{name}={getattr(self, name)!r}" for name in self._fields)
        return f"{type(self).__name__}({fields})"

    def __reduce__(self):
        return (_rebuild, (type(self), tuple(self)))


class LazyRecord(LazyFields, Record):
    """Base of the decode-on-read records that replace NamedTuples (see the module docstring)."""

    __slots__ = ()


def _rebuild(cls, values):
    """Unpickling: a record with every field set (nothing left to decode)."""
    record = _new(cls)
    for name, value in zip(cls._fields, values):
        _set(record, name, value)
    return record
