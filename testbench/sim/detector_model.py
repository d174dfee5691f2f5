"""A prompt-conditioned open-vocabulary detector model over the simulator's segmentation.

For every visible instance and every prompt the model decides whether the detector reports it:
p = recall(class group) x size x visible fraction x distance x viewing angle x motion blur
x prompt gain, where the prompt gain is 1 when the label matcher says the prompt names the
object's label and `related_gain` x similarity / threshold below that ("couch" -> armchair).
The decision is Phi(z) < p with z = sqrt(c) z_latent + sqrt(1 - c) z_frame: z_latent is drawn
once per (instance, prompt, viewing sector) and persists, so an object hard to see from one side
stays hard from it; confusions (prompt gain < 1) use a latent per (instance, prompt), so an
armchair that looks like a couch keeps looking like one. False positives are phantoms anchored
at world places beside walls, each with a look-alike class. Masks are eroded or dilated by a few
pixels at their edges. Every draw comes from a hash of (seed, keys): nothing here consumes a
shared random generator. Frames: world x east, y north, z up; images in the optical convention.
"""

from __future__ import annotations

import hashlib
import math
import struct
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy import ndimage, special
from scipy.spatial import ConvexHull, QhullError

from gcvln.types import Detection, RgbdFrame
from testbench.errors import BadInputError, SensorFault

# COCO's size bins (32^2 and 96^2 px in a 640x480 image) as fractions of the image area.
SMALL_AREA_FRACTION = 32.0**2 / (640 * 480)
MEDIUM_AREA_FRACTION = 96.0**2 / (640 * 480)
# Visible fraction (mask / projected box x FILL) at and below which detectability is 1 and 0.
VISIBLE_FULL = 0.5
VISIBLE_ZERO = 0.1
# Mask pixels of a fully visible object per pixel of its projected box hull, by asset shape
# (a door frame is two posts and a lintel round an opening; a table a top on legs).
BOX_FILL: Mapping[str, float] = {
    "box": 0.75,
    "cylinder": 0.65,
    "table_with_legs": 0.35,
    "chair": 0.4,
    "tv_on_stand": 0.5,
    "door_frame": 0.2,
    "flat": 0.8,
    "stairs": 0.6,
}
DEFAULT_FILL = 0.6
FACE_ON_COS = 0.7  # |cos| of the view to the object's depth axis counted as face-on
BLUR_FREE_PX = 2.0  # motion blur below this costs nothing
PHANTOM_RANGE_M = 6.0
PHANTOM_OFFSET_M = 0.15  # phantom centres stand this far off the wall face
MIN_MASK_PIXELS = 30

# Classes by how often they occur in detection training data (LVIS frequency groups).
COMMON_CLASSES = frozenset(
    {"armchair", "desk", "bookshelf", "counter", "bathtub", "trash_can", "rug", "piano"}
)
RARE_CLASSES = frozenset({"fireplace", "staircase"})


@dataclass(frozen=True)
class DetectorModelConfig:
    """One detector model (docs/perception-model.md); the defaults are the ideal detector."""

    preset: str = "ideal"
    recall: float = 1.0  # frequent class, large, fully visible, near, face-on, still
    medium_factor: float = 1.0  # x recall for a medium mask (COCO bin)
    small_factor: float = 1.0  # x recall for a small mask
    common_factor: float = 1.0  # x recall for LVIS 'common' classes
    rare_factor: float = 1.0  # x recall for LVIS 'rare' classes
    full_range_m: float = 1e9  # full detectability up to this distance (m)
    zero_range_m: float = 2e9  # none beyond this distance (m), linear between
    edge_on_loss: float = 0.0  # fraction of detectability lost seen edge-on
    blur_half_px: float = 1e9  # motion blur beyond BLUR_FREE_PX at which detectability halves
    exposure_s: float = 0.0  # exposure time: blur = turn rate x exposure x fx (px)
    correlation: float = 0.0  # weight of the persistent latent draw (0 independent per frame)
    sector_deg: float = 45.0  # width of the viewing sectors the latent draw is kept per
    related_gain: float = 0.0  # a related class answers a prompt with gain x sim / threshold
    phantoms_per_m: float = 0.0  # phantom anchors per metre of wall face
    phantom_rate: float = 0.0  # probability a visible phantom answers a prompt naming its class
    phantom_radius_m: float = 0.3  # radius of a phantom's region (m)
    mask_edge_px: int = 0  # masks eroded or dilated by up to this many pixels
    latency_s: float = 0.0  # detections arrive this long after the frame (s)

    @property
    def is_ideal(self) -> bool:
        """True when this is exactly today's segmentation detector."""
        return self == IDEAL

    def class_factor(self, class_name: str) -> float:
        if class_name in RARE_CLASSES:
            return self.rare_factor
        if class_name in COMMON_CLASSES:
            return self.common_factor
        return 1.0

    def stated_recall(self, class_name: str, size_bin: str = "large") -> float:
        """The recall this model states for a class in the reference conditions by size bin."""
        size = {"large": 1.0, "medium": self.medium_factor, "small": self.small_factor}[size_bin]
        return self.recall * self.class_factor(class_name) * size


