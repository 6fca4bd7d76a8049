"""Writes the sph3 case of PySPH's dam_break_2d geometry: a 1 m x 2 m column against the left
wall of a 4 m x 4 m tank, at spacing DX, to OUT (benches/peer_pysph.sh)."""

import json
import sys

dx, end, out = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
pad = 4 * dx
case = {
    "name": "peer_dam_break",
    "description": "PySPH dam_break_2d geometry: 1 m x 2 m column in a 4 m tank (Martin & Moyce n^2 = 2).",
    "domain": {"min": [-pad, -pad], "max": [4.0 + pad, 4.0 + pad]},
    "particle_spacing": dx,
    "smoothing_ratio": 1.3,
    "gravity": [0.0, -9.81],
    "materials": {"water": {"kind": "water", "density": 1000.0, "viscosity_alpha": 0.05, "delta": 0.1}},
    "bodies": [{"material": "water", "rectangle": {"min": [0.0, 0.0], "max": [1.0, 2.0]}, "hydrostatic": True}],
    "walls": [{"tank": {"min": [0.0, 0.0], "max": [4.0, 4.0]}, "open_top": True, "slip": "no_slip"}],
    "run": {"end_time": end, "cfl": 0.75, "output_interval": 0.01, "frame_interval": end},
    "observers": [{"name": "front", "kind": "front", "material": "water"}],
}
with open(out, "w") as f:
    json.dump(case, f, indent=1)
