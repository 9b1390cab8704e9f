"""Reading and writing meta-games: CSV / pandas tables, Gambit ``.nfg``, JSON.

:func:`load_game` and :func:`save_game` pick the format by file suffix.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "SUFFIXES": "egta_core.formats.files",
    "AnyGame": "egta_core.formats.by_suffix",
    "dumps_csv": "egta_core.formats.by_suffix",
    "dumps_json": "egta_core.formats.by_suffix",
    "dumps_nfg": "egta_core.formats.by_suffix",
    "from_dataframe": "egta_core.formats.by_suffix",
    "load_game": "egta_core.formats.by_suffix",
    "loads_csv": "egta_core.formats.by_suffix",
    "loads_json": "egta_core.formats.by_suffix",
    "loads_nfg": "egta_core.formats.by_suffix",
    "loads_rs_csv": "egta_core.formats.by_suffix",
    "read_csv": "egta_core.formats.by_suffix",
    "read_json": "egta_core.formats.by_suffix",
    "read_nfg": "egta_core.formats.by_suffix",
    "save_game": "egta_core.formats.by_suffix",
    "to_dataframe": "egta_core.formats.by_suffix",
    "nfg_comment": "egta_core.formats.by_suffix",
}
__all__ = [
    "SUFFIXES",
    "AnyGame",
    "dumps_csv",
    "dumps_json",
    "dumps_nfg",
    "from_dataframe",
    "load_game",
    "loads_csv",
    "loads_json",
    "loads_nfg",
    "loads_rs_csv",
    "nfg_comment",
    "read_csv",
    "read_json",
    "read_nfg",
    "save_game",
    "to_dataframe",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.formats.by_suffix import (
        AnyGame,
        dumps_csv,
        dumps_json,
        dumps_nfg,
        from_dataframe,
        load_game,
        loads_csv,
        loads_json,
        loads_nfg,
        loads_rs_csv,
        nfg_comment,
        read_csv,
        read_json,
        read_nfg,
        save_game,
        to_dataframe,
    )
    from egta_core.formats.files import SUFFIXES
