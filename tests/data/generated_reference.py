"""What GDAL (through rasterio) and shapely make of a generated scenario's
files, for tests/generate_classes.rs: independent of nmopso's own DEM and
zone readers.

    pip install rasterio shapely
    python3 tests/data/generated_reference.py DEM.tif [ZONES.geojson [X,Y ...]]

Prints one JSON object:
- width, height, count (bands), dtype, epsg, transform (GDAL's geotransform
  as rasterio's Affine a, b, c, d, e, f), nodata, min, max, and sha256: the
  hex digest of the samples as little-endian float32, row-major from the
  first row (what the crate's reader returns for the same file);
- with ZONES: zones, one entry per feature: its geometry type, whether
  shapely finds it valid, its name, and the geometry projected into the
  DEM's CRS by GDAL's rasterio.warp.transform_geom, as GeoJSON (a Point
  feature's `radius` property in metres comes with it), and for each point
  X,Y (the DEM's CRS) the distance from it to the zone, by shapely in that
  CRS: to a polygon's filled area (0 inside), to a circle's centre less its
  radius.
"""
import hashlib
import json
import sys

import rasterio
from rasterio.warp import transform_geom
from shapely.geometry import Point, shape

dem_path = sys.argv[1]
with rasterio.open(dem_path) as dem:
    band = dem.read(1)
    out = {
        "width": dem.width,
        "height": dem.height,
        "count": dem.count,
        "dtype": dem.dtypes[0],
        "epsg": dem.crs.to_epsg() if dem.crs else None,
        "transform": list(dem.transform)[:6],
        "nodata": dem.nodata,
        "min": float(band.min()),
        "max": float(band.max()),
        "sha256": hashlib.sha256(band.astype("<f4").tobytes()).hexdigest(),
    }
    crs = dem.crs

if len(sys.argv) > 2:
    with open(sys.argv[2]) as f:
        collection = json.load(f)
    points = [Point(*map(float, a.split(","))) for a in sys.argv[3:]]
    zones = []
    for feature in collection["features"]:
        geometry = feature["geometry"]
        projected = transform_geom("EPSG:4326", crs, geometry)
        radius = feature["properties"].get("radius")
        distances = []
        for p in points:
            if geometry["type"] == "Point":
                distances.append(shape(projected).distance(p) - radius)
            else:
                distances.append(shape(projected).distance(p))
        zones.append(
            {
                "type": geometry["type"],
                "valid": shape(geometry).is_valid,
                "name": feature["properties"].get("name"),
                "radius": radius,
                "projected": projected,
                "distances": distances,
            }
        )
    out["collection_type"] = collection["type"]
    out["zones"] = zones

print(json.dumps(out))
