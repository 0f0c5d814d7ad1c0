"""The label vocabulary of the dominance classification (paper §4.1, Tables 6-8).

Three components can prevail in a gearbox signal under grinding forces:

* ``M_n`` — the Gaussian mask noise (Gaussian part of the mill's
  contribution plus the measurement noise);
* ``P_i`` — the non-cyclic impulsive noise (impulsive part of the mill's
  contribution);
* ``IDC`` — the cyclic impulsive defect component (the crack's contribution).

A label is a non-empty set of them, written in the canonical order
``M_n``, ``IDC``, ``P_i`` joined by ``" + "`` — the paper's spelling of its
combined labels (``"M_n + IDC"``, ``"IDC + P_i"``).
"""

from __future__ import annotations

from collections.abc import Iterable

from gearvib.errors import ParameterError

#: The components, in the canonical order of a label.
COMPONENTS: tuple[str, ...] = ("M_n", "IDC", "P_i")

#: Every label a set of components can make (canonical spelling).
ALL_LABELS: tuple[str, ...] = (
    "M_n", "IDC", "P_i", "M_n + IDC", "M_n + P_i", "IDC + P_i", "M_n + IDC + P_i",
)


def make_label(components: Iterable[str]) -> str:
    """The canonical label of a set of components (``{"P_i", "IDC"}`` -> ``"IDC + P_i"``)."""
    s = set(components)
    bad = s - set(COMPONENTS)
    if bad or not s:
        raise ParameterError("components", sorted(s), "must be a non-empty subset of "
                             + ", ".join(COMPONENTS))
    return " + ".join(c for c in COMPONENTS if c in s)


def parse_label(label: str) -> frozenset[str]:
    """The set of components of a label (``"IDC + P_i"`` -> ``{"IDC", "P_i"}``)."""
    if not isinstance(label, str):
        raise ParameterError("label", label, "must be a string such as 'M_n + IDC'")
    parts = frozenset(p.strip() for p in label.split("+"))
    make_label(parts)  # validates
    return parts


def has(label: str, component: str) -> bool:
    """True when ``component`` is part of ``label``."""
    if component not in COMPONENTS:
        raise ParameterError("component", component, "must be one of " + ", ".join(COMPONENTS))
    return component in parse_label(label)
