"""Cross-check of the gearbox's natural frequencies with ROSS (issue 9, item 6).

Builds the gearvib default gearbox in ROSS (ross-rotordynamics, an independent
finite-element rotordynamics code) and prints its natural frequencies below
``F_MAX`` as JSON with the versions used:

* two shafts of 3 Timoshenko elements each (``ross.ShaftElement``: shear
  effects and rotary inertia, Cowper's shear coefficient, as ours), nodes at
  z = 0, 0.15, 0.30, 0.50 m, steel as the ``[gearbox]`` config (ρ, E, ν);
* the gears as ``ross.GearElement`` (mass on x, y, polar inertia on θz, no
  diametral inertia: our gear nodes carry none), pitch diameter m·Z so that
  ROSS's r·cos α is our base radius R_b;
* motor (input z = 0) and mill drum (output z = 0) as ``ross.DiskElement``
  with their mass and polar inertia, Id = 0;
* four ``ross.BearingElement`` of k_xx = k_yy = 1e8 N/m (the config), no damping;
* ``ross.MultiRotor`` couples the two gear nodes with a constant mesh spring
  ``gear_mesh_stiffness`` = 1.5e8 N/m along the line of action (Stringer 2008
  coupling matrix), line of centres along x (``orientation_angle`` 0, as our
  ``centre_line_angle_deg``).

ROSS's nodes carry six DOF [x, y, z, α, β, θ]; for a spur mesh (helix 0) the
axial z DOF is uncoupled from all others (checked below) and, with no axial
bearing stiffness, is a free axial rigid body, so it is removed before the
eigenanalysis. What remains — x, y, θ and the two bending slopes per node —
is the same set of DOF as gearvib's unreduced ``shaft.model = "timoshenko"``.
The frequencies are the eigenvalues of ROSS's own assembled ``M()`` and
``K(0)`` (speed 0: no gyroscopic term, as gearvib) solved with
``scipy.linalg.eigh``; ``Rotor.run_modal`` is not used because the drive
line's free rotation (a zero eigenvalue) is not what its solver is built for.
The uncoupled shafts (no mesh) are listed too.

    pip install ".[crosscheck]"        # ROSS for this script only, not a test dependency
    python tools/ross_modes.py [OUT]   # default OUT: tests/model/data/ross_modes.json

(ROSS's import prints a REFPROP notice on stdout, so the JSON goes to a file,
written atomically with gearvib's provenance record.)

tests/model/test_ross_modes.py reads that file.
"""

from __future__ import annotations

import json
import math
import platform
import sys
import warnings

#: largest frequency listed [Hz]
F_MAX = 3000.0
#: mesh stiffness of the comparison [N/m] (the paper's k_m)
MESH_STIFFNESS = 1.5e8
#: where the numbers are committed
DEFAULT_OUT = "tests/model/data/ross_modes.json"


def build(mesh_stiffness: float | None = MESH_STIFFNESS):
    """(ROSS rotor or MultiRotor, the gearbox params) of the default gearbox."""
    import ross as rs

    from gearvib.model.params import GearboxParams
    from gearvib.model.shaft_element import shaft_node_positions

    p = GearboxParams()
    sh = p.input_shaft
    steel = rs.Material(name="gearvib_steel", rho=sh.density, E=sh.young_modulus,
                        Poisson=sh.poisson_ratio)
    alpha = math.radians(p.mesh.pressure_angle_deg)

    def rotor(shaft, gear, lumped, tag):
        z = shaft_node_positions(shaft.length, shaft.gear_position, shaft.n_elements)
        elements = [rs.ShaftElement(L=float(z[i + 1] - z[i]), idl=2 * shaft.inner_radius,
                                    odl=2 * shaft.outer_radius, material=steel, n=i,
                                    shear_effects=True, rotary_inertia=True, gyroscopic=True,
                                    shear_method_calc="cowper")
                    for i in range(z.size - 1)]
        g = int(abs(z - shaft.gear_position).argmin())
        gear_el = rs.GearElement(n=g, m=gear.mass, Id=0.0, Ip=gear.inertia, n_teeth=gear.teeth,
                                 pitch_diameter=p.mesh.module * gear.teeth, pr_angle=alpha)
        disk = rs.DiskElement(n=0, m=lumped.mass, Id=0.0, Ip=lumped.inertia)
        bearings = [rs.BearingElement(n=n, kxx=p.bearing.stiffness, kyy=p.bearing.stiffness,
                                      cxx=0.0) for n in (0, z.size - 1)]
        return rs.Rotor(elements, [gear_el, disk], bearings, tag=tag), g

    r_in, g_in = rotor(p.input_shaft, p.input_gear, p.motor, "input")
    r_out, g_out = rotor(p.output_shaft, p.output_gear, p.mill, "output")
    if mesh_stiffness is None:
        return (r_in, r_out), p
    multi = rs.MultiRotor(r_in, r_out, coupled_nodes=(g_in, g_out),
                          gear_mesh_stiffness=float(mesh_stiffness), orientation_angle=0.0)
    return multi, p