IDEAL = DetectorModelConfig()
# Calibration: docs/perception-model.md (open-vocabulary detector figures and the measurement).
TYPICAL = DetectorModelConfig(
    preset="typical",
    recall=0.90,
    medium_factor=0.80,
    small_factor=0.45,
    common_factor=0.85,
    rare_factor=0.62,
    full_range_m=3.5,
    zero_range_m=9.0,
    edge_on_loss=0.15,
    blur_half_px=12.0,
    exposure_s=0.01,
    correlation=0.85,
    sector_deg=45.0,
    related_gain=0.5,
    phantoms_per_m=0.15,
    phantom_rate=0.3,
    phantom_radius_m=0.3,
    mask_edge_px=2,
    latency_s=0.2,
)
HARSH = DetectorModelConfig(
    preset="harsh",
    recall=0.75,
    medium_factor=0.65,
    small_factor=0.30,
    common_factor=0.75,
    rare_factor=0.50,
    full_range_m=2.5,
    zero_range_m=6.0,
    edge_on_loss=0.3,
    blur_half_px=6.0,
    exposure_s=0.02,
    correlation=0.9,
    sector_deg=60.0,
    related_gain=0.8,
    phantoms_per_m=0.3,
    phantom_rate=0.45,
    phantom_radius_m=0.35,
    mask_edge_px=4,
    latency_s=0.5,
)
PRESETS: Mapping[str, DetectorModelConfig] = {"ideal": IDEAL, "typical": TYPICAL, "harsh": HARSH}
# The precision (all classes pooled) each preset is calibrated to on views of library worlds
# prompted with their objects' labels (tests/perception/test_detector_model.py measures it).
STATED_PRECISION: Mapping[str, float] = {"ideal": 1.0, "typical": 0.75}


def detector_model_config(settings: Any = None) -> DetectorModelConfig:
    """The model of a scenario's `sensors.detector` (a pydantic SimDetectorConfig, a mapping
    {preset: ..., param: value}, or None for ideal). BadInputError for unknown names."""
    if settings is None:
        return IDEAL
    if isinstance(settings, DetectorModelConfig):
        return settings
    if hasattr(settings, "model_dump"):
        raw = {k: v for k, v in settings.model_dump().items() if v is not None}
    else:
        raw = {k: v for k, v in dict(settings).items() if v is not None}
    name = str(raw.pop("preset", "ideal"))
    if name not in PRESETS:
        raise BadInputError(f"unknown detector preset '{name}'; known: {', '.join(PRESETS)}")
    known = {f.name for f in fields(DetectorModelConfig)} - {"preset"}
    unknown = sorted(set(raw) - known)
    if unknown:
        raise BadInputError(f"unknown detector parameter(s): {', '.join(unknown)}")
    base = PRESETS[name]
    return replace(base, **raw) if raw else base


