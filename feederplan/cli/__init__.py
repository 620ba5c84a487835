"""The command line, one module per command (or per family of alike commands).

Each module parses its arguments, calls the library and prints or writes
the result; there is no computation here.

Modules
-------
main
    ``feederplan``: the parser, the dispatch and the exit codes (0 done, 1 no
    plan, 2 bad input).
common
    What the commands share: --mu, output checks, loading a part, saving figures.
pictures
    ``show``, ``psd``, ``vote``, ``radius``, ``diameter``, ``epsd``: one picture of a part each.
tables
    ``critical`` and ``stable``: the critical friction values, one push's funnels.
solve
    ``solve``: the shortest proved plan.
import_cad
    ``import``: the part file of a DXF or SVG drawing.
simulate
    ``simulate``: a plan run in MuJoCo.
sweep
    ``sweep``: plans across a friction grid, and a recommended fence friction.
"""
