"""Optional plug-ins of registration, off by default: learned masks and VLM naming.

- :class:`MaskProvider` gives a view's object masks. :class:`GroundedSamMasks` runs Grounding-DINO
  (open-vocabulary boxes from text prompts) then SAM2 (a mask per box) through ``transformers``,
  from weights already on disk — it never downloads.
- :class:`Namer` names an object and may choose its shape. :class:`VlmNamer` asks an
  OpenAI-compatible vision endpoint, as the paper does with GPT-4o.

Neither is needed by the tests or by ``gelato register`` without ``--segmenter`` / ``--namer``;
when one is asked for without its library, weights or endpoint, it says which and how to fix it.
"""

from __future__ import annotations

import base64
import io
import json
import logging
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from gelato.errors import InputError, LLMError
from gelato.perception._deps import require
from gelato.perception.naming import SHAPE_LEXICON

if TYPE_CHECKING:
    from gelato.perception.clouds import Cloud
    from gelato.perception.views import View

__all__ = ["GroundedSamMasks", "MaskProvider", "Namer", "Suggestion", "VlmNamer"]

logger = logging.getLogger(__name__)

_SHAPES = ("sphere", "cylinder", "cone", "cuboid", "capsule")


class Suggestion(NamedTuple):
    """A plug-in's answer: a display name and optionally a shape (either may be None)."""

    name: str | None
    shape: str | None


class MaskProvider(Protocol):
    """Gives object masks for a view: label -> ``(H, W)`` bool."""

    def masks(self, view: View) -> dict[str, NDArray[np.bool_]]: ...


class Namer(Protocol):
    """Names an object from its cleaned cloud (base frame) and its colour word."""

    def name(self, cloud: Cloud, color: str) -> Suggestion | None: ...


class GroundedSamMasks:
    """Grounding-DINO boxes for text ``prompts`` refined into masks by SAM2, from local weights.

    Args:
        dino_path: folder of a Grounding-DINO checkpoint in ``transformers`` format.
        sam_path: folder of a SAM2 checkpoint in ``transformers`` format.
        prompts: object words to look for (``["cup", "bowl", "box"]``); labels are these words.
        box_threshold: least detection confidence kept.
    """

    def __init__(
        self,
        dino_path: str | os.PathLike[str],
        sam_path: str | os.PathLike[str],
        prompts: list[str],
        box_threshold: float = 0.35,
    ) -> None:
        for what, path in (("Grounding-DINO", dino_path), ("SAM2", sam_path)):
            if not Path(path).is_dir():
                raise InputError(
                    f"{what} weights not found at {path}; download the checkpoint once "
                    "(transformers format) and pass its folder"
                )
        if not prompts:
            raise InputError("Grounding-DINO needs at least one text prompt (object words)")
        hint = "pip install transformers torch"
        self._transformers = require("transformers", "Grounding-DINO + SAM2 masks", hint)
        self._torch = require("torch", "Grounding-DINO + SAM2 masks", hint)
        t = self._transformers
        self._dino_processor = t.AutoProcessor.from_pretrained(dino_path, local_files_only=True)
        self._dino = t.AutoModelForZeroShotObjectDetection.from_pretrained(dino_path, local_files_only=True)
        self._sam_processor = t.AutoProcessor.from_pretrained(sam_path, local_files_only=True)
        self._sam = t.AutoModel.from_pretrained(sam_path, local_files_only=True)
        self.prompts = list(prompts)
        self.box_threshold = box_threshold

    def masks(self, view: View) -> dict[str, NDArray[np.bool_]]:
        image = view.color
        text = ". ".join(self.prompts) + "."
        with self._torch.no_grad():
            inputs = self._dino_processor(images=image, text=text, return_tensors="pt")
            outputs = self._dino(**inputs)
            found = self._dino_processor.post_process_grounded_object_detection(
                outputs, inputs.input_ids, threshold=self.box_threshold, target_sizes=[image.shape[:2]]
            )[0]
            boxes = found["boxes"].tolist()
            if not boxes:
                return {}
            sam_inputs = self._sam_processor(images=image, input_boxes=[boxes], return_tensors="pt")
            sam_out = self._sam(**sam_inputs, multimask_output=False)
            masks = self._sam_processor.post_process_masks(sam_out.pred_masks, sam_inputs["original_sizes"])[
                0
            ]
        out: dict[str, NDArray[np.bool_]] = {}
        labels = [str(x) for x in found.get("text_labels", found.get("labels", []))]
        for k, label in enumerate(labels):
            key = label.replace(" ", "_") or f"object_{k}"
            while key in out:
                key += "_"
            out[key] = np.asarray(masks[k]).reshape(image.shape[:2]).astype(bool)
        return out


