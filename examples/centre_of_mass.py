"""Why the true centre of mass matters: a thin L planned both ways.

    python examples/centre_of_mass.py

A planner that uses the convex hull's centroid instead of the part's centre
of mass (a known pitfall) gets different funnels for concave parts. This
script plans the thin L (arms 10 x 1) with the hull centroid, then checks
that plan on the real part (true centre of mass): it does not orient it.
The plan made with the true centre of mass does.
"""

import numpy as np

import feederplan as fp

L = [[0, 0], [10, 0], [10, 1], [1, 1], [1, 10], [0, 10]]


def main():
    real = fp.make_part(L)                                  # centre of mass: area centroid
    wrong = fp.make_part(L, com=real.hull_centroid)         # the competitor's mistake
    print(f"centre of mass {real.com.round(3).tolist()} vs hull centroid {real.hull_centroid.round(3).tolist()}")
    friction = fp.Friction(0.3)
    for label, model_part in (("true centre of mass", real), ("hull centroid", wrong)):
        plan = fp.solve(model_part, friction, n_starts=2000)
        # check the plan on the real part, with its real mechanics
        check = fp.verify_plan(fp.vote_curve(real), real.period, plan.model, plan.steps, plan.final,
                               friction, n_starts=10_000)
        print(f"plan made with the {label}: {plan.length} pushes; on the real part "
              f"{check.success_fraction:.1%} of 10,000 starts end at {np.degrees(plan.final):.1f} deg")


if __name__ == "__main__":
    main()
