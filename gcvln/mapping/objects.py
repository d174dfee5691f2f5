"""Semantic layer: object instances fused across frames from back-projected detections.

Points are voxelised (odom frame, metres); a detection joins the instance whose voxels it overlaps
most, otherwise it starts a new one. Every instance is kept, but queries return only those with
enough evidence (`LandmarkEvidence`): seen at least `min_sightings` times, and, when set, with a
strong enough best few detection scores and reported often enough when plainly in view, so
false positives and look-alike classes of an imperfect detector do not reach the solver.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from gcvln.mapping.visibility import ViewCheck, in_clear_view
from gcvln.types import FloatArray, RgbdFrame

log = logging.getLogger(__name__)

_KEY_BITS = 21  # per axis: +-52 km at 5 cm voxels
_KEY_OFFSET = 1 << (_KEY_BITS - 1)


def voxel_keys(xyz: npt.NDArray[np.floating], voxel_m: float) -> npt.NDArray[np.int64]:
    """Unique int64 keys of the voxels (edge voxel_m) holding the points, sorted."""
    idx = np.floor(xyz / voxel_m).astype(np.int64) + _KEY_OFFSET
    keys = (idx[:, 0] << (2 * _KEY_BITS)) | (idx[:, 1] << _KEY_BITS) | idx[:, 2]
    return np.unique(keys)


def keys_to_xyz(keys: npt.NDArray[np.int64], voxel_m: float) -> FloatArray:
    """Voxel centres (N, 3) in metres for voxel keys."""
    mask = (1 << _KEY_BITS) - 1
    ix = (keys >> (2 * _KEY_BITS)) & mask
    iy = (keys >> _KEY_BITS) & mask
    iz = keys & mask
    idx = np.stack([ix, iy, iz], axis=-1) - _KEY_OFFSET
    return (idx.astype(np.float64) + 0.5) * voxel_m


@dataclass(frozen=True)
class ObjectMapConfig:
    """Fusion settings: voxel size and overlap thresholds (fractions of the smaller voxel set)."""

    voxel_m: float = 0.05
    match_voxel_m: float = 0.15
    merge_overlap: float = 0.25
    relabel_overlap: float = 0.6  # a detection of another label merges only on strong overlap
    min_points: int = 15
    cluster_gap_voxels: int = 2
    max_points_per_detection: int = 4000


@dataclass(frozen=True)
class LandmarkEvidence:
    """What an instance needs before queries return it (0 turns a test off).

    min_sightings: frames that reported it; min_top_score: the mean of its label's
    `score_top_k` best detection scores (a look-alike or a hallucination scores low every
    time, a real object scores high at least when seen well); min_detection_rate: of the frames
    that had it in clear view, the share that reported it, with one hit and one miss as a prior
    ((hits + 1) / (views + 2)).
    """

    min_sightings: int = 2
    min_top_score: float = 0.0
    score_top_k: int = 3
    min_detection_rate: float = 0.0


# Best scores kept per label (enough for any score_top_k a config would use).
_TOP_SCORES_KEPT = 8


@dataclass
class ObjectInstance:
    """One physical object on the map, odom frame, metres.

    `voxels` are keys of 5 cm voxels seen on it; `label_scores` sums detector scores per label;
    `sightings` counts frames where it was detected; `views` counts frames that had it in clear
    view (gcvln.mapping.visibility) and `view_hits` those of them that reported it.
    """

    instance_id: int
    voxels: npt.NDArray[np.int64]
    voxel_m: float
    label_scores: dict[str, float] = field(default_factory=dict)
    sightings: int = 0
    last_seen_s: float = 0.0
    views: int = 0
    view_hits: int = 0
    top_scores: dict[str, list[float]] = field(default_factory=dict)  # best first, per label
    _cache: dict[str, FloatArray] = field(default_factory=dict, repr=False)
    _coarse: npt.NDArray[np.int64] | None = field(default=None, repr=False)

    @property
    def label(self) -> str:
        return max(self.label_scores.items(), key=lambda kv: kv[1])[0]

    @property
    def confidence(self) -> float:
        """Mean detector score of the winning label per sighting, times its vote share (0..1)."""
        total = sum(self.label_scores.values())
        best = self.label_scores[self.label]
        return float(min(1.0, best / max(self.sightings, 1)) * (best / total if total else 0.0))

    @property
    def points_xyz(self) -> FloatArray:
        pts = self._cache.get("xyz")
        if pts is None:
            pts = keys_to_xyz(self.voxels, self.voxel_m)
            self._cache["xyz"] = pts
        return pts

    @property
    def centroid_xyz(self) -> FloatArray:
        return self.points_xyz.mean(axis=0)

    @property
    def centroid_xy(self) -> FloatArray:
        return self.points_xyz[:, :2].mean(axis=0)

    @property
    def extent_min_xyz(self) -> FloatArray:
        lo = self._cache.get("lo")
        if lo is None:
            lo = self.points_xyz.min(axis=0) - 0.5 * self.voxel_m
            self._cache["lo"] = lo
        return lo

    @property
    def extent_max_xyz(self) -> FloatArray:
        hi = self._cache.get("hi")
        if hi is None:
            hi = self.points_xyz.max(axis=0) + 0.5 * self.voxel_m
            self._cache["hi"] = hi
        return hi

    @property
    def footprint_xy(self) -> FloatArray:
        """Distinct xy voxel-column centres (N, 2) the object covers on the floor plan."""
        fp = self._cache.get("footprint")
        if fp is None:
            fp = np.unique(np.round(self.points_xyz[:, :2] / self.voxel_m - 0.5), axis=0)
            fp = (fp + 0.5) * self.voxel_m
            self._cache["footprint"] = fp
        return fp

    @property
    def footprint_centre_xy(self) -> FloatArray:
        """Centre of the footprint's bounding box."""
        fp = self.footprint_xy
        return 0.5 * (fp.min(axis=0) + fp.max(axis=0))

    def in_region(self, region: Region) -> bool:
        return region.contains(self.centroid_xy)

    def top_score(self, k: int, label: str | None = None) -> float:
        """Mean of the `k` best detection scores of `label` (default: the winning label); fewer
        when it has fewer."""
        best = self.top_scores.get(self.label if label is None else label, [])[: max(k, 1)]
        return float(sum(best) / len(best)) if best else 0.0

    @property
    def detection_rate(self) -> float:
        """(hits + 1) / (views + 2) over the frames that had it in clear view."""
        return (self.view_hits + 1.0) / (self.views + 2.0)

    def has_evidence(self, need: LandmarkEvidence) -> bool:
        """Whether it is seen often, clearly and consistently enough to count (see
        LandmarkEvidence)."""
        if self.sightings < need.min_sightings:
            return False
        if need.min_top_score > 0.0 and self.top_score(need.score_top_k) < need.min_top_score:
            return False
        return need.min_detection_rate <= 0.0 or self.detection_rate >= need.min_detection_rate

    def _add(self, keys: npt.NDArray[np.int64], label: str, score: float, stamp_s: float) -> None:
        self.voxels = np.union1d(self.voxels, keys)
        self.label_scores[label] = self.label_scores.get(label, 0.0) + score
        best = self.top_scores.setdefault(label, [])
        best.append(float(score))
        best.sort(reverse=True)
        del best[_TOP_SCORES_KEPT:]
        self.sightings += 1
        self.last_seen_s = stamp_s
        self._cache.clear()
        self._coarse = None


