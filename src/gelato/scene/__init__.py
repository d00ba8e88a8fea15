"""Scene data model and file format."""

from gelato.scene.io import OVITA_POINT_SIZE_M, load_scene, save_scene, scene_from_dict, scene_to_dict
from gelato.scene.model import DIRECTION_WORDS, Axes, Scene, SceneObject, SceneQuery

__all__ = [
    "DIRECTION_WORDS",
    "OVITA_POINT_SIZE_M",
    "Axes",
    "Scene",
    "SceneObject",
    "SceneQuery",
    "load_scene",
    "save_scene",
    "scene_from_dict",
    "scene_to_dict",
]
