"""The one pinhole camera model: the robots' cameras, floor points to pixels and back.

Used by the simulator to render frames (multibot/sim/camera.py) and by the robot layer's digit
detector to place what it sees, so both agree by construction.

The standard pinhole model (Hartley & Zisserman, *Multiple View Geometry*, 2nd ed., §6.1): a
pixel (u, v) is the ray ``R_wc K^-1 [u, v, 1]^T`` from the camera centre; intersecting it with
the floor plane z = 0 (or any height) gives the floor point (§8.1, back-projection).

Frames as in multibot/robots/interface.py: arena frame x east, y north, z up; body frame x
forward, y left, z up; camera frame x right, y down, z along the optical axis (OpenCV).
``CameraInfo.rotation_body`` maps camera-frame vectors into the body frame and ``offset_body`` is
the camera centre in the body frame [m]. The body's attitude is Z-Y-X Euler angles:
``R_wb = Rz(yaw) Ry(pitch) Rx(roll)``. Argument order everywhere: ``(..., info, pose)``.
"""

from __future__ import annotations

import math

import numpy as np

from multibot.robots.interface import CameraInfo, Pose

DOWNWARD_ROTATION = (0, -1, 0, -1, 0, 0, 0, 0, -1)  # cam x = body -y, cam y = body -x, z = -z
FRONT_ROTATION = (0, 0, 1, -1, 0, 0, 0, -1, 0)  # cam x = body -y, cam y = body -z, z = body x


def default_camera_info(width: int = 640, height: int = 480, hfov_deg: float = 90.0
                        ) -> CameraInfo:
    """The UAV's downward camera: ``width`` x ``height`` px, ``hfov_deg`` horizontal FOV,
    at the body origin looking along body -z, the image's up = body forward."""
    f = (width / 2) / math.tan(math.radians(hfov_deg) / 2)
    return CameraInfo(width, height, f, f, (width - 1) / 2, (height - 1) / 2,
                      DOWNWARD_ROTATION, (0.0, 0.0, 0.0))


def front_camera_info(width: int = 320, height: int = 240, hfov_deg: float = 90.0) -> CameraInfo:
    """The UGV's front camera: forward-looking, 0.2 m ahead of and 0.3 m above the body origin."""
    f = (width / 2) / math.tan(math.radians(hfov_deg) / 2)
    return CameraInfo(width, height, f, f, (width - 1) / 2, (height - 1) / 2,
                      FRONT_ROTATION, (0.2, 0.0, 0.3))


def rotation_world_body(pose: Pose) -> np.ndarray:
    """Body-to-arena rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` from the pose's angles [rad]."""
    cr, sr = math.cos(pose.roll), math.sin(pose.roll)
    cp, sp = math.cos(pose.pitch), math.sin(pose.pitch)
    cy, sy = math.cos(pose.yaw), math.sin(pose.yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def intrinsics(info: CameraInfo) -> np.ndarray:
    """The 3x3 camera matrix K [px]."""
    return np.array([[info.fx, 0.0, info.cx], [0.0, info.fy, info.cy], [0.0, 0.0, 1.0]])


def camera_pose(info: CameraInfo, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """Camera-to-arena rotation ``R_wc`` (3x3) and camera centre in the arena [m]."""
    r_wb = rotation_world_body(pose)
    r_bc = np.asarray(info.rotation_body, float).reshape(3, 3)
    centre = np.array([pose.x, pose.y, pose.z]) + r_wb @ np.asarray(info.offset_body, float)
    return r_wb @ r_bc, centre


def pixel_rays(u: np.ndarray | float, v: np.ndarray | float, info: CameraInfo,
               pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """Arena-frame directions (n, 3) of the rays through pixels (u, v), and the camera centre."""
    r_wc, centre = camera_pose(info, pose)
    uv = np.stack(np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float)), -1)
    uv = uv.reshape(-1, 2)
    rays_c = np.column_stack([(uv[:, 0] - info.cx) / info.fx, (uv[:, 1] - info.cy) / info.fy,
                              np.ones(len(uv))])
    return rays_c @ r_wc.T, centre


def pixels_to_plane(u: np.ndarray | float, v: np.ndarray | float, info: CameraInfo, pose: Pose,
                    height: float = 0.0) -> np.ndarray:
    """Points (n, 2) [m] where the rays through pixels (u, v) meet the plane z = ``height``.

    Rays that do not point down at the plane give NaN.
    """
    rays, centre = pixel_rays(u, v, info, pose)
    dz = rays[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dz < -1e-9, (height - centre[2]) / dz, np.nan)
    t = np.where(t > 0, t, np.nan)
    return centre[:2] + t[:, None] * rays[:, :2]


def pixel_to_floor(u: float, v: float, info: CameraInfo, pose: Pose) -> tuple[float, float]:
    """The floor point (x, y) [m] seen at pixel (u, v) by a camera on a body at ``pose``.

    Raises ValueError when the pixel's ray does not reach the floor (camera above the horizon).
    """
    x, y = pixels_to_plane(u, v, info, pose)[0]
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"pixel ({u:.1f}, {v:.1f}) does not look at the floor")
    return float(x), float(y)


def project(points: np.ndarray, info: CameraInfo, pose: Pose) -> tuple[np.ndarray,
                                                                              np.ndarray]:
    """Pixels (n, 2) of arena points (n, 3) [m] and their depth along the optical axis [m]."""
    r_wc, centre = camera_pose(info, pose)
    pc = (np.asarray(points, float).reshape(-1, 3) - centre) @ r_wc
    depth = pc[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = info.fx * pc[:, 0] / depth + info.cx
        v = info.fy * pc[:, 1] / depth + info.cy
    return np.column_stack([u, v]), depth


def plane_homography(info: CameraInfo, pose: Pose, height: float = 0.0) -> np.ndarray:
    """3x3 homography from arena (x, y) on the plane z = ``height`` [m] to pixels."""
    r_wc, centre = camera_pose(info, pose)
    r_cw = r_wc.T
    t = -r_cw @ centre
    h = intrinsics(info) @ np.column_stack([r_cw[:, 0], r_cw[:, 1], r_cw[:, 2] * height + t])
    return h / h[2, 2]
