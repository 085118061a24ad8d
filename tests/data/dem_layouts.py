"""Write a matrix of GeoTIFF layouts with GDAL (rasterio) from a 100 x 70
window of a DEM, and print, as JSON, each file's name, its layout and the
samples GDAL reads back from it (row-major, as the bits of float64
values, which JSON integers carry exactly).

usage: dem_layouts.py SOURCE.tif OUT_DIR
"""
import json
import os
import sys

import numpy as np
import rasterio
from rasterio.windows import Window

src_path, out_dir = sys.argv[1], sys.argv[2]
with rasterio.open(src_path) as src:
    window = Window(200, 150, 100, 70)
    heights = src.read(1, window=window).astype(np.float64)
    base = dict(
        driver="GTiff",
        width=100,
        height=70,
        count=1,
        crs=src.crs,
        transform=src.window_transform(window),
    )

# Heights in each sample type: integers scaled so that they keep detail
# (and, for int16, go negative, so that predictor 2 sees signed deltas).
DTYPES = {
    "int16": lambda h: np.round((h - 233.0) * 100.0),
    "uint16": lambda h: np.round(h * 100.0),
    "int32": lambda h: np.round(h * 1000.0),
    "float32": lambda h: h,
    "float64": lambda h: h * 1.0000001,
}
# (name, creation options): strips and tiles, one size (48) dividing
# neither side of the 100 x 70 raster.
LAYOUTS = [
    ("strip", {}),
    ("strip16", {"blockysize": 16}),
    ("tile16", {"tiled": True, "blockxsize": 16, "blockysize": 16}),
    ("tile32", {"tiled": True, "blockxsize": 32, "blockysize": 32}),
    ("tile48", {"tiled": True, "blockxsize": 48, "blockysize": 48}),
    ("tile256", {"tiled": True, "blockxsize": 256, "blockysize": 256}),
]
COMPRESSIONS = ["none", "lzw", "deflate", "zstd", "packbits"]

files = []


def write(name, options, dtype, driver="GTiff"):
    path = os.path.join(out_dir, name + ".tif")
    data = DTYPES[dtype](heights).astype(dtype)
    profile = dict(base, dtype=dtype, driver=driver, **options)
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(data, 1)
    with rasterio.open(path) as back:
        got = back.read(1).astype(np.float64)
    files.append(
        dict(file=name + ".tif", dtype=dtype, options={k: str(v) for k, v in options.items()},
             samples=got.ravel().view(np.uint64).tolist())
    )


for dtype in DTYPES:
    floating = dtype.startswith("float")
    for layout, layout_options in LAYOUTS:
        for compress in COMPRESSIONS:
            predictors = [1]
            if compress in ("lzw", "deflate", "zstd"):
                predictors = [1, 2, 3] if floating else [1, 2]
            for predictor in predictors:
                options = dict(layout_options)
                if compress != "none":
                    options["compress"] = compress
                if predictor != 1:
                    options["predictor"] = predictor
                write(f"{dtype}-{layout}-{compress}-p{predictor}", options, dtype)
    # BigTIFF, striped and tiled; and a cloud-optimised GeoTIFF (tiled, with
    # overviews after the full-resolution image).
    write(f"{dtype}-bigtiff-strip-lzw", {"BIGTIFF": "YES", "compress": "lzw"}, dtype)
    write(f"{dtype}-bigtiff-tile32-deflate",
          {"BIGTIFF": "YES", "tiled": True, "blockxsize": 32, "blockysize": 32,
           "compress": "deflate"}, dtype)
    write(f"{dtype}-cog-deflate", {"compress": "deflate", "blocksize": 32,
                                   "overviews": "AUTO"}, dtype, driver="COG")

json.dump(files, sys.stdout)
