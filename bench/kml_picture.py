#!/usr/bin/env python3
"""Renders a plan3d KML export as a PNG map picture with GDAL (run with Debian's /usr/bin/python3,
which has python3-gdal): the flight area, the no-fly zones, the ROI, the flown path and the
capture placemarks, read back from the KML by OGR, over the buildings of the scene mesh (its
triangles in their projected CRS). Nothing is drawn from plan3d's own data structures: what the
picture shows is what the KML says.

  /usr/bin/python3 bench/kml_picture.py --kml out/plan.kml --out docs/results/picture.png \
      [--mesh scene.obj --mesh-crs EPSG:28992 --mesh-offset X,Y] [--size 900]
"""
import argparse
import math
import sys

from osgeo import gdal, ogr, osr

gdal.UseExceptions()
gdal.SetConfigOption("GDAL_PAM_ENABLED", "NO")  # no .aux.xml beside the PNG


def utm_for(lon, lat):
    srs = osr.SpatialReference()
    srs.SetWellKnownGeogCS("WGS84")
    srs.SetUTM(int((lon + 180) / 6) + 1, lat >= 0)
    srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return srs


def wgs84():
    s = osr.SpatialReference()
    s.ImportFromEPSG(4326)
    s.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kml", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mesh")
    ap.add_argument("--mesh-crs")
    ap.add_argument("--mesh-offset", default="0,0")
    ap.add_argument("--size", type=int, default=900)
    a = ap.parse_args()

    src = ogr.Open(a.kml)
    if src is None:
        sys.exit(f"{a.kml}: OGR cannot read it")
    feats = []  # (role, geometry in WGS84)
    for li in range(src.GetLayerCount()):
        layer = src.GetLayer(li)
        for f in layer:
            g = f.GetGeometryRef()
            if g is None:
                continue
            role = (f.GetField("role") if f.GetFieldIndex("role") >= 0 else None) or \
                   (f.GetField("type") if f.GetFieldIndex("type") >= 0 else None) or f.GetField("Name")
            feats.append((role, g.Clone()))
    area = [g for r, g in feats if r == "flight_area"]
    if not area:
        sys.exit(f"{a.kml}: no flight_area polygon")
    env = area[0].GetEnvelope()
    utm = utm_for(0.5 * (env[0] + env[1]), 0.5 * (env[2] + env[3]))
    to_utm = osr.CoordinateTransformation(wgs84(), utm)
    for _, g in feats:
        g.Transform(to_utm)
    x0, x1, y0, y1 = area[0].GetEnvelope()
    margin = 0.08 * max(x1 - x0, y1 - y0)
    x0, x1, y0, y1 = x0 - margin, x1 + margin, y0 - margin, y1 + margin
    px = (x1 - x0) / a.size
    w, h = a.size, int(math.ceil((y1 - y0) / px))

    mem = gdal.GetDriverByName("MEM").Create("", w, h, 3, gdal.GDT_Byte)
    mem.SetGeoTransform((x0, px, 0, y1, 0, -px))
    mem.SetProjection(utm.ExportToWkt())
    for b, v in zip((1, 2, 3), (238, 238, 232)):
        mem.GetRasterBand(b).Fill(v)

    vec = ogr.GetDriverByName("Memory").CreateDataSource("")

    def burn(geoms, rgb, all_touched=False):
        layer = vec.CreateLayer(f"l{burn.n}", utm, ogr.wkbUnknown)
        burn.n += 1
        for g in geoms:
            f = ogr.Feature(layer.GetLayerDefn())
            f.SetGeometry(g)
            layer.CreateFeature(f)
        gdal.RasterizeLayer(mem, [1, 2, 3], layer, burn_values=list(rgb),
                            options=["ALL_TOUCHED=TRUE"] if all_touched else [])
    burn.n = 0

    def outline(g, width_m):
        return g.GetBoundary().Buffer(width_m)

    burn([g for r, g in feats if r == "roi"], (190, 230, 190))  # under the roofs
    if a.mesh:
        crs = osr.SpatialReference()
        crs.SetFromUserInput(a.mesh_crs)
        crs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
        mesh_to_utm = osr.CoordinateTransformation(crs, utm)
        ox, oy = (float(v) for v in a.mesh_offset.split(",")[:2])
        verts, tris = [], []
        with open(a.mesh) as fh:
            for line in fh:
                p = line.split()
                if not p:
                    continue
                if p[0] == "v":
                    verts.append((float(p[1]) + ox, float(p[2]) + oy, float(p[3])))
                elif p[0] == "f":
                    idx = [int(q.split("/")[0]) for q in p[1:]]
                    idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                    for k in range(1, len(idx) - 1):
                        tris.append((idx[0], idx[k], idx[k + 1]))
        roofs = []
        for t in tris:
            if min(verts[i][2] for i in t) < 1.0:  # walls and the ground: the roofs draw the buildings
                continue
            ring = ogr.Geometry(ogr.wkbLinearRing)
            for i in t + (t[0],):
                x, y, _ = mesh_to_utm.TransformPoint(verts[i][0], verts[i][1])
                ring.AddPoint_2D(x, y)
            poly = ogr.Geometry(ogr.wkbPolygon)
            poly.AddGeometry(ring)
            roofs.append(poly)
        burn(roofs, (150, 150, 150), all_touched=True)

    burn([outline(g, 0.5) for r, g in feats if r == "roi"], (30, 140, 30))
    burn([g for r, g in feats if r == "no_fly"], (230, 90, 80))
    burn([outline(g, 0.8) for g in area], (40, 80, 220))
    burn([g.Buffer(0.35) for r, g in feats if r == "path"], (230, 170, 0))
    burn([g.Buffer(0.6) for r, g in feats if r in ("capture", "matching")], (20, 20, 20))
    gdal.GetDriverByName("PNG").CreateCopy(a.out, mem)
    print(f"wrote {a.out} ({w}x{h} px, {px:.3f} m/px, UTM zone of the site)")


if __name__ == "__main__":
    main()
