#!/usr/bin/env python3
"""Recall by region: where on the true surface a plan's reconstruction is missing (issue 18 part 5).

Reads what `plan3d eval --save-clouds DIR` writes (fused.ply, gt_resampled.ply), resamples the
fused cloud on the evaluation grid as the evaluation does, and counts, per region, the share of
recall's reference points with a reconstructed point within delta. The regions are generic:
  covered  a point with true surface above it (more than 0.3 m higher in its 0.2 m column):
           under a canopy, a porch roof, an overhang, the underside itself excluded;
  open     every other point;
and for builtin:canopy / builtin:porch their named parts (underside, pillars, pumps, front wall).
The overall recall is printed beside the evaluation's own (`--recall`), as a check of the method.

  /usr/bin/python3 bench/region_recall.py --scene builtin:canopy [--recall R] LABEL=DIR [LABEL=DIR ...]
"""
import argparse
import sys

import numpy as np

VOXEL_M = 0.05   # EvalParams::voxel_m
DELTA_M = 0.1    # EvalParams::delta_m
COLUMN_M = 0.2   # the columns of the covered test
COVER_M = 0.3    # surface this much higher above a point covers it


def read_ply(path):
    with open(path, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            line = f.readline()
            if not line:
                sys.exit(f"region_recall: {path}: no PLY header")
            header += line
        count = next(int(l.split()[2]) for l in header.decode().splitlines() if l.startswith("element vertex"))
        data = np.frombuffer(f.read(count * 12), dtype="<f4").reshape(count, 3)
    return data.astype(np.float64)


def resample(points, voxel):
    """The mean of the points in each grid cell (voxelResample)."""
    cells = np.floor(points / voxel).astype(np.int64)
    _, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    out = np.zeros((counts.size, 3))
    for a in range(3):
        out[:, a] = np.bincount(inverse, weights=points[:, a]) / counts
    return out


def key(cells):
    off = 1 << 19
    return ((cells[:, 0] + off) << 40) | ((cells[:, 1] + off) << 20) | (cells[:, 2] + off)


def any_within(queries, points, delta):
    """Per query, whether some point lies within delta (cells of delta, the 27 around)."""
    cells = np.floor(points / delta).astype(np.int64)
    keys = key(cells)
    order = np.argsort(keys, kind="stable")
    keys, points = keys[order], points[order]
    per_cell = int(np.max(np.unique(keys, return_counts=True)[1])) if keys.size else 0
    qcells = np.floor(queries / delta).astype(np.int64)
    found = np.zeros(len(queries), dtype=bool)
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                k = key(qcells + np.array([dx, dy, dz]))
                start = np.searchsorted(keys, k, side="left")
                end = np.searchsorted(keys, k, side="right")
                for j in range(per_cell):
                    idx = start + j
                    valid = (idx < end) & ~found
                    if not valid.any():
                        break
                    d = np.linalg.norm(points[np.minimum(idx, len(points) - 1)] - queries, axis=1)
                    found |= valid & (d <= delta)
    return found


def covered(gt):
    """Points with true surface more than COVER_M above them in their column."""
    cols = np.floor(gt[:, :2] / COLUMN_M).astype(np.int64)
    ck = (cols[:, 0] + (1 << 30)) * (1 << 31) + (cols[:, 1] + (1 << 30))
    uniq, inverse = np.unique(ck, return_inverse=True)
    top = np.full(uniq.size, -np.inf)
    np.maximum.at(top, inverse.reshape(-1), gt[:, 2])
    return top[inverse.reshape(-1)] > gt[:, 2] + COVER_M


def inside(p, lo, hi):
    return np.all((p >= np.array(lo)) & (p <= np.array(hi)), axis=1)


def named_regions(scene, gt):
    """builtin_scenes.cpp's parts, for the two scenes made for this question."""
    if scene == "builtin:canopy":
        pillar = np.zeros(len(gt), dtype=bool)
        for x in (-9.0, 0.0, 9.0):
            for y in (-4.0, 4.0):
                pillar |= inside(gt, (x - 0.35, y - 0.35, 0.05), (x + 0.35, y + 0.35, 4.95))
        return {
            "canopy underside": inside(gt, (-12, -7, 4.9), (12, 7, 5.1)),
            "canopy top": inside(gt, (-12.1, -7.1, 5.7), (12.1, 7.1, 5.9)),
            "pillars": pillar,
            "pumps and islands": inside(gt, (-12, -0.7, 0.05), (12, 0.7, 2.1)) & ~pillar,
            "ground under the canopy": inside(gt, (-12, -7, -0.1), (12, 7, 0.05)),
        }
    if scene == "builtin:porch":
        return {
            "porch ceiling": inside(gt, (-5, -8.5, 2.5), (5, -4, 2.65)),
            "front wall, door and windows under the porch": inside(gt, (-4.8, -4.25, 0.05), (4.8, -3.95, 2.6)),
            "porch floor": inside(gt, (-4.8, -8.5, -0.1), (4.8, -4, 0.05)),
            "porch side walls": inside(gt, (-5, -8.5, 0.05), (-4.75, -4, 2.6)) | inside(gt, (4.75, -8.5, 0.05), (5, -4, 2.6)),
        }
    return {}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--recall", action="append", default=[], help="the evaluation's recall per LABEL, in order")
    ap.add_argument("runs", nargs="+", help="LABEL=DIR (plan3d eval --save-clouds DIR)")
    a = ap.parse_args()
    rows = []
    regions = None
    for i, run in enumerate(a.runs):
        label, _, folder = run.partition("=")
        gt = read_ply(folder + "/gt_resampled.ply")
        fused = resample(read_ply(folder + "/fused.ply"), VOXEL_M)
        found = any_within(gt, fused, DELTA_M)
        if regions is None:
            cov = covered(gt)
            regions = {"all": np.ones(len(gt), dtype=bool), "covered": cov, "open": ~cov}
            regions.update(named_regions(a.scene, gt))
        rows.append((label, found, a.recall[i] if i < len(a.recall) else None))
    print(f"# bench/region_recall.py --scene {a.scene}: recall (%) of the true exposed surface by region,"
          f" delta {DELTA_M} m")
    print(f"{'region':48s} {'points':>8s} " + " ".join(f"{r[0]:>24s}" for r in rows))
    for name, mask in regions.items():
        cells = " ".join(f"{100.0 * r[1][mask].mean():24.2f}" if mask.any() else f"{'-':>24s}" for r in rows)
        print(f"{name:48s} {int(mask.sum()):8d} {cells}")
    checks = [f"{r[0]} {100.0 * r[1].mean():.2f} here vs {r[2]} by plan3d eval" for r in rows if r[2]]
    if checks:
        print("# overall recall: " + "; ".join(checks))


if __name__ == "__main__":
    main()
