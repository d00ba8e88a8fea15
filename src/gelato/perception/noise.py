"""A depth-noise model in the manner of an Intel RealSense D435 (active stereo), for synthetic views.

A stereo camera measures disparity ``d = f b / z`` (pixels) with a roughly constant sub-pixel error
``sigma_d``; to first order the depth error is therefore

    sigma_z(z) = z^2 sigma_d / (f b)

(about 4 mm at 1 m for ``f = 385 px``, ``b = 50 mm``, ``sigma_d = 0.08 px``: the D435's datasheet
RMS error of < 2 % at 2 m). Real stereo errors are correlated over a few pixels (the matching window),
so the disparity noise here is white noise blurred by a Gaussian of ``correlation_px`` and rescaled to
keep ``sigma_d``. Disparities are quantised to ``1 / subpixel_steps`` px, depths to the depth image's
unit. Readings drop out at random (``dropout_fraction``), at depth edges (the stereo matcher fails
at occlusion boundaries), at grazing incidence, and outside the working range.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["NOISELESS", "DepthNoise"]


@dataclass(frozen=True)
class DepthNoise:
    """Parameters of the depth-noise model (defaults: a D435 at 640 x 480).

    Attributes:
        focal_px: focal length of the stereo imagers, pixels.
        baseline_m: stereo baseline, metres.
        disparity_sigma_px: RMS disparity error, pixels (0 disables the Gaussian noise).
        correlation_px: standard deviation (pixels) of the blur that correlates neighbouring errors.
        subpixel_steps: disparity quantisation steps per pixel (0 disables it).
        dropout_fraction: share of valid pixels lost at random.
        edge_jump_m: a depth step larger than this between neighbours marks an occlusion edge.
        edge_dropout_fraction: share of edge pixels lost.
        grazing_cos: readings whose surface is seen at incidence cosine below this are lost.
        min_depth_m, max_depth_m: working range of the sensor, metres.
    """

    focal_px: float = 385.0
    baseline_m: float = 0.050
    disparity_sigma_px: float = 0.08
    correlation_px: float = 1.5
    subpixel_steps: int = 32
    dropout_fraction: float = 0.01
    edge_jump_m: float = 0.02
    edge_dropout_fraction: float = 0.5
    grazing_cos: float = 0.1
    min_depth_m: float = 0.105
    max_depth_m: float = 10.0

    def sigma_m(self, depth_m: NDArray[np.float64] | float) -> NDArray[np.float64]:
        """Depth standard deviation (m) at depth ``z`` (m): ``z^2 sigma_d / (f b)``."""
        z = np.asarray(depth_m, dtype=np.float64)
        return z * z * self.disparity_sigma_px / (self.focal_px * self.baseline_m)

    def apply(
        self,
        depth_m: NDArray[np.float64],
        incidence_cos: NDArray[np.float64],
        rng: np.random.Generator,
    ) -> NDArray[np.float64]:
        """Noisy depth ``(H, W)`` (m) from ideal depth ``(H, W)`` (0 = no surface) and incidence ``|cos|``."""
        z = np.array(depth_m, dtype=np.float64)
        valid = z > 0.0
        fb = self.focal_px * self.baseline_m
        if self.disparity_sigma_px > 0 or self.subpixel_steps > 0:
            disparity = np.where(valid, fb / np.where(valid, z, 1.0), 0.0)
            if self.disparity_sigma_px > 0:
                noise = rng.standard_normal(z.shape)
                if self.correlation_px > 0:
                    from scipy.ndimage import gaussian_filter

                    noise = gaussian_filter(noise, self.correlation_px)
                    noise /= max(float(noise.std()), 1e-12)
                disparity = disparity + self.disparity_sigma_px * noise
            if self.subpixel_steps > 0:
                disparity = np.round(disparity * self.subpixel_steps) / self.subpixel_steps
            ok = valid & (disparity > 0)
            z = np.where(ok, fb / np.where(ok, disparity, 1.0), 0.0)
            valid = ok
        lost = rng.random(z.shape) < self.dropout_fraction
        lost |= (np.abs(incidence_cos) < self.grazing_cos) & valid
        lost |= _edges(np.asarray(depth_m, dtype=np.float64), self.edge_jump_m) & (
            rng.random(z.shape) < self.edge_dropout_fraction
        )
        lost |= (z < self.min_depth_m) | (z > self.max_depth_m)
        return np.where(valid & ~lost, z, 0.0)


def _edges(depth_m: NDArray[np.float64], jump_m: float) -> NDArray[np.bool_]:
    """Pixels next to a depth discontinuity (a step > ``jump_m`` or a border with no reading)."""
    z = np.where(depth_m > 0, depth_m, np.inf)
    edge = np.zeros(z.shape, dtype=bool)
    for axis in (0, 1):
        with np.errstate(invalid="ignore"):
            step = np.abs(np.diff(z, axis=axis))
        jump = ~(step <= jump_m)  # inf - inf is nan: a border between no readings is not an edge...
        both_missing = np.isinf(np.take(z, range(z.shape[axis] - 1), axis=axis)) & np.isinf(
            np.take(z, range(1, z.shape[axis]), axis=axis)
        )
        jump &= ~both_missing  # ...so only real steps and surface/no-surface borders count
        lo = [slice(None)] * 2
        hi = [slice(None)] * 2
        lo[axis] = slice(0, -1)
        hi[axis] = slice(1, None)
        edge[tuple(lo)] |= jump
        edge[tuple(hi)] |= jump
    return edge & (depth_m > 0)


#: No noise, no dropouts, no quantisation beyond the depth image's unit.
NOISELESS = DepthNoise(
    disparity_sigma_px=0.0,
    correlation_px=0.0,
    subpixel_steps=0,
    dropout_fraction=0.0,
    edge_dropout_fraction=0.0,
    grazing_cos=0.0,
    min_depth_m=0.0,
    max_depth_m=float("inf"),
)
