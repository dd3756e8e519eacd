"""Parameters as plain data: dicts, YAML (the same keys as the C++ tools' --config files), a readable
repr and pickling, for PlaneFitParams, GpfParams and the structs inside them."""

from __future__ import annotations

import copyreg

from ._plane_ground import (AreaLayout, GpfParams, MountEstimation, PlaneFitParams, RansacParams,
                            SensorPose, Zone)

_STRUCTS = (PlaneFitParams, GpfParams, RansacParams, SensorPose, AreaLayout, Zone)
_MOUNT_NAMES = {MountEstimation.ESTIMATE: "estimate", MountEstimation.FIXED: "fixed"}


def fields(kind) -> list[str]:
    """The settable fields of a parameter struct, in the order C++ declares them."""
    return [name for name, value in vars(kind).items()
            if isinstance(value, property) and value.fset is not None]


def _plain(value):
    if isinstance(value, float):
        return float(f"{value:.7g}")  # the float32 the field holds, as written in C++
    if isinstance(value, MountEstimation):
        return _MOUNT_NAMES[value]
    if isinstance(value, _STRUCTS):
        return to_dict(value)
    if isinstance(value, list):
        return [_plain(item) for item in value]
    return value


def to_dict(params) -> dict:
    """Every field by name, nested structs as dicts, MountEstimation as "estimate" / "fixed"."""
    return {name: _plain(getattr(params, name)) for name in fields(type(params))}


def _assign(target, data: dict, where: str):
    if not isinstance(data, dict):
        raise ValueError(f"{where}: expected a mapping, got {type(data).__name__}")
    known = fields(type(target))
    for name, value in data.items():
        if name not in known:
            raise ValueError(f"{where}: unknown parameter '{name}'")
        current = getattr(target, name)
        path = f"{where}.{name}"
        if isinstance(current, _STRUCTS):
            _assign(current, value, path)
            setattr(target, name, current)
        elif isinstance(current, MountEstimation):
            names = {text: mode for mode, text in _MOUNT_NAMES.items()}
            if value not in names:
                raise ValueError(f"{path}: expected 'estimate' or 'fixed', got {value!r}")
            setattr(target, name, names[value])
        elif name == "zones":
            zones = []
            for k, zone in enumerate(value or []):
                z = Zone()
                _assign(z, zone, f"{path}[{k}]")
                zones.append(z)
            setattr(target, name, zones)
        else:
            if isinstance(current, bool) and not isinstance(value, bool):
                raise ValueError(f"{path}: expected true or false, got {value!r}")
            try:
                setattr(target, name, type(current)(value) if not isinstance(current, bool) else value)
            except (TypeError, ValueError) as error:
                raise ValueError(f"{path}: {error}") from None


def from_dict(kind, data: dict):
    """A `kind` (PlaneFitParams, GpfParams, ...) from a dict of some or all of its fields (the
    others keep their defaults), validated. Raises ValueError naming a bad or unknown field."""
    params = kind()
    _assign(params, data or {}, kind.__name__)
    if hasattr(params, "validate"):
        params.validate()
    return params


def to_yaml(params) -> str:
    """The parameters as YAML, every field, in the C++ tools' --config format."""
    import yaml

    header = f"# {type(params).__name__}: lengths in metres, angles in degrees, sensor frame (z up)\n"
    return header + yaml.safe_dump(to_dict(params), sort_keys=False, default_flow_style=None)


def from_yaml(text: str, kind=PlaneFitParams):
    """Parameters from YAML text (the C++ tools' --config format; absent fields keep defaults)."""
    import yaml

    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ValueError(f"{kind.__name__}: not YAML: {error}") from None
    return from_dict(kind, data or {})


def _repr(params) -> str:
    defaults = to_dict(type(params)())
    changed = {name: value for name, value in to_dict(params).items() if defaults[name] != value}
    return f"{type(params).__name__}(" + ", ".join(f"{k}={v!r}" for k, v in changed.items()) + ")"


def _rebuild(kind, data):
    params = kind()
    _assign(params, data, kind.__name__)
    return params


def _install():
    def save(self, path: str) -> None:
        with open(path, "w", encoding="utf-8") as file:
            file.write(to_yaml(self))

    def load(cls, path: str):
        with open(path, encoding="utf-8") as file:
            return from_yaml(file.read(), cls)

    for kind in _STRUCTS:
        kind.__repr__ = _repr
        kind.__eq__ = lambda a, b: type(a) is type(b) and to_dict(a) == to_dict(b)
        kind.to_dict = to_dict
        copyreg.pickle(kind, lambda p: (_rebuild, (type(p), to_dict(p))))
    for kind in (PlaneFitParams, GpfParams, RansacParams):
        kind.to_yaml = to_yaml
        kind.save = save
        kind.from_yaml = classmethod(lambda cls, text: from_yaml(text, cls))
        kind.load = classmethod(load)
        kind.from_dict = classmethod(from_dict)


_install()
