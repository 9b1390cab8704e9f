"""Reading and writing meta-games: CSV / pandas tables, Gambit ``.nfg``, JSON.

:func:`load_game` and :func:`save_game` pick the format by file suffix.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {
    "SUFFIXES": "egta_core.formats.files",
    "AnyGame": "egta_core.formats.by_suffix",
    "dumps_csv": "egta_core.formats.table",
    "dumps_json": "egta_core.formats.json_file",
    "dumps_nfg": "egta_core.formats.nfg",
    "from_dataframe": "egta_core.formats.table",
    "load_game": "egta_core.formats.by_suffix",
    "loads_csv": "egta_core.formats.table",
    "loads_json": "egta_core.formats.by_suffix",
    "loads_nfg": "egta_core.formats.nfg",
    "loads_rs_csv": "egta_core.formats.rs_table",
    "read_csv": "egta_core.formats.table",
    "read_json": "egta_core.formats.json_file",
    "read_nfg": "egta_core.formats.nfg",
    "save_game": "egta_core.formats.by_suffix",
    "to_dataframe": "egta_core.formats.table",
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
    from egta_core.formats.by_suffix import AnyGame, load_game, loads_json, nfg_comment, save_game
    from egta_core.formats.files import SUFFIXES
    from egta_core.formats.json_file import dumps_json, read_json
    from egta_core.formats.nfg import dumps_nfg, loads_nfg, read_nfg
    from egta_core.formats.rs_table import loads_rs_csv
    from egta_core.formats.table import dumps_csv, from_dataframe, loads_csv, read_csv, to_dataframe
