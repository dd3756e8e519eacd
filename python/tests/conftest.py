"""Shared fixtures: the dev scans of ../shared/data (or PLANE_GROUND_DATA_DIR), skipped with a
message when absent, and the C++ build's tools (PLANE_GROUND_BUILD_DIR, default build/)."""

import os
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("PLANE_GROUND_DATA_DIR", ROOT.parent / "shared" / "data"))
BUILD = pathlib.Path(os.environ.get("PLANE_GROUND_BUILD_DIR", ROOT / "build"))

# Sequence folder, label format, sensor height (m): the dev sequences and their sensors.
SEQUENCES = [
    ("semantickitti/00", "uint32", 1.73),
    ("semantickitti/07", "uint32", 1.73),
    ("semantickitti/spvnas", "uint32", 1.73),
    ("nuscenes/1072", "uint8", 1.84),
    ("nuscenes/scene-0001", "uint8", 1.84),
]


def dev_scans():
    """(scan path, label path, label format, sensor height) of every dev scan present."""
    found = []
    for sequence, label_format, height in SEQUENCES:
        for scan in sorted((DATA / sequence / "velodyne").glob("*.bin")):
            label = DATA / sequence / "labels" / (scan.stem + ".label")
            found.append((scan, label, label_format, height))
    return found


@pytest.fixture(scope="session")
def scans():
    found = dev_scans()
    if not found:
        pytest.skip(f"SKIPPED: real scans not found under {DATA} (set PLANE_GROUND_DATA_DIR)")
    return found


@pytest.fixture(scope="session")
def kitti_scan(scans):
    import plane_ground as pg

    return pg.read_kitti_bin(str(scans[0][0]))


def street_scan(seed=1, n=20000):
    """A small synthetic scan: flat ground 1.73 m below the sensor out to 40 m, and two boxes."""
    rng = np.random.default_rng(seed)
    r = np.sqrt(rng.uniform(3.0**2, 40.0**2, n))
    azimuth = rng.uniform(0, 2 * np.pi, n)
    ground = np.stack([r * np.cos(azimuth), r * np.sin(azimuth),
                       -1.73 + rng.normal(0, 0.02, n)], axis=1)
    box = rng.uniform([8, -2, -1.7], [12, 2, 0.2], (n // 5, 3))
    wall = rng.uniform([-15, 10, -1.7], [15, 10.3, 1.5], (n // 5, 3))
    return np.concatenate([ground, box, wall]).astype(np.float32)


@pytest.fixture(scope="session")
def street():
    return street_scan()
