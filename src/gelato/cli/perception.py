"""``gelato register`` (RGB-D views -> scene.json) and ``gelato render`` (scene.json -> RGB-D views)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import click
import numpy as np

from gelato._jsonio import write_json
from gelato.errors import InputError

__all__ = ["register", "render"]


@click.command()
@click.argument("views_dir", type=click.Path(path_type=Path))
@click.option("--out", "out", required=True, type=click.Path(path_type=Path), help="Scene file to write.")
@click.option(
    "--masks/--no-masks",
    default=True,
    show_default=True,
    help="Use <camera>/masks/*.png when present (--no-masks: segment automatically).",
)
@click.option("--icp/--no-icp", default=True, show_default=True, help="Refine the calibration by ICP.")
@click.option("--table/--no-table", default=True, show_default=True, help="Add the support plane as 'table'.")
@click.option(
    "--paper-cleaning",
    is_flag=True,
    help="The paper's cleaning values: 20 neighbours / 1.0 sigma, DBSCAN 0.15 m / 15 points.",
)
@click.option(
    "--shape",
    "shapes",
    multiple=True,
    type=click.Choice(["sphere", "cylinder", "cone", "cuboid", "capsule"]),
    help="Candidate shapes of the automatic choice (repeat; default sphere, cylinder, cone, cuboid).",
)
@click.option(
    "--ignore-labels", is_flag=True, help="Choose shapes by fit even when a label names a category."
)
@click.option(
    "--voxel",
    type=click.FloatRange(min=0.0005, max=0.05),
    default=0.004,
    show_default=True,
    help="Grid of the fused clouds, metres.",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of RANSAC and point subsets.")
@click.option(
    "--report", type=click.Path(path_type=Path), help="Also write the diagnostics (ICP, fits) as JSON."
)
@click.option(
    "--segmenter",
    type=click.Choice(["none", "grounded-sam"]),
    default="none",
    show_default=True,
    help="Plug-in masks for views without masks (needs transformers + local weights).",
)
@click.option("--dino", type=click.Path(path_type=Path), help="Grounding-DINO weights folder (grounded-sam).")
@click.option("--sam", type=click.Path(path_type=Path), help="SAM2 weights folder (grounded-sam).")
@click.option("--prompt", "prompts", multiple=True, help="Object word for Grounding-DINO (repeat).")
@click.option(
    "--namer",
    type=click.Choice(["colour", "vlm"]),
    default="colour",
    show_default=True,
    help="Name objects by colour + shape, or ask a VLM (OpenAI-compatible endpoint).",
)
@click.option("--vlm-model", default="gpt-4o", show_default=True, help="Model of the VLM namer.")
@click.option("--vlm-url", default=None, help="Base URL of the VLM endpoint (default $OPENAI_BASE_URL).")
def register(
    views_dir: Path,
    out: Path,
    masks: bool,
    icp: bool,
    table: bool,
    paper_cleaning: bool,
    shapes: tuple[str, ...],
    ignore_labels: bool,
    voxel: float,
    seed: int,
    report: Path | None,
    segmenter: str,
    dino: Path | None,
    sam: Path | None,
    prompts: tuple[str, ...],
    namer: str,
    vlm_model: str,
    vlm_url: str | None,
) -> int:
    """Turn a folder of multi-view RGB-D images into a scene of primitives (base frame).

    VIEWS_DIR holds cameras.json and one folder per camera with color.png, depth.png and optionally
    masks/*.png (one binary mask per object, file stem = label); see docs/perception.md.
    """
    from gelato.perception import AlignmentConfig, CleaningConfig, FittingConfig, RegistrationConfig
    from gelato.perception import plugins as plug
    from gelato.perception.pipeline import register_folder
    from gelato.scene import save_scene

    fitting = FittingConfig() if not shapes else FittingConfig(shapes=tuple(dict.fromkeys(shapes)))
    config = RegistrationConfig(
        voxel_m=voxel,
        use_masks=masks,
        add_table=table,
        shape_by_label=not ignore_labels,
        seed=seed,
        alignment=AlignmentConfig(enabled=icp),
        fitting=fitting,
        cleaning=CleaningConfig.paper() if paper_cleaning else CleaningConfig(),
    )
    mask_provider = None
    if segmenter == "grounded-sam":
        if dino is None or sam is None or not prompts:
            raise InputError(
                "--segmenter grounded-sam needs --dino PATH, --sam PATH and at least one --prompt"
            )
        mask_provider = plug.GroundedSamMasks(dino, sam, list(prompts))
    vlm = plug.VlmNamer(vlm_model, base_url=vlm_url) if namer == "vlm" else None
    result = register_folder(views_dir, config, mask_provider=mask_provider, namer=vlm)
    save_scene(result.scene, out)
    if report is not None:
        write_json(report, result.to_dict())

    for a in result.alignment[1:]:
        state = "applied" if a.applied else f"not applied: {a.reason}"
        click.echo(
            f"ICP {a.camera}: {a.translation_m * 1000:.1f} mm, {a.rotation_deg:.2f} deg "
            f"({a.constrained}/6 directions constrained; fitness {a.fitness:.2f}; {state})"
        )

    click.echo(f"{len(result.scene)} objects ({result.segmentation} segmentation, {result.seconds:.2f} s):")
    for obj, info in zip(result.scene.objects, result.objects, strict=True):
        params = ", ".join(f"{k} {np.round(v, 3).tolist()}" for k, v in obj.primitive.parameters().items())
        click.echo(
            f"  {obj.name:24s} {obj.shape:9s} at {np.round(obj.position, 3).tolist()}  {params}  "
            f"[{info.shape_source}, {info.points} points]"
        )
    click.echo(f"wrote {out}")
    return 0


@click.command()
@click.argument("scene_file", type=click.Path(path_type=Path))
@click.option(
    "--cameras",
    "n_cameras",
    type=click.IntRange(min=1, max=64),
    default=2,
    show_default=True,
    help="Number of cameras on a circle around the objects.",
)
@click.option("--out", "out", required=True, type=click.Path(path_type=Path), help="Views folder to write.")
@click.option("--masks", is_flag=True, help="Also write one mask per object (file stem = name, '_' for ' ').")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the noise and camera jitter.")
@click.option(
    "--noise",
    type=click.Choice(["d435", "none"]),
    default="d435",
    show_default=True,
    help="Depth sensor model (none: ideal depth, 1/depth_scale quantisation only).",
)
@click.option(
    "--distance",
    type=click.FloatRange(min=0.2),
    default=0.85,
    show_default=True,
    help="Camera distance from the objects' centroid, metres (more if they would not fit).",
)
@click.option(
    "--elevation",
    type=click.FloatRange(min=-89, max=89),
    default=45.0,
    show_default=True,
    help="Camera elevation above the horizontal, degrees.",
)
@click.option(
    "--azimuth",
    type=float,
    default=0.0,
    show_default=True,
    help="Azimuth of the first camera from the scene's right towards its front, degrees.",
)
@click.option(
    "--jitter",
    type=click.FloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Random azimuth/elevation perturbation of each camera, degrees.",
)
@click.option("--width", type=click.IntRange(min=8), default=640, show_default=True)
@click.option("--height", type=click.IntRange(min=8), default=480, show_default=True)
@click.option(
    "--fx",
    type=click.FloatRange(min=1.0),
    default=615.0,
    show_default=True,
    help="Focal length in pixels (fy = fx, principal point at the image centre).",
)
@click.option(
    "--camera-file",
    type=click.Path(path_type=Path),
    help="Use the cameras of this cameras.json instead of a circle (--cameras is then ignored).",
)
@click.option(
    "--calibration-error-mm",
    type=click.FloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Write calibrations off by this translation (every camera but the first).",
)
@click.option(
    "--calibration-error-deg",
    type=click.FloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Write calibrations off by this rotation (every camera but the first).",
)
def render(
    scene_file: Path,
    n_cameras: int,
    out: Path,
    masks: bool,
    seed: int,
    noise: str,
    distance: float,
    elevation: float,
    azimuth: float,
    jitter: float,
    width: int,
    height: int,
    fx: float,
    camera_file: Path | None,
    calibration_error_mm: float,
    calibration_error_deg: float,
) -> int:
    """Render a scene into a folder of synthetic multi-view RGB-D images (D435-like depth noise)."""
    from gelato.perception import NOISELESS, DepthNoise, RenderConfig, camera_rig, render_views, save_views
    from gelato.perception.render import perturb_calibration
    from gelato.perception.views import load_cameras
    from gelato.scene import load_scene

    scene = load_scene(scene_file)
    if len(scene) == 0:
        raise InputError(f"{scene_file}: the scene has no objects to render")
    rng = np.random.default_rng(seed)
    if camera_file is not None:
        cameras = load_cameras(camera_file)
    else:
        cameras = camera_rig(
            scene,
            n_cameras,
            distance_m=distance,
            elevation_deg=elevation,
            azimuth_deg=azimuth,
            jitter_deg=jitter,
            rng=rng,
            width=width,
            height=height,
            fx=fx,
        )
    written = perturb_calibration(cameras, calibration_error_mm / 1000.0, calibration_error_deg, rng)
    config = replace(RenderConfig(masks=masks), noise=DepthNoise() if noise == "d435" else NOISELESS)
    views = render_views(scene, written, config, rng, true_cameras=cameras)
    save_views(out, views)
    for view in views:
        readings = int((view.depth_m > 0).sum())
        click.echo(
            f"{view.camera.name}: {readings} depth readings, {len(view.masks)} masks, camera at "
            f"{np.round(view.camera.position_base, 3).tolist()}"
        )
    click.echo(f"wrote {len(views)} views to {out}")
    return 0
