"""Checks that share no code with the planner or its proof: brute force and the class adversary.

:mod:`feederplan.testing.brute`
    Mason's voting rule integrated in small rotation steps, and the jaws'
    width walk on a fine grid.
:mod:`feederplan.testing.adversary`
    Parts on the boundary of a tolerance class, and a search for one that
    breaks a plan (:func:`check_class`, :func:`check_plan`).
"""

from .adversary import ClassCheck, Member, boundary_members, check_class, check_plan, run_member

__all__ = ["ClassCheck", "Member", "boundary_members", "check_class", "check_plan", "run_member"]
