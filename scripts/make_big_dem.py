#!/usr/bin/python3
"""Write a synthetic 10,000 x 10,000 DEM for the large-DEM measurement of the
README: float32 heights of rolling hills up to about 240 m, 30 m cells, WGS 84 /
UTM zone 33N (EPSG:32633), deflate-compressed in 256 x 256 tiles (as GDAL
writes Copernicus-style DEMs), about 300 km on a side.

    /usr/bin/python3 scripts/make_big_dem.py OUT.tif     # needs python3-gdal

It is written a band of 256 rows at a time, so this script needs little
memory itself.
"""
import sys

import numpy as np
from osgeo import gdal, osr

SIZE, CELL, E0, N0 = 10_000, 30.0, 300_000.0, 5_300_000.0


def main(out):
    drv = gdal.GetDriverByName("GTiff")
    ds = drv.Create(out, SIZE, SIZE, 1, gdal.GDT_Float32,
                    ["TILED=YES", "COMPRESS=DEFLATE", "PREDICTOR=3", "BIGTIFF=NO"])
    ds.SetGeoTransform((E0, CELL, 0.0, N0, 0.0, -CELL))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32633)
    ds.SetProjection(srs.ExportToWkt())
    band = ds.GetRasterBand(1)
    cols = np.arange(SIZE, dtype=np.float64)
    for r0 in range(0, SIZE, 256):
        rows = np.arange(r0, min(r0 + 256, SIZE), dtype=np.float64)[:, None]
        x, y = cols[None, :] * CELL, rows * CELL
        h = (120.0 + 60.0 * np.sin(x / 1700.0) * np.cos(y / 2300.0)
             + 40.0 * np.sin((x + y) / 900.0) + 20.0 * np.cos((x - 2.0 * y) / 430.0))
        band.WriteArray(h.astype(np.float32), 0, r0)
    band.FlushCache()
    ds = None


if __name__ == "__main__":
    main(sys.argv[1])
