"""Sticker candidates: bright convex quadrilaterals, rectified to a small square crop.

The classic marker-detection front end (Garrido-Jurado et al., "Automatic generation and
detection of highly reliable fiducial markers under occlusion", Pattern Recognition 47, 2014,
§3: threshold, contours, polygonal approximation, perspective removal): a sticker is a white
square with a black border on a darker floor, so its image is a bright region whose outline is a
convex quadrilateral. Each quadrilateral is warped to a ``CROP`` x ``CROP`` square whose corners
are the quad's corners in clockwise image order, so a crop is never mirrored; which of its four
rotations is upright is left to the classifier (the underline bar decides it).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

CROP = 32  # [px] side of a rectified crop
MARGIN = 2  # [px] crop border left around the quad (shows the sticker's black edge)
MIN_SIDE = 9.0  # [px] shortest quad side considered
MAX_AREA_FRACTION = 0.25  # of the frame: larger bright quads are floor or box tops
SOLIDITY = 0.5  # bright area / hull area: blur can open the white ring under the bar
SMALL = 48  # [px] below this a blob's tightest rectangle stands in for a failed polygon fit
EDGE = 2  # [px] quads touching the frame's edge are partial views and are skipped


@dataclass(frozen=True, slots=True)
class Candidate:
    """A quadrilateral in the image: corners (4, 2) [px], clockwise as seen in the image."""

    corners: np.ndarray

    @property
    def centre(self) -> tuple[float, float]:
        """Intersection of the diagonals: the projected centre of the square [px]."""
        p0, p1, p2, p3 = self.corners.astype(float)
        d1, d2 = p2 - p0, p3 - p1
        denom = d1[0] * d2[1] - d1[1] * d2[0]
        if abs(denom) < 1e-9:
            c = self.corners.mean(axis=0)
            return float(c[0]), float(c[1])
        t = ((p1[0] - p0[0]) * d2[1] - (p1[1] - p0[1]) * d2[0]) / denom
        c = p0 + t * d1
        return float(c[0]), float(c[1])

    @property
    def size_px(self) -> float:
        """Square root of the quad's area [px]."""
        return float(np.sqrt(abs(cv2.contourArea(self.corners.astype(np.float32)))))


def order_clockwise(quad: np.ndarray) -> np.ndarray:
    """Corners in clockwise order on screen (image y points down), starting at the top-most."""
    quad = quad.reshape(4, 2).astype(np.float32)
    x, y = quad[:, 0], quad[:, 1]
    signed = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    if signed < 0:  # counter-clockwise on screen (y down): reverse
        quad = quad[::-1]
    start = int(np.argmin(quad[:, 1] * 1e3 + quad[:, 0]))
    return np.roll(quad, -start, axis=0)


def _quad_of(contour: np.ndarray, shape: tuple[int, int]) -> np.ndarray | None:
    """The convex quadrilateral approximating ``contour``, or None."""
    h, w = shape
    x, y, bw, bh = cv2.boundingRect(contour)
    if x <= EDGE or y <= EDGE or x + bw >= w - EDGE or y + bh >= h - EDGE:
        return None
    if min(bw, bh) < MIN_SIDE or bw * bh > MAX_AREA_FRACTION * w * h:
        return None
    area = cv2.contourArea(contour)
    if area < MIN_SIDE * MIN_SIDE:
        return None
    hull = cv2.convexHull(contour)
    hull_area = cv2.contourArea(hull)
    if hull_area <= 0 or area / hull_area < SOLIDITY:
        return None
    peri = cv2.arcLength(hull, True)
    quad = None
    for eps in (0.04, 0.07):
        approx = cv2.approxPolyDP(hull, eps * peri, True)
        if len(approx) == 4 and cv2.isContourConvex(approx):
            quad = approx.reshape(4, 2).astype(np.float32)
            break
    if quad is None and max(bw, bh) < SMALL:
        # a small, blurred sticker: its hull is a rounded square; take the tightest rectangle
        quad = cv2.boxPoints(cv2.minAreaRect(hull)).astype(np.float32)
    if quad is None:
        return None
    sides = np.linalg.norm(quad - np.roll(quad, -1, axis=0), axis=1)
    if sides.min() < MIN_SIDE or sides.max() > 2.5 * sides.min():
        return None
    if abs(cv2.contourArea(quad)) < 0.85 * hull_area or hull_area < 0.85 * cv2.contourArea(quad):
        return None
    return quad


