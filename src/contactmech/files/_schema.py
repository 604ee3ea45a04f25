"""The parsing layer's former private name: :mod:`contactmech.schema` under it.

Kept because the file readers of contactmech 0.1 imported it under this name and code written
against them still does; new code imports :mod:`contactmech.schema`.
"""

from contactmech.schema import (
    MIN_MAGNITUDE,
    check_keys,
    check_tiny,
    get_array,
    get_choice,
    get_float,
    get_int,
    get_mapping,
    get_vector,
    read_document,
    read_text,
)

__all__ = [
    "MIN_MAGNITUDE",
    "check_keys",
    "check_tiny",
    "get_array",
    "get_choice",
    "get_float",
    "get_int",
    "get_mapping",
    "get_vector",
    "read_document",
    "read_text",
]
