"""Interface types by name: their full ``ros2msg`` text (as rosbag2 stores it) and class.

The text of a type is its own .msg file, then, for every type it depends on (depth first, each
once, in sorted order), a newline, a line of 80 '=', a line ``MSG: <name>`` and that type's .msg
text. ``<name>`` is spelled as the field declares it (``std_msgs/Header``), exactly as
rosbag2_cpp's LocalMessageDefinitionSource writes it, so our files match ``ros2 bag record``.

A pip venv has no ament index (AMENT_PREFIX_PATH is unset), but the wheels install each
package's ``share/<pkg>/msg/*.msg`` under the prefix that holds the Python package, so we look
there too. Nothing here imports rclpy.
"""
from __future__ import annotations

import importlib.util
import os
import re
import sys
from functools import lru_cache
from pathlib import Path

DELIMITER = '=' * 80

# The same field-type pattern rosbag2 uses ("foo_msgs/Bar" in "foo_msgs/Bar[] bar").
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_PRIMITIVES = frozenset({
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'})
_TIME = ('builtin_interfaces', 'msg', 'Time')


class MessageDefinitionNotFound(LookupError):
    """No .msg file for a type in any searched prefix."""


def split_type_name(type_name: str) -> tuple[str, str, str]:
    """``pkg/msg/Type`` or ``pkg/Type`` -> (pkg, namespace, Type)."""
    parts = type_name.split('/')
    if len(parts) == 2:
        return parts[0], 'msg', parts[1]
    if len(parts) == 3 and all(parts):
        return parts[0], parts[1], parts[2]
    raise ValueError(f'not a ROS 2 interface type name: {type_name!r}')


def _share_dirs(package: str) -> list[Path]:
    prefixes = [Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    spec = importlib.util.find_spec(package)
    if spec is not None and spec.origin:
        # <prefix>/lib/pythonX.Y/site-packages/<package>/__init__.py
        prefixes.append(Path(spec.origin).resolve().parents[4])
    prefixes.append(Path(sys.prefix))
    return [prefix / 'share' / package for prefix in prefixes]


@lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The text of one type's .msg file."""
    package, namespace, name = split_type_name(type_name)
    searched = [d / namespace / f'{name}.msg' for d in _share_dirs(package)]
    for path in searched:
        if path.is_file():
            return path.read_text()
    raise MessageDefinitionNotFound(
        f'no definition for {type_name}; looked in: ' + ', '.join(str(p) for p in searched))


def dependencies(type_name: str) -> list[str]:
    """Types named by the fields of ``type_name``, as written (sorted, as rosbag2 orders them)."""
    package = split_type_name(type_name)[0]
    found = set()
    for match in _FIELD_TYPE.finditer(msg_text(type_name)):
        field_type = match.group(1)
        if field_type not in _PRIMITIVES:
            found.add(field_type if '/' in field_type else f'{package}/{field_type}')
    return sorted(found)


@lru_cache(maxsize=None)
def full_text(type_name: str) -> str:
    """Schema data for ``type_name`` in the ``ros2msg`` encoding."""
    seen: set[str] = set()

    def append(name: str) -> str:
        text = msg_text(name)
        for dep in dependencies(name):
            if dep not in seen:
                seen.add(dep)
                text += f'\n{DELIMITER}\nMSG: {dep}\n' + append(dep)
        return text

    return append(type_name)


def _first_field_type(type_name: str) -> str | None:
    for line in msg_text(type_name).splitlines():
        words = line.split('#', 1)[0].split(None, 1)
        if len(words) == 2 and '=' not in words[1]:  # 'TYPE NAME=VALUE' is a constant
            return words[0]
    return None


@lru_cache(maxsize=None)
def leads_with_stamp(type_name: str) -> bool:
    """True if the CDR payload of this type starts with a builtin_interfaces/Time.

    That holds for every message whose first field is a ``std_msgs/Header`` (its first field is
    the stamp) and for rosgraph_msgs/Clock; the stamp can then be read from the first 8 payload
    bytes without deserializing.
    """
    if split_type_name(type_name) == _TIME:
        return True
    first = _first_field_type(type_name)
    if first is None or first in _PRIMITIVES or '[' in first or '<' in first:
        return False
    package = split_type_name(type_name)[0]
    return leads_with_stamp(first if '/' in first else f'{package}/{first}')


def message_class(type_name: str) -> type:
    """The generated Python class of an interface type (imports its package, not rclpy)."""
    package, namespace, name = split_type_name(type_name)
    try:
        return getattr(importlib.import_module(f'{package}.{namespace}'), name)
    except (ImportError, AttributeError) as exc:
        raise MessageDefinitionNotFound(f'no Python message class for {type_name}') from exc


def type_name_of(msg_class: type) -> str:
    """The interface type of a generated Python message class: ``message_class``'s inverse."""
    return f'{msg_class.__module__.split(".")[0]}/msg/{msg_class.__name__}'