# -- seeded hashing ----------------------------------------------------------------------------
def unit_hash(*keys: object) -> float:
    """A uniform number in (0, 1) fixed by `keys` (stable across processes: BLAKE2b)."""
    digest = hashlib.blake2b(repr(keys).encode(), digest_size=8).digest()
    (value,) = struct.unpack("<Q", digest)
    return (value + 0.5) / 2.0**64


def normal_hash(*keys: object) -> float:
    """A standard normal number fixed by `keys`."""
    return float(special.ndtri(unit_hash(*keys)))


# -- geometry -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class ObjectGeometry:
    """A placed object's box: centre (world, m), yaw (rad), [length, depth, height] (m), base z."""

    class_name: str
    label: str
    centre_xy: tuple[float, float]
    yaw_rad: float
    size_m: tuple[float, float, float]
    base_z_m: float
    shape: str = "box"

    @property
    def fill(self) -> float:
        return BOX_FILL.get(self.shape, DEFAULT_FILL)

    def corners_world(self) -> npt.NDArray[np.float64]:
        """The 8 corners of its box, world frame (8x3)."""
        length, depth, height = self.size_m
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        out = []
        for dx in (-length / 2, length / 2):
            for dy in (-depth / 2, depth / 2):
                for z in (self.base_z_m, self.base_z_m + height):
                    out.append(
                        (
                            self.centre_xy[0] + c * dx - s * dy,
                            self.centre_xy[1] + s * dx + c * dy,
                            z,
                        )
                    )
        return np.asarray(out, dtype=float)


@dataclass(frozen=True)
class Phantom:
    """A world-anchored false positive: a place beside a wall that looks like `label`."""

    index: int
    label: str
    centre_xyz: tuple[float, float, float]
    facing_rad: float  # direction the wall face looks to (world yaw)


@dataclass(frozen=True)
class Capture:
    """What the simulator knew when a frame was captured: the true optical-to-world transform
    (4x4) and the base's turn rate (rad/s)."""

    world_from_optical: npt.NDArray[np.float64]
    turn_rate_rad_s: float


def place_phantoms(
    walls: Sequence[Any], labels: Sequence[str], per_m: float, seed: int
) -> list[Phantom]:
    """Phantom anchors along both faces of every wall segment (layout walls: centre_xy,
    length_m, yaw_rad, thickness_m), spaced 1/per_m apart with seeded jitter."""
    if per_m <= 0.0 or not labels:
        return []
    out: list[Phantom] = []
    for w_index, wall in enumerate(walls):
        length = float(wall.length_m)
        c, s = math.cos(wall.yaw_rad), math.sin(wall.yaw_rad)
        nx, ny = -s, c
        for side in (-1.0, 1.0):
            count = math.floor(length * per_m + unit_hash(seed, "phantom-n", w_index, side))
            for k in range(count):
                t = ((k + unit_hash(seed, "phantom-t", w_index, side, k)) / per_m) - length / 2
                if abs(t) > length / 2:
                    continue
                off = float(wall.thickness_m) / 2 + PHANTOM_OFFSET_M
                x = wall.centre_xy[0] + c * t + side * nx * off
                y = wall.centre_xy[1] + s * t + side * ny * off
                z = 0.3 + 0.7 * unit_hash(seed, "phantom-z", w_index, side, k)
                pick = int(unit_hash(seed, "phantom-label", w_index, side, k) * len(labels))
                out.append(
                    Phantom(
                        len(out),
                        labels[min(pick, len(labels) - 1)],
                        (float(x), float(y), float(z)),
                        math.atan2(side * ny, side * nx),
                    )
                )
    return out


@dataclass(frozen=True)
class ViewConditions:
    """How an instance is seen: COCO size bin of its mask, visible fraction (mask over its
    projected box x fill), distance (m, median mask depth), |cos| of the view to its depth
    axis (1 face-on), motion blur (px) and the viewing sector index."""

    size_bin: str
    visible_fraction: float
    distance_m: float
    face_cos: float
    blur_px: float
    sector: int


Similarity = Callable[[str, str], float]