@dataclass(frozen=True)
class Region:
    """An axis-aligned box (x_min, x_max, y_min, y_max) or a disc (centre, radius) in metres."""

    box_xy: tuple[float, float, float, float] | None = None
    centre_xy: tuple[float, float] | None = None
    radius_m: float | None = None

    def contains(self, xy: npt.ArrayLike) -> bool:
        p = np.asarray(xy, dtype=float)
        if self.box_xy is not None:
            x0, x1, y0, y1 = self.box_xy
            if not (x0 <= p[0] <= x1 and y0 <= p[1] <= y1):
                return False
        if self.centre_xy is not None and self.radius_m is not None:
            c = self.centre_xy
            if (p[0] - c[0]) ** 2 + (p[1] - c[1]) ** 2 > self.radius_m**2:
                return False
        return True


LabelPredicate = Callable[[str], bool]


class ObjectMap:
    """Object instances fused across frames; query them by label and region."""

    def __init__(
        self,
        params: ObjectMapConfig | None = None,
        min_sightings: int = 2,
        evidence: LandmarkEvidence | None = None,
    ) -> None:
        self.params = params or ObjectMapConfig()
        self.evidence = evidence or LandmarkEvidence(min_sightings)
        self._instances: dict[int, ObjectInstance] = {}
        self._next_id = 0

    def __len__(self) -> int:
        return len(self._instances)

    @property
    def min_sightings(self) -> int:
        return self.evidence.min_sightings

    def all_instances(self) -> list[ObjectInstance]:
        """Every instance, including those not yet confirmed by enough sightings."""
        return list(self._instances.values())

    def _clean(self, xyz: npt.NDArray[np.floating]) -> npt.NDArray[np.floating]:
        """The largest spatial cluster of a detection's points: drops background that bleeds in
        at mask edges (depth discontinuities put it metres behind the object)."""
        p = self.params
        if xyz.shape[0] > p.max_points_per_detection:
            step = int(np.ceil(xyz.shape[0] / p.max_points_per_detection))
            xyz = xyz[::step]
        coarse = p.voxel_m * p.cluster_gap_voxels
        idx = np.floor(xyz / coarse).astype(np.int64)
        lo = idx.min(axis=0)
        idx -= lo
        dims = idx.max(axis=0) + 1
        if int(np.prod(dims)) > 4_000_000:  # absurdly spread points: keep them all
            return xyz
        grid = np.zeros(tuple(int(d) for d in dims), dtype=bool)
        grid[idx[:, 0], idx[:, 1], idx[:, 2]] = True
        labels, n = ndimage.label(grid, structure=np.ones((3, 3, 3), dtype=bool))
        if n <= 1:
            return xyz
        point_labels = labels[idx[:, 0], idx[:, 1], idx[:, 2]]
        sizes = np.bincount(point_labels)
        sizes[0] = 0
        return xyz[point_labels == int(np.argmax(sizes))]

    def add_observation(
        self, xyz: npt.NDArray[np.floating], label: str, score: float, stamp_s: float
    ) -> ObjectInstance | None:
        """Fuse one detection's odom-frame points; returns the instance they joined or started."""
        p = self.params
        if xyz.shape[0] < p.min_points:
            return None
        xyz = self._clean(xyz)
        if xyz.shape[0] < p.min_points:
            return None
        keys = voxel_keys(xyz, p.voxel_m)
        coarse = voxel_keys(xyz, p.match_voxel_m)
        best: ObjectInstance | None = None
        best_overlap = 0.0
        lo = xyz.min(axis=0) - p.match_voxel_m
        hi = xyz.max(axis=0) + p.match_voxel_m
        for inst in self._instances.values():
            # Cheap box test first: most instances are nowhere near this detection.
            ilo, ihi = inst.extent_min_xyz, inst.extent_max_xyz
            if (
                ihi[0] < lo[0]
                or ihi[1] < lo[1]
                or ihi[2] < lo[2]
                or ilo[0] > hi[0]
                or ilo[1] > hi[1]
                or ilo[2] > hi[2]
            ):
                continue
            if inst._coarse is None:
                inst._coarse = voxel_keys(inst.points_xyz, p.match_voxel_m)
            inst_coarse = inst._coarse
            inter = np.intersect1d(coarse, inst_coarse, assume_unique=True).size
            if inter == 0:
                continue
            overlap = inter / min(coarse.size, inst_coarse.size)
            needed = p.merge_overlap if label in inst.label_scores else p.relabel_overlap
            if overlap >= needed and overlap > best_overlap:
                best, best_overlap = inst, overlap
        if best is None:
            best = ObjectInstance(self._next_id, np.zeros(0, dtype=np.int64), p.voxel_m)
            self._instances[best.instance_id] = best
            self._next_id += 1
        best._add(keys, label, score, stamp_s)
        return best

    def note_views(
        self, frame: RgbdFrame, reported: set[int], check: ViewCheck | None = None
    ) -> None:
        """Count, for every instance in clear view of `frame`, a view, and a hit when one of the
        frame's detections joined it (`reported`: their instance ids)."""
        check = check or ViewCheck()
        for inst in self._instances.values():
            if in_clear_view(inst.points_xyz, frame, check):
                inst.views += 1
                if inst.instance_id in reported:
                    inst.view_hits += 1

    def query(
        self,
        label: str | LabelPredicate | None = None,
        region: Region | None = None,
        min_sightings: int | None = None,
    ) -> list[ObjectInstance]:
        """Confirmed instances (`self.evidence`; `min_sightings` replaces its sightings count)
        whose label equals `label` (or satisfies it, when a predicate such as
        `lambda l: matcher.matches("couch", l)`) and whose centroid lies in `region`; most
        confident first."""
        need = self.evidence
        if min_sightings is not None:
            need = replace(need, min_sightings=min_sightings)
        out = []
        for inst in self._instances.values():
            if not inst.has_evidence(need):
                continue
            if label is not None:
                ok = label(inst.label) if callable(label) else inst.label == label
                if not ok:
                    continue
            if region is not None and not inst.in_region(region):
                continue
            out.append(inst)
        out.sort(key=lambda i: (-i.confidence, -i.sightings, i.instance_id))
        return out

    def labels(self) -> Sequence[str]:
        return sorted({i.label for i in self.query()})
