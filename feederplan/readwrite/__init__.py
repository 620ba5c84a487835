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

from .cad import CAD_SUFFIXES, read_cad
from .cad_loops import CadOutline, Loop
from .config import PartFile, load_part_file, part_file_from_mapping
from .dxf import read_dxf
from .layout_dxf import layout_dxf_text, write_layout_dxf
from .part_yaml import part_file_yaml
from .plan_file import plan_from_dict
from .report import plan_json, plan_table, plan_yaml, write_atomic
from .segments_yaml import segments_from_yaml
from .svg import read_svg_file
from .svg_path import parse_svg_path, svg_subpaths
from .sweep_report import sweep_csv, sweep_json, sweep_table

__all__ = [
    "CAD_SUFFIXES",
    "CadOutline",
    "Loop",
    "PartFile",
    "load_part_file",
    "parse_svg_path",
    "part_file_from_mapping",
    "part_file_yaml",
    "read_cad",
    "read_dxf",
    "read_svg_file",
    "segments_from_yaml",
    "svg_subpaths",
    "layout_dxf_text",
    "write_layout_dxf",
    "plan_from_dict",
    "plan_json",
    "plan_table",
    "plan_yaml",
    "write_atomic",
    "sweep_csv",
    "sweep_json",
    "sweep_table",
]
