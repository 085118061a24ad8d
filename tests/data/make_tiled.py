"""Write tests/data/tiled_deflate.tif, the tiled + deflate fixture for tests/terrain.rs.

Run from the crate root:  python3 tests/data/make_tiled.py
Needs numpy and tifffile (deflate uses Python's own zlib, no imagecodecs).
"""

import numpy as np
import tifffile

ROWS, COLS = 30, 40  # 16x16 tiles: 3 x 2 tiles, the right and bottom ones partial
NODATA = -9999.0

row, col = np.mgrid[0:ROWS, 0:COLS].astype(np.float32)
heights = (100.0 + col + 0.5 * row).astype(np.float32)
heights[ROWS - 1, COLS - 1] = NODATA  # one NoData cell, inside the partial corner tile

# A tiepoint away from raster (0, 0) so the reader must work back to the corner:
# raster (10, 4) is model (500025, 8799990), hence (0, 0) is (500000, 8800000).
pixel_scale = (2.5, 2.5, 0.0)
tiepoint = (10.0, 4.0, 0.0, 500025.0, 8799990.0, 0.0)
# GeoKeyDirectory: version 1.1.0, 5 keys, each (key, location 0 = inline, count 1, value).
# ProjectedCSType is user-defined (32767), so EPSG must come from
# ProjectionGeoKey 16148 (UTM zone 48 south) and datum 6283 (GDA94): EPSG 28348.
geokeys = (
    1, 1, 0, 5,
    1024, 0, 1, 1,      # GTModelTypeGeoKey = projected
    1025, 0, 1, 1,      # GTRasterTypeGeoKey = PixelIsArea
    2050, 0, 1, 6283,   # GeogGeodeticDatumGeoKey = GDA94
    3072, 0, 1, 32767,  # ProjectedCSTypeGeoKey = user-defined
    3074, 0, 1, 16148,  # ProjectionGeoKey = UTM zone 48 south
)

tifffile.imwrite(
    "tests/data/tiled_deflate.tif",
    heights,
    tile=(16, 16),
    compression="zlib",
    photometric="minisblack",
    metadata=None,
    extratags=[
        (33550, "d", 3, pixel_scale, True),
        (33922, "d", 6, tiepoint, True),
        (34735, "H", len(geokeys), geokeys, True),
        (42113, "s", 0, "-9999", True),
    ],
)
