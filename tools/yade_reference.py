"""The stored Yade reference of the embedded-vs-Yade cross-validation (issue 13, item 5).

Runs the cross-validation case of :mod:`gearvib.mill.crossval` (scene, seeds
and run settings of ``tests/mill/test_yade_crossval.py``) in Yade, one
thread, and writes (atomically)

* ``tests/mill/data/yade_reference.json``: Yade's version, the command, the
  gearvib commit, the scene and run settings, and per seed the figures of
  :func:`gearvib.mill.crossval.figures` and the whole ``summary()`` (SI
  units; keys carry their unit) — and, for information only, the embedded
  engine's figures at the same commit;
* ``tests/mill/data/yade_reference_forces.npz``: the drum-force records of
  the seeds in ``--records`` (float32, compressed): ``force_x_<seed>``,
  ``force_y_<seed>`` [N], ``torque_<seed>`` [N·m], ``contact_force_sum_<seed>``
  [N] at the output rate, and ``meta`` (JSON: the same provenance).

    nice python tools/yade_reference.py            # every seed, records of seeds 0 and 1

``tests/mill/test_yade_reference.py`` runs the embedded engine on the same case
and compares against these numbers with the live test's tolerances; it does
not need Yade. docs/yade.md ("Stored Yade reference") tells when to
regenerate (a change of the scene defaults, the contact mapping or the
driver script).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "tests" / "mill" / "data"


def main(argv: list[str] | None = None) -> int:
    import numpy as np

    from gearvib.io import atomic_path, code_version, plain
    from gearvib.mill import crossval as cv
    from gearvib.mill import run_mill
    from gearvib.mill import yade as gy

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default=",".join(str(s) for s in cv.SEEDS),
                    help="packing seeds (default: the cross-validation's)")
    ap.add_argument("--records", default="0,1",
                    help="seeds whose force records are stored (default: 0,1)")
    ap.add_argument("--no-embedded", action="store_true",
                    help="skip the (informational) embedded runs")
    ap.add_argument("--out", default=str(DATA / "yade_reference.json"), metavar="FILE")
    args = ap.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",") if s != ""]
    records = [int(s) for s in args.records.split(",") if s != ""]
    inst = gy.require_yade()
    out = Path(args.out)
    npz = out.with_name(out.stem + "_forces.npz")
    doc = {
        "what": "the embedded-vs-Yade cross-validation case run in Yade (gearvib.mill.crossval);"
                " SI units, keys carry their unit",
        "yade_version": inst.version,
        "command": "python tools/yade_reference.py " + " ".join(argv or sys.argv[1:]),
        "code_version": code_version(),
        "scene": plain(cv.SCENE),
        "settings": plain(cv.SETTINGS),
        "seeds": seeds,
        "records": {"file": npz.name, "seeds": records, "dtype": "float32"},
        "yade": [],
        "embedded": [],
    }
    arrays: dict[str, np.ndarray] = {}
    for seed in seeds:
        settings = cv.settings_for(seed)
        t0 = time.perf_counter()
        res = run_mill(cv.SCENE, settings, engine="yade", progress=False)
        wall = time.perf_counter() - t0
        row = {"seed": seed, "wall_seconds": wall, "dt": res.dt, "n_steps": res.n_steps,
               "threads": res.meta.get("threads"), "launcher": res.meta.get("launcher"),
               "yade_command": res.meta.get("command"),
               "figures": cv.figures(res), "summary": plain(res.summary(), nan_to_none=True)}
        doc["yade"].append(row)
        print(f"yade seed {seed}: {wall:.1f} s\n" + json.dumps(row["figures"], indent=1),
              file=sys.stderr)
        if seed in records:
            arrays[f"force_x_{seed}"] = res.force_x.astype(np.float32)
            arrays[f"force_y_{seed}"] = res.force_y.astype(np.float32)
            arrays[f"torque_{seed}"] = res.torque.astype(np.float32)
            arrays[f"contact_force_sum_{seed}"] = res.contact_force_sum.astype(np.float32)
        if not args.no_embedded:
            t0 = time.perf_counter()
            emb = run_mill(cv.SCENE, settings, engine="embedded")
            doc["embedded"].append({"seed": seed, "wall_seconds": time.perf_counter() - t0,
                                    "figures": cv.figures(emb)})
    meta = {k: doc[k] for k in ("what", "yade_version", "command", "code_version", "scene",
                                "settings")}
    meta["output_rate"] = cv.SETTINGS.output_rate
    with atomic_path(npz) as tmp:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, meta=np.array(json.dumps(plain(meta))), **arrays)
    with atomic_path(out) as tmp:
        Path(tmp).write_text(json.dumps(plain(doc, nan_to_none=True), indent=1) + "\n")
    print(f"wrote {out} and {npz}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
