"""Cross-check of the potential-energy mesh stiffness with ROSS (issue 9, item 1).

Builds the paper's pair (m = 2 mm, 20°, 66 / 59 teeth, h_a* = 1, c* = 0.25)
with our default face width and bore in ROSS (ross-rotordynamics,
``GearElementTVMS`` + ``Mesh``: potential energy with the fillet-transition
curve of the rack cutter and Sainsot's foundation) and writes min / max /
mean of one mesh period and the contact ratio as JSON with the versions used:

    pip install ross-rotordynamics      # for this script only, not a test dependency
    python tools/ross_tvms.py > tests/model/data/ross_tvms.json

tests/model/test_ross_crosscheck.py reads that file.
"""

from __future__ import annotations

import json
import math
import platform
import sys
import warnings


def main() -> None:
    import numpy as np
    import ross
    from ross.gear_element import GearElementTVMS, Mesh
    from ross.materials import Material

    from gearvib.model.params import MeshParams

    mp = MeshParams()
    steel = Material(name="gearvib_steel", rho=7800.0, E=mp.young_modulus,
                     Poisson=mp.poisson_ratio)
    kw = dict(material=steel, width=mp.face_width, bore_diameter=mp.bore_diameter,
              module=mp.module, pr_angle=math.radians(mp.pressure_angle_deg),
              addendum_coeff=mp.addendum_coefficient,
              tip_clearance_coeff=mp.dedendum_coefficient - mp.addendum_coefficient)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        g1 = GearElementTVMS(n=0, n_teeth=66, **kw)
        g2 = GearElementTVMS(n=1, n_teeth=59, **kw)
        mesh = Mesh(g1, g2)
        theta, k = mesh.get_stiffness_for_mesh_period(n_mesh_period=1, n_points=2001)
    k = np.asarray(k, dtype=float)
    out = {
        "what": "ROSS GearElementTVMS/Mesh TVMS of the gearvib default pair, one mesh period",
        "module_m": mp.module, "pressure_angle_deg": mp.pressure_angle_deg,
        "teeth": [66, 59], "face_width_m": mp.face_width, "bore_diameter_m": mp.bore_diameter,
        "young_modulus_pa": mp.young_modulus, "poisson_ratio": mp.poisson_ratio,
        "addendum_coefficient": mp.addendum_coefficient,
        "dedendum_coefficient": mp.dedendum_coefficient,
        "n_points": int(k.size),
        "k_min_n_m": float(k.min()), "k_max_n_m": float(k.max()),
        "k_mean_n_m": float(np.trapezoid(k, theta) / (theta[-1] - theta[0])),
        "contact_ratio": float(mesh.contact_ratio),
        "hertzian_stiffness_n_m": float(mesh.hertzian_stiffness),
        "warnings": sorted({str(w.message) for w in caught}),
        "versions": {"ross": ross.__version__, "numpy": np.__version__,
                     "python": platform.python_version()},
    }
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