class DetectorModel:
    """Decides, per frame, which instances (and phantoms) answer which prompts.

    objects: instance id -> geometry and label (the object's own label when it has one);
    similarity / threshold: the label matcher's; seed: the run's seed.
    """

    def __init__(
        self,
        params: DetectorModelConfig,
        objects: Mapping[int, ObjectGeometry],
        similarity: Similarity,
        threshold: float,
        seed: int,
        phantoms: Sequence[Phantom] = (),
    ) -> None:
        self.params = params
        self.objects = dict(objects)
        self._similarity = similarity
        self.threshold = float(threshold)
        self.seed = int(seed)
        self.phantoms = list(phantoms)
        self._sim_cache: dict[tuple[str, str], float] = {}

    # -- the parts of p --------------------------------------------------------------------
    def similarity(self, prompt: str, label: str) -> float:
        key = (prompt, label)
        if key not in self._sim_cache:
            self._sim_cache[key] = float(self._similarity(prompt, label))
        return self._sim_cache[key]

    def prompt_gain(self, prompt: str, label: str) -> float:
        """1 when the prompt names the label, a fraction for a related label, else 0."""
        s = self.similarity(prompt, label)
        if s >= self.threshold:
            return 1.0
        return self.params.related_gain * s / self.threshold if s > 0.0 else 0.0

    def range_factor(self, distance_m: float) -> float:
        p = self.params
        if distance_m <= p.full_range_m:
            return 1.0
        span = max(p.zero_range_m - p.full_range_m, 1e-9)
        return max(0.0, 1.0 - (distance_m - p.full_range_m) / span)

    @staticmethod
    def visible_factor(visible_fraction: float) -> float:
        v = (visible_fraction - VISIBLE_ZERO) / (VISIBLE_FULL - VISIBLE_ZERO)
        return float(min(1.0, max(0.0, v)))

    def angle_factor(self, face_cos: float) -> float:
        short = max(0.0, (FACE_ON_COS - abs(face_cos)) / FACE_ON_COS)
        return 1.0 - self.params.edge_on_loss * short

    def blur_factor(self, blur_px: float) -> float:
        excess = max(0.0, blur_px - BLUR_FREE_PX)
        return 1.0 / (1.0 + (excess / self.params.blur_half_px) ** 2)

    def sector(self, centre_xy: tuple[float, float], yaw_rad: float, eye: Any) -> int:
        """The viewing sector: bearing from the object to the camera, relative to its yaw."""
        bearing = math.atan2(eye[1] - centre_xy[1], eye[0] - centre_xy[0]) - yaw_rad
        width = math.radians(self.params.sector_deg)
        return math.floor((bearing % (2 * math.pi)) / width)

    def decides(
        self, p: float, latent_keys: tuple[object, ...], frame_keys: tuple[object, ...]
    ) -> bool:
        """Phi(sqrt(c) z_latent + sqrt(1 - c) z_frame) < p: marginally a Bernoulli(p)."""
        if p <= 0.0:
            return False
        if p >= 1.0:
            return True
        c = self.params.correlation
        z = math.sqrt(c) * normal_hash(self.seed, *latent_keys)
        if c < 1.0:
            z += math.sqrt(1.0 - c) * normal_hash(self.seed, *latent_keys, *frame_keys)
        return float(special.ndtr(z)) < p

    # -- per instance ---------------------------------------------------------------------
    def view_conditions(
        self, iid: int, mask_pixels: int, mask_depth_m: float, frame: RgbdFrame, capture: Capture
    ) -> ViewConditions:
        """How one visible instance is seen in a frame."""
        geo = self.objects[iid]
        k = frame.intrinsics
        eye = capture.world_from_optical[:3, 3]
        hull = _projected_hull_px(geo.corners_world(), capture.world_from_optical, k)
        visible = 1.0 if hull <= 0 else min(1.0, mask_pixels / (geo.fill * hull))
        dx, dy = geo.centre_xy[0] - eye[0], geo.centre_xy[1] - eye[1]
        norm = math.hypot(dx, dy)
        # The depth axis is normal to the length axis (yaw): face-on looks along it.
        face_cos = (
            (dx * -math.sin(geo.yaw_rad) + dy * math.cos(geo.yaw_rad)) / norm
            if norm > 1e-6
            else 1.0
        )
        fraction = mask_pixels / max(k.width * k.height, 1)
        size_bin = (
            "small"
            if fraction < SMALL_AREA_FRACTION
            else "medium"
            if fraction < MEDIUM_AREA_FRACTION
            else "large"
        )
        return ViewConditions(
            size_bin,
            visible,
            mask_depth_m,
            face_cos,
            abs(capture.turn_rate_rad_s) * self.params.exposure_s * k.fx,
            self.sector(geo.centre_xy, geo.yaw_rad, eye),
        )

    def detect_probability(self, class_name: str, view: ViewConditions) -> float:
        """p before the prompt gain: recall x class x size x range x visible x angle x blur."""
        p = self.params.recall * self.params.class_factor(class_name)
        p *= {"large": 1.0, "medium": self.params.medium_factor}.get(
            view.size_bin, self.params.small_factor
        )
        p *= self.range_factor(view.distance_m)
        p *= self.visible_factor(view.visible_fraction)
        p *= self.angle_factor(view.face_cos)
        return p * self.blur_factor(view.blur_px)

    def is_reference(self, view: ViewConditions) -> bool:
        """The conditions in which every factor but the class's is 1 (the stated recall)."""
        return (
            view.size_bin == "large"
            and view.visible_fraction >= VISIBLE_FULL
            and view.distance_m <= self.params.full_range_m
            and abs(view.face_cos) >= FACE_ON_COS
            and view.blur_px <= BLUR_FREE_PX
        )

    def detect(self, frame: RgbdFrame, prompts: Sequence[str], capture: Capture) -> list[Detection]:
        """The detections of `prompts` in `frame` (each labelled with its prompt; with no
        prompts, every instance is prompted with its own label)."""
        seg = frame.segmentation
        if seg is None:
            raise SensorFault(
                "the simulated detector needs the camera's segmentation mask; "
                "enable segmentation on the virtual camera"
            )
        ids, counts = np.unique(seg[seg >= 0], return_counts=True)
        out: list[Detection] = []
        stamp = round(float(frame.stamp_s), 6)
        for iid, count in zip(ids.tolist(), counts.tolist(), strict=True):
            geo = self.objects.get(int(iid))
            if geo is None or count < MIN_MASK_PIXELS:
                continue
            mask = seg == iid
            depth = frame.depth_m[mask]
            depth = depth[depth > 0]
            distance = float(np.median(depth)) if depth.size else math.inf
            view = self.view_conditions(int(iid), int(count), distance, frame, capture)
            base_p, sector = self.detect_probability(geo.class_name, view), view.sector
            for prompt in prompts or (geo.label,):
                gain = self.prompt_gain(prompt, geo.label)
                if gain <= 0.0:
                    continue
                # A true match persists per side; a confusion persists for the instance.
                latent = ("obj", int(iid), prompt, sector if gain >= 1.0 else "any")
                p = base_p * gain
                if not self.decides(p, latent, ("frame", stamp)):
                    continue
                det_mask = self._edge(mask, (int(iid), prompt, stamp))
                if not det_mask.any():
                    continue
                score = self._score(p, (int(iid), prompt, stamp))
                out.append(Detection(prompt, score, det_mask, int(iid), _box(det_mask)))
        out.extend(self._phantoms(frame, prompts, capture, stamp))
        return out

    # -- phantoms ---------------------------------------------------------------------------
    def _phantoms(
        self, frame: RgbdFrame, prompts: Sequence[str], capture: Capture, stamp: float
    ) -> list[Detection]:
        if not self.phantoms or self.params.phantom_rate <= 0.0 or not prompts:
            return []
        seg = frame.segmentation
        assert seg is not None
        eye = capture.world_from_optical[:3, 3]
        inv = np.linalg.inv(capture.world_from_optical)
        k = frame.intrinsics
        points: npt.NDArray[np.float64] | None = None
        out: list[Detection] = []
        for ph in self.phantoms:
            c = np.asarray(ph.centre_xyz)
            if float(np.hypot(*(c[:2] - eye[:2]))) > PHANTOM_RANGE_M:
                continue
            gains = [(q, self.prompt_gain(q, ph.label)) for q in prompts]
            gains = [(q, g) for q, g in gains if g > 0.0]
            if not gains:
                continue
            cam = inv[:3, :3] @ c + inv[:3, 3]
            if cam[2] < 0.3:
                continue
            u, v = k.fx * cam[0] / cam[2] + k.cx, k.fy * cam[1] / cam[2] + k.cy
            if not (0 <= u < k.width and 0 <= v < k.height):
                continue
            if points is None:
                points = _world_points(frame, capture.world_from_optical)
            near = np.linalg.norm(points - c, axis=2) <= self.params.phantom_radius_m
            mask = near & (seg < 0) & (frame.depth_m > 0)
            if int(mask.sum()) < MIN_MASK_PIXELS:
                continue
            sector = self.sector((c[0], c[1]), ph.facing_rad, eye)
            for prompt, gain in gains:
                p = self.params.phantom_rate * gain
                if self.decides(p, ("phantom", ph.index, prompt, sector), ("frame", stamp)):
                    score = self._score(p, ("phantom", ph.index, prompt, stamp))
                    out.append(Detection(prompt, score, mask, None, _box(mask)))
        return out

    # -- masks and scores -----------------------------------------------------------------
    def _edge(self, mask: npt.NDArray[np.bool_], keys: tuple[object, ...]) -> npt.NDArray[np.bool_]:
        """The mask eroded (negative) or dilated (positive) by up to mask_edge_px pixels."""
        n = self.params.mask_edge_px
        if n <= 0:
            return mask
        step = int(unit_hash(self.seed, "edge", *keys) * (2 * n + 1)) - n
        if step == 0:
            return mask
        if step > 0:
            return np.asarray(ndimage.binary_dilation(mask, iterations=step), dtype=bool)
        eroded = np.asarray(ndimage.binary_erosion(mask, iterations=-step), dtype=bool)
        return eroded if eroded.sum() >= MIN_MASK_PIXELS else mask

    def _score(self, p: float, keys: tuple[object, ...]) -> float:
        """A confidence that grows with p (0.31 .. 0.95), jittered per frame."""
        u = unit_hash(self.seed, "score", *keys)
        return float(min(0.95, max(0.31, 0.3 + 0.65 * p * (0.7 + 0.3 * u))))


