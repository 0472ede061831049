"""Independent reference formulas the tests compare the package against (not uph code)."""

from __future__ import annotations

import numpy as np

from uph.model import inertia_about_origin


def newton_euler(h, nu: np.ndarray) -> np.ndarray:
    """[m(w x v + w x (w x r_g)); w x (I_O w) + m r_g x (w x v)], the exact rigid-body terms."""
    v, w = nu[:3], nu[3:]
    r_g = np.array([h.x_g, h.y_g, h.z_g])
    I_O = inertia_about_origin(h)
    force = h.m * (np.cross(w, v) + np.cross(w, np.cross(w, r_g)))
    moment = np.cross(w, I_O @ w) + h.m * np.cross(r_g, np.cross(w, v))
    return np.concatenate([force, moment])
