"""Contact-model constants that both engines (embedded and Yade) share.

Kept apart from either engine so that neither imports the other for a
physics choice (docs/mill.md §6, docs/yade.md "Discrepancies").
"""

from __future__ import annotations

import math

#: contacts of one ball with liner facets whose normals differ by less than this
#: angle belong to one smooth surface patch: only the deepest is kept [rad]
#: (docs/mill.md §4: right for smooth curved surfaces; a real concave edge sharper
#: than 30° would be softened)
SURFACE_ANGLE = math.radians(30.0)