class VlmNamer:
    """Names objects with an OpenAI-compatible vision-language endpoint.

    The prompt shows the object's points as a top-down picture coloured by their RGB and asks for
    ``{"name": ..., "shape": one of sphere/cylinder/cone/cuboid/capsule}``.

    Args:
        model: the model name the endpoint serves.
        base_url: the endpoint (default: ``$OPENAI_BASE_URL`` or OpenAI's).
        api_key: the key (default: ``$OPENAI_API_KEY``).
    """

    def __init__(self, model: str, base_url: str | None = None, api_key: str | None = None) -> None:
        openai = require("openai", "VLM naming", "pip install 'gelato[llm]'")
        key = api_key or os.environ.get("OPENAI_API_KEY")
        url = base_url or os.environ.get("OPENAI_BASE_URL")
        if not key and not url:
            raise InputError(
                "VLM naming needs an endpoint: set OPENAI_API_KEY (and OPENAI_BASE_URL for "
                "another server) or pass --vlm-url"
            )
        self._client = openai.OpenAI(api_key=key or "none", base_url=url)
        self.model = model

    def name(self, cloud: Cloud, color: str) -> Suggestion | None:
        prompt = (
            f"These are the 3-D points of one {color} object on a table, seen from above. Answer JSON "
            '{"name": "<two-word object name>", "shape": "<one of ' + ", ".join(_SHAPES) + '>"}.'
        )
        try:
            reply = self._client.chat.completions.create(
                model=self.model,
                messages=[
                    {
                        "role": "user",
                        "content": [
                            {"type": "text", "text": prompt},
                            {
                                "type": "image_url",
                                "image_url": {"url": "data:image/png;base64," + _top_view_png(cloud)},
                            },
                        ],
                    }
                ],
                temperature=0,
            )
            text = reply.choices[0].message.content or ""
        except Exception as exc:  # the client raises many transport errors; one sentence each
            raise LLMError(f"the VLM endpoint failed ({type(exc).__name__}: {exc})") from None
        return _parse_suggestion(text)


def _parse_suggestion(text: str) -> Suggestion | None:
    start, end = text.find("{"), text.rfind("}")
    if start < 0 or end <= start:
        logger.warning("VLM answer without JSON: %r", text[:80])
        return None
    try:
        data: Any = json.loads(text[start : end + 1])
    except json.JSONDecodeError:
        logger.warning("VLM answer with malformed JSON: %r", text[:80])
        return None
    name = data.get("name") if isinstance(data.get("name"), str) else None
    shape = data.get("shape") if isinstance(data.get("shape"), str) else None
    shape = shape.lower() if shape else None
    if shape not in _SHAPES:
        shape = SHAPE_LEXICON.get(shape or "", None)
    return Suggestion(name.strip() if name else None, shape)


def _top_view_png(cloud: Cloud, size: int = 256) -> str:
    image_module = require("PIL.Image", "VLM naming")
    xy = cloud.points[:, :2]
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    scale = (size - 1) / max(float((hi - lo).max()), 1e-6)
    uv = np.clip(((xy - lo) * scale).astype(int), 0, size - 1)
    order = np.argsort(cloud.points[:, 2])  # higher points drawn last
    canvas = np.full((size, size, 3), 255, dtype=np.uint8)
    canvas[size - 1 - uv[order, 1], uv[order, 0]] = cloud.colors[order]
    buffer = io.BytesIO()
    image_module.fromarray(canvas).save(buffer, format="PNG")
    return base64.b64encode(buffer.getvalue()).decode("ascii")
