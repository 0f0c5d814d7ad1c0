"""The assembled 24-DOF model: symmetry, definiteness, rigid-body mode, numbering."""

import numpy as np
import pytest

from gearvib.model.assembly import assemble
from gearvib.model.modes import natural_frequencies
from gearvib.model.params import GearboxParams, MeshParams, ShaftParams
from gearvib.model.shaft_element import section_properties


@pytest.fixture(scope="module")
def model():
    return assemble(GearboxParams())


def test_sizes_and_numbering(model):
    # 24 observable DOF (x, y, θz of 8 nodes) first, then the 16 bending slopes
    # of the unreduced Timoshenko shafts (issue 9 item 6)
    assert model.n_observed == 24 and model.n_nodes == 8
    assert model.n_dof == 40 and model.n_internal == 16
    assert len(model.dof_labels) == 24 and model.internal_labels[0] == "node1_phi_x"
    assert not any(lab.endswith(("_x", "_y", "_theta")) and "phi" not in lab
                   for lab in model.internal_labels)
    assert (model.pinion_node, model.wheel_node) == (4, 5)  # the mesh couples nodes 4 and 5
    assert model.motor_node == 1 and model.mill_node == 8
    np.testing.assert_allclose(model.node_z, [0, 0.15, 0.5, 0.3, 0.3, 0.5, 0.15, 0])
    assert model.bearing_nodes == (1, 3, 6, 8)
    # Eqs. 19-20 (1-based DOF): C_M on 3, F_BMx, F_BMy on 22, 23, C_R on 24
    assert model.dof(1, "theta") == 2
    assert (model.dof(8, "x"), model.dof(8, "y"), model.dof(8, "theta")) == (21, 22, 23)
    assert model.dof_labels[10] == "node4_y"


def test_symmetric_and_definite(model):
    for A in (model.mass, model.stiffness, model.damping):
        np.testing.assert_allclose(A, A.T, atol=0)
    assert np.linalg.eigvalsh(model.mass).min() > 0
    ev = np.linalg.eigvalsh(model.stiffness)
    # exactly one rigid-body mode: the two shafts turning together through the mesh
    assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 1
    assert ev.min() > -1e-9 * ev.max()


def test_rigid_mode_is_gear_ratio_rotation(model):
    phi = model.rigid_mode
    th_in = phi[model.dof(1, "theta")]
    th_out = phi[model.dof(8, "theta")]
    assert th_out / th_in == pytest.approx(-model.base_radius_in / model.base_radius_out)
    scale = np.abs(model.stiffness).max() * np.abs(phi).max()
    np.testing.assert_allclose(model.stiffness @ phi, 0, atol=1e-10 * scale)
    assert phi @ model.mass @ phi == pytest.approx(1.0)


def test_total_mass_and_inertia_conserved(model):
    p = GearboxParams()
    sec = section_properties(ShaftParams())
    shafts = 2 * sec.density * sec.area * 0.5
    lumped = p.motor.mass + p.mill.mass + p.input_gear.mass + p.output_gear.mass
    e = np.zeros(model.n_dof)  # a rigid x translation: slopes stay 0
    e[0:24:3] = 1.0
    assert e @ model.mass @ e == pytest.approx(shafts + lumped, rel=1e-12)
    # polar inertia of the input line: shaft ρ J L + motor + pinion
    e = np.zeros(model.n_dof)
    e[[model.dof(n, "theta") for n in (1, 2, 3, 4)]] = 1.0
    j = sec.density * sec.polar_moment * 0.5 + p.motor.inertia + p.input_gear.inertia
    assert e @ model.mass @ e == pytest.approx(j, rel=1e-12)


def test_without_mesh_two_rigid_rotations():
    m = assemble(GearboxParams(mesh=MeshParams(stiffness_model="square", mean_stiffness=1e-3)))
    f = natural_frequencies(model=m).frequencies
    assert np.sum(f < 1.0) == 2  # each shaft spins freely


def test_modes_describe_rigid_and_mesh_mode():
    r = natural_frequencies()
    assert r.frequencies[0] < 1e-3 and "rigid" in r.descriptions[0]
    assert np.all(r.frequencies[1:] > 10.0)
    assert any("mesh" in d for d in r.descriptions)
    d = r.to_dict(5)
    assert len(d["modes"]) == 5 and d["modes"][1]["frequency_hz"] > 0


def test_paper_appendix_b_variant_assembles():
    m = assemble(GearboxParams.paper_literal())
    assert m.base_radius_in == pytest.approx(0.066)  # Table 3 literal radius
    ev = np.linalg.eigvalsh(m.stiffness)
    assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 1


def test_guyan_option_is_the_papers_24_dof_model():
    """The condensed shafts (``shaft.model = "timoshenko_guyan"``) give the paper's
    24-DOF variant: same observable numbering, no internal DOF."""
    from gearvib.model.params import InputShaftParams, OutputShaftParams

    p = GearboxParams(input_shaft=InputShaftParams(model="timoshenko_guyan"),
                      output_shaft=OutputShaftParams(model="timoshenko_guyan"))
    m = assemble(p)
    assert m.n_dof == 24 and m.n_internal == 0 and m.internal_labels == ()
    assert m.dof_labels == assemble(GearboxParams()).dof_labels


def test_exact_shafts_are_softer_than_condensed():
    """Guyan condensation constrains the slopes to their static shape, a
    Rayleigh-Ritz restriction: each condensed frequency is >= the unreduced one
    (interlacing / Rayleigh's principle), and equal below the first bending modes."""
    from gearvib.model.params import InputShaftParams, OutputShaftParams

    p = GearboxParams(input_shaft=InputShaftParams(model="timoshenko_guyan"),
                      output_shaft=OutputShaftParams(model="timoshenko_guyan"))
    fg = natural_frequencies(p).frequencies[1:]
    fe = natural_frequencies().frequencies[1:24]
    assert np.all(fg >= fe * (1 - 1e-9))
