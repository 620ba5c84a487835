"""Quickstart: from a part file to a verified plan, with pictures.

    python examples/quickstart.py [part.yaml] [--out DIR]

Loads a part, prints its critical friction values and the stable orientations
of a normal push, solves it for free pushes and for conveyor fences, and (with
--out) draws the part, its PSD, the plan trace and the fence layout.
"""

import argparse
import os

import numpy as np

import feederplan as fp

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("part", nargs="?", default=os.path.join(HERE, "..", "configs", "parts", "l-bracket.yaml"))
    ap.add_argument("--out", help="directory for pictures")
    args = ap.parse_args(argv)

    pf = fp.load_part_file(args.part)
    part, friction = pf.part, pf.friction
    vote = fp.vote_curve(part)
    print(f"{part.name}: centre of mass {part.com.round(3).tolist()}, hull centroid "
          f"{part.hull_centroid.round(3).tolist()}, {part.symmetry}-fold symmetric")
    print("critical mu:", ", ".join(f"{m:.4g}" for m in fp.critical_mu(vote)) or "none")

    normal = fp.push_function(vote, np.pi / 2)
    for s in normal.orientations:
        lo, hi = np.degrees(s.funnel)
        print(f"  normal push: rests at {np.degrees(s.phi):7.2f} deg, funnel [{lo:7.2f}, {hi:7.2f}]")

    plans = {}
    for model in ("push", "conveyor"):
        plan = fp.solve(part, friction, pf.feeder.with_model(model))
        plans[model] = plan
        steps = [(round(st.to_dict().get("alpha_deg", 0), 2), round(st.to_dict()["delta_deg"], 2))
                 if model == "push" else (st.side, round(float(np.degrees(st.beta)), 2)) for st in plan.steps]
        print(f"{model}: {plan.length} steps {steps}, margin "
              f"{np.degrees(plan.margin):.2f} deg, verified {plan.verification.success_fraction:.0%} "
              f"of {plan.verification.trials} trials")

    if args.out:
        from feederplan import drawing

        os.makedirs(args.out, exist_ok=True)
        psd = fp.push_stability_diagram(vote, friction.mu_lo)
        figures = {
            "part.png": drawing.plot_part(part).figure,
            "psd.png": drawing.plot_psd(psd, vote).figure,
            "plan.png": drawing.plot_plan(plans["push"]),
            "fences.png": drawing.plot_layout(plans["conveyor"]).figure,
        }
        for name, fig in figures.items():
            drawing.save_figure(fig, os.path.join(args.out, name))
        print("pictures written to", args.out)


if __name__ == "__main__":
    main()
