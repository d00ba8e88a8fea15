"""Perception: multi-view RGB-D -> a scene of 6-D primitives, and a synthetic RGB-D renderer.

Open3D is imported only by the functions that need it (registration, rendering), so the rest of
gelato works without the ``perception`` extra; without it those functions raise
:class:`~gelato.perception._deps.DependencyError` naming the install command.

::

    from gelato.perception import register_folder, load_views
    result = register_folder("views/")          # RegistrationResult: .scene, .alignment, .objects
    gelato.save_scene(result.scene, "scene.json")
"""

from gelato.perception._deps import DependencyError
from gelato.perception.alignment import AlignmentConfig, AlignmentReport
from gelato.perception.cameras import Camera
from gelato.perception.clouds import CleaningConfig, Cloud
from gelato.perception.compare import SceneComparison, compare_scenes
from gelato.perception.fitting import Fit, FittingConfig, fit_best, fit_shape
from gelato.perception.noise import NOISELESS, DepthNoise
from gelato.perception.pipeline import RegistrationConfig, RegistrationResult, register_folder, register_views
from gelato.perception.render import RenderConfig, render_views
from gelato.perception.segmentation import SegmentationConfig, SupportPlane
from gelato.perception.synthetic import TabletopConfig, camera_rig, random_tabletop_scene
from gelato.perception.views import View, load_views, save_views

__all__ = [
    "NOISELESS",
    "AlignmentConfig",
    "AlignmentReport",
    "Camera",
    "CleaningConfig",
    "Cloud",
    "DependencyError",
    "DepthNoise",
    "Fit",
    "FittingConfig",
    "RegistrationConfig",
    "RegistrationResult",
    "RenderConfig",
    "SceneComparison",
    "SegmentationConfig",
    "SupportPlane",
    "TabletopConfig",
    "View",
    "camera_rig",
    "compare_scenes",
    "fit_best",
    "fit_shape",
    "load_views",
    "random_tabletop_scene",
    "register_folder",
    "register_views",
    "render_views",
    "save_views",
]
