"""How does the centre of gravity's height change how far a tractor can be
tilted sideways before it goes over?

For both tractors of the publication (vehicles/), the centre of gravity is
raised from 0.2 m to 1.2 m (both halves of the articulated one together)
and the lateral static overturn angle is found: the smallest slope, over
every heading, at which the tractor tips about a side edge (closed form of
the support polygon, tipover.static_overturn). The figure goes to a PNG
file (headless: matplotlib's Agg backend).

    python examples/python/design_sweep.py [--out target/design-sweep.png]
"""

import argparse
import copy
import pathlib
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tipover  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
TRACTORS = {
    "conventional": ROOT / "vehicles" / "mazzetto2013-conventional.toml",
    "articulated": ROOT / "vehicles" / "mazzetto2013-articulated.toml",
}
HEIGHTS_M = np.linspace(0.2, 1.2, 26)
HEADINGS_DEG = np.arange(0.0, 360.0, 0.25)


def with_cg_height(fields, height_m):
    """The vehicle's fields with its centre of gravity at `height_m`."""
    d = copy.deepcopy(fields)
    if d["kind"] == "conventional":
        d["cg"]["height_m"] = height_m
    else:
        d["front"]["cg"]["height_m"] = height_m
        d["rear"]["cg"]["height_m"] = height_m
    return d


def lateral_overturn_deg(vehicle):
    """The smallest overturn angle about a left or right edge, degrees."""
    m = tipover.static_overturn(vehicle, HEADINGS_DEG)
    lateral = np.isin(m["edge"], [tipover.EDGE_NAMES.index("left"), tipover.EDGE_NAMES.index("right")])
    return float(m["overturn_deg"][lateral].min())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "target" / "design-sweep.png"))
    out = pathlib.Path(ap.parse_args().out)
    out.parent.mkdir(parents=True, exist_ok=True)

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=120)
    curves = {}
    for name, path in TRACTORS.items():
        fields = tomllib.loads(path.read_text())
        angles = [lateral_overturn_deg(tipover.Vehicle.from_dict(with_cg_height(fields, h))) for h in HEIGHTS_M]
        curves[name] = np.array(angles)
        shipped = tipover.Vehicle.from_file(path)
        h0 = fields["cg"]["height_m"] if name == "conventional" else fields["rear"]["cg"]["height_m"]
        ax.plot(HEIGHTS_M, angles, label=shipped.name)
        ax.plot([h0], [lateral_overturn_deg(shipped)], "o", color=ax.lines[-1].get_color())
        print(f"{shipped.name}: {angles[0]:.1f} deg at {HEIGHTS_M[0]:.2f} m ... {angles[-1]:.1f} deg at {HEIGHTS_M[-1]:.2f} m")
    ax.set_xlabel("height of the centre of gravity (m)")
    ax.set_ylabel("lateral static overturn angle (deg)")
    ax.set_title("Raising the centre of gravity: how far it can tilt sideways")
    ax.grid(True, alpha=0.3)
    ax.legend(title="dot: as shipped")
    fig.tight_layout()
    fig.savefig(out)
    print(f"figure: {out}")

    # The answer: the higher the centre of gravity, the smaller the angle,
    # for both tractors and at every step.
    for name, a in curves.items():
        assert np.all(np.diff(a) < 0), name
    assert out.stat().st_size > 10_000


if __name__ == "__main__":
    main()
