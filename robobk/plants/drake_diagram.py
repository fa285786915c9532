"""The Drake diagram of a :class:`~robobk.plants.drake.DrakePlant`: its options, and the build.

:func:`build_diagram` runs in one straight sequence: MultibodyPlant + SceneGraph, the
scenario's model directives (arm, table, bowl, person; the person's weld is taken out, the
plant poses the person itself), finalize, a render engine (:mod:`robobk.plants.render`) and an
``RgbdSensor`` on ``Camera_Link`` (640×480; none with ``render=False``: a plant that never
renders keeps no render engine's poses up to date), optionally a Meshcat visualizer, build.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .render import RENDERERS, make_render_engine

__all__ = ["DrakePlantOptions", "build_diagram", "collision_pairs", "FAR_CLIP_M"]


@dataclass(frozen=True)
class DrakePlantOptions:
    """Simulation settings (not the world: that is the scenario)."""

    step_s: float = 0.02
    camera: bool = True                 # render images (ground truth is always computed)
    render: bool = True                 # build the renderer and the camera sensor at all (False:
                                        # a plant that never renders, e.g. a fault campaign's:
                                        # no render engine keeps every geometry's pose each step)
    camera_rate_hz: float = 10.0        # a new frame at most this often, rendered when asked for
    camera_file: str | None = None      # intrinsics (ROS camera_info YAML); default models/camera.yaml
    renderer: str = "auto"              # gl | vtk | auto: gl when an X display can be had (a
                                        # private Xvfb), else vtk; one kind a process
                                        # (robobk.plants.render)
    food_mass_kg: float = 0.01
    portions: int = 10
    meshcat: bool = False
    meshcat_rate_hz: float = 25.0
    seed: int = 0

    def __post_init__(self):
        if self.renderer not in RENDERERS:
            raise ValueError(f"renderer must be one of {', '.join(RENDERERS)}, found {self.renderer!r}")


#: the camera's far clipping plane: what the plant parks beyond it is culled by the renderer
FAR_CLIP_M = 5.0


def _directives_without_person_weld(path):
    from pydrake.multibody.parsing import LoadModelDirectives, ModelDirectives

    d = LoadModelDirectives(str(path))
    keep, person_xyz = [], None
    for x in d.directives:
        if x.add_weld is not None and x.add_weld.child.startswith("person::"):
            person_xyz = np.array(x.add_weld.X_PC.translation, dtype=float) \
                if x.add_weld.X_PC is not None else np.zeros(3)
            continue
        keep.append(x)
    return ModelDirectives(directives=keep), person_xyz


def build_diagram(scenario, options: DrakePlantOptions, meshcat=None):
    """Plant, scene, camera (and Meshcat), in one straight line; returns a dict of parts."""
    from pydrake.geometry import (ClippingRange, ColorRenderCamera, DepthRange,
                                  DepthRenderCamera, MeshcatVisualizer, RenderCameraCore)
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.parsing import Parser, ProcessModelDirectives
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.sensors import CameraInfo, RgbdSensor

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    parser = Parser(plant)
    parser.package_map().Add("robobk", scenario.base_dir)
    directives, person_xyz = _directives_without_person_weld(scenario.path("scene"))
    # what a camera sees that nothing collides with: the person's face photograph, the food,
    # the caregiver (parked out of sight unless the person script brings her in).
    # Registered first, so the renderer draws them first: the head and the bowl behind them
    # then fail the depth test instead of being shaded and painted over.
    for extra in ("person_face.sdf", "food.sdf", "caregiver.sdf"):
        parser.AddModels(str(Path(scenario.base_dir) / "scene" / extra))
    ProcessModelDirectives(directives, plant, parser)
    plant.Finalize()
    from ..vision.camera import load_camera
    cam = load_camera(options.camera_file)
    info = CameraInfo(cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy)
    X_BC = RigidTransform(RotationMatrix.MakeZRotation(math.pi))   # optical axis = Camera_Link +z
    cam_body = plant.GetBodyByName("Camera_Link")
    sensor = renderer = None
    if options.render:
        renderer, engine = make_render_engine(options.renderer)
        scene_graph.AddRenderer("camera", engine)
        core = RenderCameraCore("camera", info, ClippingRange(0.01, FAR_CLIP_M), RigidTransform())
        sensor = builder.AddSystem(RgbdSensor(plant.GetBodyFrameIdOrThrow(cam_body.index()), X_BC,
                                              ColorRenderCamera(core, False),
                                              DepthRenderCamera(core, DepthRange(0.02, 4.0))))
        builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
        sensor.set_name("arm_camera")
        builder.ExportOutput(sensor.color_image_output_port(), "camera_color")
    viz = None
    if meshcat is not None:
        viz = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)
    diagram = builder.Build()
    return dict(diagram=diagram, plant=plant, scene_graph=scene_graph, sensor=sensor,
                person_xyz=person_xyz, X_BC=X_BC, cam_body=cam_body, viz=viz, info=info, cam=cam,
                renderer=renderer)


def collision_pairs(qo):
    """Names of the colliding geometry pairs, or ``[("?", "?")]`` when none can be named.

    ``HasCollisions`` is true for faces that touch with zero depth, where
    ``ComputePointPairPenetration`` finds no pair; the signed-distance query
    (within a micrometre) names those.
    """
    insp = qo.inspector()
    pairs = [(insp.GetName(p.id_A), insp.GetName(p.id_B)) for p in qo.ComputePointPairPenetration()]
    if not pairs:
        pairs = [(insp.GetName(p.id_A), insp.GetName(p.id_B))
                 for p in qo.ComputeSignedDistancePairwiseClosestPoints(1e-6)]
    return pairs or [("?", "?")]