def _projected_hull_px(
    corners: npt.NDArray[np.float64], world_from_optical: npt.NDArray[np.float64], k: Any
) -> float:
    """Area (px) of the convex hull of a box's corners projected into the image (not clipped,
    so a box cut off by the image border counts as partly hidden); 0 when behind the camera."""
    inv = np.linalg.inv(world_from_optical)
    cam = corners @ inv[:3, :3].T + inv[:3, 3]
    z = np.maximum(cam[:, 2], 0.1)
    if not (cam[:, 2] > 0.1).any():
        return 0.0
    uv = np.stack([k.fx * cam[:, 0] / z + k.cx, k.fy * cam[:, 1] / z + k.cy], axis=1)
    try:
        return float(ConvexHull(uv).volume)
    except (QhullError, ValueError):
        return 0.0


def _world_points(
    frame: RgbdFrame, world_from_optical: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """Every pixel's point in the world frame (HxWx3); pixels without depth land at the eye."""
    k = frame.intrinsics
    h, w = frame.depth_m.shape
    z = frame.depth_m.astype(np.float64)
    u = np.arange(w, dtype=np.float64)[None, :]
    v = np.arange(h, dtype=np.float64)[:, None]
    cam = np.stack([(u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z], axis=2)
    return np.asarray(cam @ world_from_optical[:3, :3].T + world_from_optical[:3, 3])


def _box(mask: npt.NDArray[np.bool_]) -> tuple[float, float, float, float]:
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    return (float(cols[0]), float(rows[0]), float(cols[-1] + 1), float(rows[-1] + 1))