def frequencies(rotor) -> tuple[list[float], float]:
    """Natural frequencies [Hz] of a ROSS rotor's M, K(0) without its axial DOF.

    Returns (frequencies, largest |K| entry coupling the axial DOF to the others
    relative to max |K|).
    """
    import numpy as np
    from scipy.linalg import eigh

    M = np.asarray(rotor.M(0.0), dtype=float)
    K = np.asarray(rotor.K(0.0), dtype=float)
    nd = rotor.number_dof
    axial = np.arange(2, M.shape[0], nd)
    keep = np.setdiff1d(np.arange(M.shape[0]), axial)
    coupling = max(np.abs(K[np.ix_(axial, keep)]).max(), np.abs(M[np.ix_(axial, keep)]).max()
                   / max(np.abs(M).max(), 1e-300) * np.abs(K).max()) / np.abs(K).max()
    Mk, Kk = M[np.ix_(keep, keep)], K[np.ix_(keep, keep)]
    w2 = eigh(0.5 * (Kk + Kk.T), 0.5 * (Mk + Mk.T), eigvals_only=True)
    f = np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)
    return [float(x) for x in f], float(coupling)


def main(argv: list[str] | None = None) -> None:
    import numpy as np
    import ross
    import scipy

    from gearvib.io import atomic_path, provenance

    args = sys.argv[1:] if argv is None else argv
    path = args[0] if args else DEFAULT_OUT

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        multi, p = build()
        f_all, coupling = frequencies(multi)
        (r_in, r_out), _ = build(None)
        f_in, _ = frequencies(r_in)
        f_out, _ = frequencies(r_out)
    below = [f for f in f_all if f < F_MAX]
    out = {
        "what": "natural frequencies [Hz] of the gearvib default gearbox built in ROSS: two "
                "shafts of 3 Timoshenko elements, gears, motor, mill, 1e8 N/m bearings, "
                "constant mesh spring along the line of action; axial DOF removed",
        "command": "python tools/ross_modes.py " + path,
        "mesh_stiffness_n_m": MESH_STIFFNESS,
        "f_max_hz": F_MAX,
        "n_dof_without_axial": len(f_all),
        "axial_coupling_relative": coupling,
        "frequencies_hz": below,
        "frequencies_below_10khz_hz": [f for f in f_all if f < 10000.0],
        "uncoupled_input_shaft_hz": [f for f in f_in if f < F_MAX],
        "uncoupled_output_shaft_hz": [f for f in f_out if f < F_MAX],
        "node_positions_m": [float(z) for z in multi.rotors["driving"].nodes_pos],
        "base_radii_m": [p.mesh.module * g.teeth * math.cos(math.radians(20.0)) / 2
                         for g in (p.input_gear, p.output_gear)],
        "warnings": sorted({str(w.message) for w in caught}),
        "versions": {"ross": ross.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__, "python": platform.python_version()},
        "meta": provenance({"gearbox": p, "mesh_stiffness_n_m": MESH_STIFFNESS}),
    }
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(out, indent=2) + "\n")
    print("\n".join(f"{f:10.3f} Hz" for f in below), file=sys.stderr)


if __name__ == "__main__":
    main()
