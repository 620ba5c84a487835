"""Reading and writing files: part files, CAD drawings, reports.

Everything that knows a file format lives here; the layers below
(:mod:`feederplan.geometry`, :mod:`feederplan.mechanics`,
:mod:`feederplan.planning`) work on data. The CAD libraries (ezdxf,
svgelements) and PyYAML are imported only inside the functions that read or
write such a file, so importing this package stays cheap.

Modules
-------
config
    Part files (YAML) into a :class:`~feederplan.geometry.part.Part` and its
    settings (:func:`load_part_file`, :class:`PartFile`).
segments_yaml
    The YAML form of outline segments (a part file's ``outline: path:``).
svg_path
    SVG path data (``outline: svg:``, and the paths of SVG files) into segments.
cad
    Reading CAD files, the entry point (:func:`read_cad`, ``CAD_SUFFIXES``).
dxf
    DXF drawings (ezdxf).
svg
    SVG files (svgelements).
cad_loops
    A drawing's pieces chained into closed loops, sorted into outline and
    holes (:class:`CadOutline`).
cad_checks
    The limits and file checks both CAD readers share.
part_yaml
    The part file of a drawing, for ``feederplan import``.
report
    Text, JSON and YAML reports of parts, push functions and plans.
layout_dxf
    The workshop drawing (DXF) of a conveyor's fences.
plan_file
    Plan files (``solve -o``) read back into a verified plan (:func:`plan_from_dict`).
sweep_report
    Friction-sweep results as a text table, JSON and CSV.

Examples
--------
>>> from feederplan.readwrite import segments_from_yaml
>>> [type(s).__name__ for s in segments_from_yaml(
...     [{"line": [[1, 0], [-1, 0]]}, {"arc": {"center": [0, 0], "radius": 1, "start_deg": 180, "end_deg": 360}}],
...     "part.yaml: outline.path")]
['Line', 'Arc']
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "CAD_SUFFIXES": "cad",
    "read_cad": "cad",
    "CadOutline": "cad_loops",
    "Loop": "cad_loops",
    "PartFile": "config",
    "load_part_file": "config",
    "part_file_from_mapping": "config",
    "read_dxf": "dxf",
    "layout_dxf_text": "layout_dxf",
    "write_layout_dxf": "layout_dxf",
    "part_file_yaml": "part_yaml",
    "plan_from_dict": "plan_file",
    "plan_json": "report",
    "plan_table": "report",
    "plan_yaml": "report",
    "write_atomic": "report",
    "segments_from_yaml": "segments_yaml",
    "read_svg_file": "svg",
    "parse_svg_path": "svg_path",
    "svg_subpaths": "svg_path",
    "sweep_csv": "sweep_report",
    "sweep_json": "sweep_report",
    "sweep_table": "sweep_report",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