def _refine(gray: np.ndarray, quad: np.ndarray) -> np.ndarray:
    """Corners refined to sub-pixel accuracy where the quad is large enough."""
    side = float(np.linalg.norm(quad - np.roll(quad, -1, axis=0), axis=1).min())
    if side < 16:
        return quad
    win = max(2, min(5, int(side / 8)))
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 10, 0.05)
    refined = cv2.cornerSubPix(gray, quad.reshape(-1, 1, 2).copy(), (win, win), (-1, -1),
                               criteria).reshape(4, 2)
    if np.abs(refined - quad).max() > win:  # pulled off to another feature: keep the coarse one
        return quad
    return refined


def find_candidates(image: np.ndarray, thresholds: tuple[int, ...] = (0, 200)) -> list[Candidate]:
    """Bright convex quads in a BGR or grey ``image``; threshold 0 means Otsu's threshold.

    Quads found at several thresholds whose centres coincide are kept once (the first).
    """
    gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    found: list[Candidate] = []
    for level in thresholds:
        if level == 0:
            _, binary = cv2.threshold(gray, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
        else:
            _, binary = cv2.threshold(gray, level, 255, cv2.THRESH_BINARY)
        contours, _ = cv2.findContours(binary, cv2.RETR_LIST, cv2.CHAIN_APPROX_SIMPLE)
        for contour in contours:
            quad = _quad_of(contour, gray.shape[:2])
            if quad is None:
                continue
            cand = Candidate(order_clockwise(_refine(gray, quad)))
            cu, cv_ = cand.centre
            if any(abs(cu - o.centre[0]) + abs(cv_ - o.centre[1]) < 0.25 * o.size_px
                   and 0.7 < cand.size_px / o.size_px < 1.4 for o in found):
                continue
            found.append(cand)
    return found


def rectify(image: np.ndarray, candidate: Candidate) -> np.ndarray:
    """The candidate warped to a grey ``CROP`` x ``CROP`` uint8 crop (corner 0 at top left)."""
    gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    lo, hi = MARGIN, CROP - 1 - MARGIN
    dst = np.array([[lo, lo], [hi, lo], [hi, hi], [lo, hi]], np.float32)
    h = cv2.getPerspectiveTransform(candidate.corners.astype(np.float32), dst)
    return cv2.warpPerspective(gray, h, (CROP, CROP), flags=cv2.INTER_AREA,
                               borderMode=cv2.BORDER_REPLICATE)


def crop_homography(candidate: Candidate) -> np.ndarray:
    """The 3x3 homography from image pixels to crop pixels used by ``rectify``."""
    lo, hi = MARGIN, CROP - 1 - MARGIN
    dst = np.array([[lo, lo], [hi, lo], [hi, hi], [lo, hi]], np.float32)
    return cv2.getPerspectiveTransform(candidate.corners.astype(np.float32), dst)


def normalise(crops: np.ndarray) -> np.ndarray:
    """Crops (n, CROP, CROP) uint8 to float32 (n, 1, CROP, CROP), per-crop min-max to [-1, 1]."""
    x = crops.astype(np.float32).reshape(len(crops), -1)
    lo = np.percentile(x, 2, axis=1, keepdims=True)
    hi = np.percentile(x, 98, axis=1, keepdims=True)
    x = np.clip((x - lo) / np.maximum(hi - lo, 16.0), 0.0, 1.0) * 2.0 - 1.0
    return x.reshape(len(crops), 1, CROP, CROP)
