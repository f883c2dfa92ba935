"""Camera attitude with the position known.

* :func:`closed_form_attitude` (the default) needs no initial angles: the unit object vectors from the
  camera and the unit image rays differ by one rotation, found by SVD (Wahba's problem,
  :func:`.rotation.best_rotation`).
* :func:`collinearity_attitude` is the paper's eq. 6-7: collinearity least squares for the angles alone,
  from initial angles, linearised as a small rotation in the camera frame.
"""

import numpy as np

from .refine import refine_pose
from ..rotation import best_rotation


def closed_form_attitude(position, object_xyz, rays):
    """World->camera rotation (x right, y down, z forward) that best turns object vectors into ``rays``."""
    to_points = object_xyz - position
    to_points = to_points / np.sqrt(np.einsum("...i,...i->...", to_points, to_points))[..., None]
    return best_rotation(to_points, rays)


def collinearity_attitude(position, object_xyz, pixel_xy, camera, initial_world_to_camera, max_iterations=50):
    """The paper's attitude step: Gauss-Newton on the collinearity equations with the position held."""
    fit = refine_pose(
        object_xyz, pixel_xy, camera, position, initial_world_to_camera, fix_position=True,
        max_iterations=max_iterations,
    )
    return fit.world_to_camera
